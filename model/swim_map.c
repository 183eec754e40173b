#include "swim_map.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

const char *const swim_map_field_names[SWIM_MAP_NFIELDS] = {
    "period", "dtheta", "dforward", "dlateral", "speed", "offset", "rocking",
};

static double field_of(const swim_steady_cycle *c, swim_map_field f)
{
    switch (f) {
    case SWIM_MAP_PERIOD: return c->period;
    case SWIM_MAP_DTHETA: return c->dtheta;
    case SWIM_MAP_DFORWARD: return c->dforward;
    case SWIM_MAP_DLATERAL: return c->dlateral;
    case SWIM_MAP_SPEED: return c->speed;
    case SWIM_MAP_OFFSET: return c->offset;
    case SWIM_MAP_ROCKING: return c->rocking;
    case SWIM_MAP_NFIELDS: break;
    }
    return NAN;
}

const char *const swim_transient_names[SWIM_TR_NFIELDS] = {
    "dtheta", "offset", "hend", "dforward", "dlateral",
};

double swim_map_h0_node(const swim_map *m, int k)
{
    int p = m->grid.h0_points;
    if (k == p - 1)
        return m->h0_max;
    return m->h0_min + (m->h0_max - m->h0_min) * k / (p - 1);
}

double swim_map_node(const swim_map_grid *g, int k)
{
    if (k == g->points - 1)
        return g->omega_max;
    return g->omega_min + (g->omega_max - g->omega_min) * k / (g->points - 1);
}

swim_status swim_map_alloc(swim_map *map, const swim_map_grid *grid)
{
    memset(map, 0, sizeof *map);
    int n = grid->points, m = grid->h0_points;
    if (n < 4 || n > 1000 || m < 4 || m > SWIM_MAP_MAX_H0)
        return SWIM_ERR_INVALID;
    map->n = n;
    map->grid = *grid;
    map->point = calloc((size_t)n * n, sizeof *map->point);
    map->transient = calloc((size_t)n * n * m * SWIM_TR_NFIELDS, sizeof(double));
    if (!map->point || !map->transient) {
        swim_map_free(map);
        return SWIM_ERR_NOMEM;
    }
    return SWIM_OK;
}

static void free_interpolants(swim_map *map, int fields, int tr_fields)
{
    for (int f = 0; f < fields; f++)
        swim_spline2d_free(&map->field[f]);
    for (int f = 0; f < tr_fields; f++)
        for (int k = 0; k < map->grid.h0_points; k++)
            swim_spline2d_free(&map->tr[f][k]);
}

void swim_map_free(swim_map *map)
{
    if (map->interpolant_ready)
        free_interpolants(map, SWIM_MAP_NFIELDS, SWIM_TR_NFIELDS);
    free(map->point);
    free(map->transient);
    memset(map, 0, sizeof *map);
}

swim_status swim_map_prepare(swim_map *map)
{
    int n = map->n, m = map->grid.h0_points;
    double *v = malloc(sizeof(double) * n * n);
    if (!v)
        return SWIM_ERR_NOMEM;
    /* spline2d_free of an unset spline is harmless: start from zero */
    memset(map->field, 0, sizeof map->field);
    memset(map->tr, 0, sizeof map->tr);
    swim_status st = SWIM_OK;
    double lo = map->grid.omega_min, hi = map->grid.omega_max;
    for (int f = 0; f < SWIM_MAP_NFIELDS && st == SWIM_OK; f++) {
        for (int k = 0; k < n * n; k++)
            v[k] = field_of(&map->point[k], (swim_map_field)f);
        st = swim_spline2d_init(&map->field[f], n, n, lo, hi, lo, hi, v);
    }
    for (int f = 0; f < SWIM_TR_NFIELDS && st == SWIM_OK; f++)
        for (int k = 0; k < m && st == SWIM_OK; k++) {
            for (int i = 0; i < n; i++)
                for (int j = 0; j < n; j++)
                    v[i * n + j] = swim_map_transient_at(map, i, j, k)[f];
            st = swim_spline2d_init(&map->tr[f][k], n, n, lo, hi, lo, hi, v);
        }
    free(v);
    if (st != SWIM_OK) {
        free_interpolants(map, SWIM_MAP_NFIELDS, SWIM_TR_NFIELDS);
        return st;
    }
    map->interpolant_ready = 1;
    return SWIM_OK;
}

int swim_map_converged_count(const swim_map *map)
{
    int c = 0;
    for (int k = 0; k < map->n * map->n; k++)
        c += map->point[k].converged;
    return c;
}

/* Quadratic extrapolation from up to three converged neighbours along a
 * grid line (z of points at distance 1, 2, 3); falls back to fewer. */
static void extrapolate(const swim_steady_cycle *p1, const swim_steady_cycle *p2,
                        const swim_steady_cycle *p3, int n, double *z)
{
    for (int i = 0; i < n; i++) {
        if (p3 && p3->converged && p2->converged && p1->converged)
            z[i] = 3 * p1->z[i] - 3 * p2->z[i] + p3->z[i];
        else if (p2 && p2->converged && p1->converged)
            z[i] = 2 * p1->z[i] - p2->z[i];
        else
            z[i] = p1->z[i];
    }
}

typedef struct {
    swim_map *map;
    swim_map_progress progress;
    void *user;
    int done;
} build_ctx;

static void tick(build_ctx *b, const char *stage)
{
#pragma omp critical(swim_map_progress)
    {
        int d = ++b->done;
        if (b->progress)
            b->progress(b->user, stage, d, b->map->n * b->map->n);
    }
}

/* Solves points start..n-1 of a line (stride apart in map->point), each
 * from the ones before it. The first point of the line must be solved. */
static swim_status solve_line(build_ctx *b, int first, int stride, int is_row,
                              int line, swim_steady_memory *mem,
                              swim_steady_memory *snapshots)
{
    swim_map *m = b->map;
    int nz = swim_steady_dim(&m->robot);
    for (int k = 1; k < m->n; k++) {
        swim_steady_cycle *pts = m->point + first;
        const swim_steady_cycle *p1 = &pts[(k - 1) * stride];
        const swim_steady_cycle *p2 = k >= 2 ? &pts[(k - 2) * stride] : NULL;
        const swim_steady_cycle *p3 = k >= 3 ? &pts[(k - 3) * stride] : NULL;
        double z0[SWIM_Z_MAX] = {0};
        extrapolate(p1, p2, p3, nz, z0);
        double w1 = swim_map_node(&m->grid, is_row ? line : k);
        double w2 = swim_map_node(&m->grid, is_row ? k : line);
        swim_status st = swim_steady_solve(&m->robot, m->amplitude, &m->steady,
                                           w1, w2, z0, mem, &pts[k * stride]);
        if (st != SWIM_OK)
            return st;
        if (snapshots)
            snapshots[k] = *mem;
        tick(b, "steady");
    }
    return SWIM_OK;
}

/* The h0 range covers rest (h0 = 0, the first cycle) and every steady h0,
 * with a margin. Each (gait, h0) node is one cycle from that h0 and the
 * gait's steady velocity and flap. */
static swim_status build_transients(build_ctx *b)
{
    swim_map *m = b->map;
    int n = m->n, np = m->grid.h0_points;
    double lo = 0, hi = 0;
    for (int k = 0; k < n * n; k++) {
        lo = fmin(lo, m->point[k].z[0]);
        hi = fmax(hi, m->point[k].z[0]);
    }
    double pad = 0.05 * (hi - lo) + 1e-3;
    m->h0_min = lo - pad;
    m->h0_max = hi + pad;
    swim_status status = SWIM_OK;
#pragma omp parallel for schedule(dynamic)
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < n && status == SWIM_OK; j++) {
            const swim_steady_cycle *p = &m->point[i * n + j];
            for (int k = 0; k < np; k++) {
                double z[SWIM_Z_MAX], zn[SWIM_Z_MAX];
                memcpy(z, p->z, sizeof z);
                z[0] = swim_map_h0_node(m, k);
                swim_cycle c;
                swim_status s = swim_steady_strobe(&m->robot, m->amplitude,
                                                   &m->steady.sim, p->omega1,
                                                   p->omega2, z, zn, &c);
                if (s != SWIM_OK) {
#pragma omp critical(swim_map_status)
                    status = s;
                    break;
                }
                double *t = swim_map_transient_at(m, i, j, k);
                double hm = c.theta_mean;
                double dx = c.state_end[SWIM_S_X], dy = c.state_end[SWIM_S_Y];
                t[SWIM_TR_DTHETA] = c.state_end[SWIM_S_THETA];
                t[SWIM_TR_OFFSET] = hm;
                t[SWIM_TR_HEND] = zn[0];
                t[SWIM_TR_DFORWARD] = -sin(hm) * dx + cos(hm) * dy;
                t[SWIM_TR_DLATERAL] = cos(hm) * dx + sin(hm) * dy;
            }
            tick(b, "transients");
        }
    }
    return status;
}

swim_status swim_map_identify_steady(swim_map *map, const swim_robot *robot,
                           double amplitude, double max_rate,
                           const swim_map_grid *grid,
                           const swim_steady_settings *steady,
                           swim_map_progress progress, void *user)
{
    swim_status st = swim_map_alloc(map, grid);
    if (st != SWIM_OK)
        return st;
    map->robot = *robot;
    map->amplitude = amplitude;
    map->max_rate = max_rate;
    map->steady = *steady;
    int n = map->n, nz = swim_steady_dim(robot);
    build_ctx b = {map, progress, user, 0};

    /* The corner from rest, then the first column (omega2 = min) along
     * omega1, then every row along omega2. */
    double rest[SWIM_Z_MAX];
    swim_steady_rest(nz, rest);
    swim_steady_memory column_mem, *row_mem = malloc(sizeof *row_mem * n);
    if (!row_mem) {
        swim_map_free(map);
        return SWIM_ERR_NOMEM;
    }
    swim_steady_memory_init(&column_mem, nz);
    double w0 = swim_map_node(grid, 0);
    st = swim_steady_solve(robot, amplitude, steady, w0, w0, rest, &column_mem,
                           &map->point[0]);
    row_mem[0] = column_mem;
    if (st == SWIM_OK) {
        tick(&b, "steady");
        st = solve_line(&b, 0, n, 0, 0, &column_mem, row_mem);
    }
    if (st != SWIM_OK) {
        free(row_mem);
        swim_map_free(map);
        return st;
    }
    /* Every row starts with the Jacobian of its first point's column
     * neighbour; rows are independent of one another. */
    swim_status row_status = SWIM_OK;
#pragma omp parallel for schedule(dynamic)
    for (int i = 0; i < n; i++) {
        swim_steady_memory mem = row_mem[i];
        swim_status s = solve_line(&b, i * n, 1, 1, i, &mem, NULL);
        if (s != SWIM_OK) {
#pragma omp critical(swim_map_status)
            row_status = s;
        }
    }
    free(row_mem);
    if (row_status != SWIM_OK) {
        swim_map_free(map);
        return row_status;
    }
    return SWIM_OK;
}

swim_status swim_map_identify_transients(swim_map *map, swim_map_progress progress,
                                         void *user)
{
    build_ctx b = {map, progress, user, 0};
    return build_transients(&b);
}

swim_status swim_map_build(swim_map *map, const swim_robot *robot,
                           double amplitude, double max_rate,
                           const swim_map_grid *grid,
                           const swim_steady_settings *steady,
                           swim_map_progress progress, void *user)
{
    swim_status st = swim_map_identify_steady(map, robot, amplitude, max_rate,
                                              grid, steady, progress, user);
    if (st != SWIM_OK)
        return st;
    st = swim_map_identify_transients(map, progress, user);
    if (st == SWIM_OK)
        st = swim_map_prepare(map);
    if (st != SWIM_OK)
        swim_map_free(map);
    return st;
}


static double clamp(double v, double lo, double hi)
{
    return v < lo ? lo : v > hi ? hi : v;
}

double swim_map_eval(const swim_map *map, swim_map_field f, double omega1,
                     double omega2, double *d1, double *d2)
{
    double lo = map->grid.omega_min, hi = map->grid.omega_max;
    return swim_spline2d_eval(&map->field[f], clamp(omega1, lo, hi),
                              clamp(omega2, lo, hi), d1, d2);
}

int swim_map_admissible(const swim_map *map, double w1, double w2)
{
    double lo = map->grid.omega_min, hi = map->grid.omega_max;
    double top = map->max_rate / fabs(map->amplitude) * (1 + 1e-12);
    return w1 >= lo && w1 <= hi && w2 >= lo && w2 <= hi && w1 <= top && w2 <= top;
}

static double forward_speed(const swim_map *m, double w1, double w2)
{
    return swim_map_eval(m, SWIM_MAP_DFORWARD, w1, w2, NULL, NULL) /
           swim_map_eval(m, SWIM_MAP_PERIOD, w1, w2, NULL, NULL);
}

/* On the line omega1 = w1, the omega2 where dtheta = target, by bisection
 * on a bracket found by scanning (dtheta need not be monotone). */
static int turn_on_line(const swim_map *m, double w1, double lo, double hi,
                        double target, double *w2)
{
    const int scan = 64;
    double a = lo, fa = swim_map_eval(m, SWIM_MAP_DTHETA, w1, lo, NULL, NULL) - target;
    int found = 0;
    double best_speed = -INFINITY;
    for (int k = 1; k <= scan; k++) {
        double b = lo + (hi - lo) * k / scan;
        double fb = swim_map_eval(m, SWIM_MAP_DTHETA, w1, b, NULL, NULL) - target;
        if ((fa <= 0 && fb >= 0) || (fa >= 0 && fb <= 0)) {
            double x0 = a, x1 = b, f0 = fa;
            for (int it = 0; it < 60; it++) {
                double xm = 0.5 * (x0 + x1);
                double fm = swim_map_eval(m, SWIM_MAP_DTHETA, w1, xm, NULL, NULL) - target;
                if ((f0 <= 0) == (fm <= 0)) {
                    x0 = xm;
                    f0 = fm;
                } else {
                    x1 = xm;
                }
            }
            double root = 0.5 * (x0 + x1);
            double sp = forward_speed(m, w1, root);
            if (sp > best_speed) {
                best_speed = sp;
                *w2 = root;
                found = 1;
            }
        }
        a = b;
        fa = fb;
    }
    return found;
}

swim_status swim_map_gait_for_turn(const swim_map *map, double dtheta,
                                   double *omega1, double *omega2,
                                   double *achieved)
{
    double lo = map->grid.omega_min;
    double hi = fmin(map->grid.omega_max, map->max_rate / fabs(map->amplitude));
    if (!(hi > lo) || !isfinite(dtheta))
        return SWIM_ERR_INVALID;
    const int lines = 96;
    double best = -INFINITY, bw1 = lo, bw2 = lo;
    /* the reachable range of turns, for a target beyond it */
    double tmin = INFINITY, tmax = -INFINITY, w_tmin[2] = {lo, lo}, w_tmax[2] = {lo, lo};
    for (int k = 0; k <= lines; k++) {
        double w1 = lo + (hi - lo) * k / lines, w2;
        for (int e = 0; e < 2; e++) {
            double we = e ? hi : lo;
            double t = swim_map_eval(map, SWIM_MAP_DTHETA, w1, we, NULL, NULL);
            if (t < tmin)
                tmin = t, w_tmin[0] = w1, w_tmin[1] = we;
            if (t > tmax)
                tmax = t, w_tmax[0] = w1, w_tmax[1] = we;
        }
        if (turn_on_line(map, w1, lo, hi, dtheta, &w2)) {
            double sp = forward_speed(map, w1, w2);
            if (sp > best)
                best = sp, bw1 = w1, bw2 = w2;
        }
    }
    if (best == -INFINITY) { /* out of reach: the strongest turn that way */
        const double *w = dtheta < tmin ? w_tmin : w_tmax;
        bw1 = w[0];
        bw2 = w[1];
    } else {
        /* refine along omega1 by golden section on the speed */
        double a = fmax(lo, bw1 - (hi - lo) / lines), b = fmin(hi, bw1 + (hi - lo) / lines);
        const double g = 0.6180339887498949;
        for (int it = 0; it < 40; it++) {
            double c = b - g * (b - a), d = a + g * (b - a), w2c, w2d;
            double sc = turn_on_line(map, c, lo, hi, dtheta, &w2c) ? forward_speed(map, c, w2c) : -INFINITY;
            double sd = turn_on_line(map, d, lo, hi, dtheta, &w2d) ? forward_speed(map, d, w2d) : -INFINITY;
            if (sc > best)
                best = sc, bw1 = c, bw2 = w2c;
            if (sd > best)
                best = sd, bw1 = d, bw2 = w2d;
            if (sc >= sd)
                b = d;
            else
                a = c;
        }
    }
    *omega1 = bw1;
    *omega2 = bw2;
    *achieved = swim_map_eval(map, SWIM_MAP_DTHETA, bw1, bw2, NULL, NULL);
    return SWIM_OK;
}

/* Catmull-Rom weights of the four nodes k-1..k+2 around u in [k, k+1]
 * (u in node units), and of their derivative in u. */
static void hermite_weights(double t, double w[4], double dw[4])
{
    double t2 = t * t, t3 = t2 * t;
    w[0] = 0.5 * (-t3 + 2 * t2 - t);
    w[1] = 0.5 * (3 * t3 - 5 * t2 + 2);
    w[2] = 0.5 * (-3 * t3 + 4 * t2 + t);
    w[3] = 0.5 * (t3 - t2);
    dw[0] = 0.5 * (-3 * t2 + 4 * t - 1);
    dw[1] = 0.5 * (9 * t2 - 10 * t);
    dw[2] = 0.5 * (-9 * t2 + 8 * t + 1);
    dw[3] = 0.5 * (3 * t2 - 2 * t);
}

/* Where h0 falls among the table's nodes: the four nodes used (clamped at
 * the ends, where a missing node is mirrored linearly) and the weights. */
typedef struct {
    int node[4];
    double w[4], dw[4];     /* dw already per unit of h0 */
} h0_weights;

static void h0_locate(const swim_map *map, double h0, h0_weights *hw)
{
    int m = map->grid.h0_points;
    double step = (map->h0_max - map->h0_min) / (m - 1), t;
    int k;
    swim_grid_cell((h0 - map->h0_min) / step, m, &k, &t);
    hermite_weights(t, hw->w, hw->dw);
    for (int q = 0; q < 4; q++) {
        int node = k - 1 + q;
        hw->node[q] = node < 0 ? 0 : node > m - 1 ? m - 1 : node;
        hw->dw[q] /= step;
    }
    /* p[-1] = 2 p0 - p1 and p[m] = 2 p[m-1] - p[m-2], folded into the weights */
    if (k == 0) {
        hw->w[1] += 2 * hw->w[0], hw->w[2] -= hw->w[0], hw->w[0] = 0;
        hw->dw[1] += 2 * hw->dw[0], hw->dw[2] -= hw->dw[0], hw->dw[0] = 0;
    }
    if (k == m - 2) {
        hw->w[2] += 2 * hw->w[3], hw->w[1] -= hw->w[3], hw->w[3] = 0;
        hw->dw[2] += 2 * hw->dw[3], hw->dw[1] -= hw->dw[3], hw->dw[3] = 0;
    }
}

void swim_map_transient_all(const swim_map *map, double omega1, double omega2,
                            double h0, double v[SWIM_TR_NFIELDS],
                            double d1[SWIM_TR_NFIELDS], double d2[SWIM_TR_NFIELDS],
                            double dh[SWIM_TR_NFIELDS])
{
    double lo = map->grid.omega_min, hi = map->grid.omega_max;
    swim_spline2d_at at;
    swim_spline2d_locate(&map->tr[0][0], fmin(hi, fmax(lo, omega1)),
                         fmin(hi, fmax(lo, omega2)), &at);
    h0_weights hw;
    h0_locate(map, h0, &hw);
    for (int f = 0; f < SWIM_TR_NFIELDS; f++) {
        double val = 0, g1 = 0, g2 = 0, gh = 0;
        for (int q = 0; q < 4; q++) {
            if (hw.w[q] == 0 && hw.dw[q] == 0)
                continue;
            double p1, p2;
            double p = swim_spline2d_apply(&map->tr[f][hw.node[q]], &at, &p1, &p2);
            val += hw.w[q] * p;
            g1 += hw.w[q] * p1;
            g2 += hw.w[q] * p2;
            gh += hw.dw[q] * p;
        }
        v[f] = val;
        if (d1)
            d1[f] = g1;
        if (d2)
            d2[f] = g2;
        if (dh)
            dh[f] = gh;
    }
}

double swim_map_transient(const swim_map *map, swim_transient_field f,
                          double omega1, double omega2, double h0,
                          double *d1, double *d2, double *dh)
{
    double v[SWIM_TR_NFIELDS], g1[SWIM_TR_NFIELDS], g2[SWIM_TR_NFIELDS],
        gh[SWIM_TR_NFIELDS];
    swim_map_transient_all(map, omega1, omega2, h0, v, g1, g2, gh);
    if (d1)
        *d1 = g1[f];
    if (d2)
        *d2 = g2[f];
    if (dh)
        *dh = gh[f];
    return v[f];
}

void swim_map_start_rest(double x, double y, double heading, swim_map_start *s)
{
    s->theta_start = heading;
    s->h0 = 0.0;
    s->x = x;
    s->y = y;
}

/* One cycle from `now` on the table: the cycle-mean heading and the start
 * of the next cycle. */
void swim_map_step(const swim_map *map, const swim_map_start *now, double w1,
                   double w2, double *heading_mean, swim_map_start *next)
{
    double v[SWIM_TR_NFIELDS];
    swim_map_transient_all(map, w1, w2, now->h0, v, NULL, NULL, NULL);
    double hm = now->theta_start + v[SWIM_TR_OFFSET];
    double f = v[SWIM_TR_DFORWARD], l = v[SWIM_TR_DLATERAL];
    swim_map_start s;
    s.theta_start = now->theta_start + v[SWIM_TR_DTHETA];
    s.h0 = v[SWIM_TR_HEND];
    s.x = now->x - sin(hm) * f + cos(hm) * l;
    s.y = now->y + cos(hm) * f + sin(hm) * l;
    *heading_mean = hm;
    *next = s;
}

void swim_map_correct(const swim_map *map, double h0, double w1, double w2,
                      double heading_mean, double x, double y,
                      swim_map_start *next)
{
    double v[SWIM_TR_NFIELDS];
    swim_map_transient_all(map, w1, w2, h0, v, NULL, NULL, NULL);
    next->theta_start = heading_mean - v[SWIM_TR_OFFSET] + v[SWIM_TR_DTHETA];
    next->h0 = v[SWIM_TR_HEND];
    next->x = x;
    next->y = y;
}
