/* Identification of the map from the full model: the steady states by
 * continuation (OpenMP), then the transient table. */
#include "swim_map.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "swim_geom.h"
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

/* Solves points 1..n-1 of a line (stride apart in map->point), each from
 * the ones before it, on one simulator. The first point must be solved. */
static swim_status solve_line(build_ctx *b, swim_sim *sim, int first, int stride, int is_row,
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
        swim_status st = swim_steady_solve(sim, &m->steady, w1, w2, z0, mem, &pts[k * stride]);
        if (st != SWIM_OK)
            return st;
        if (snapshots)
            snapshots[k] = *mem;
        tick(b, "steady");
    }
    return SWIM_OK;
}

/* One row of the transient table: every (gait, h0) node of row i. */
static swim_status transient_row(build_ctx *b, swim_sim *sim, int i)
{
    swim_map *m = b->map;
    int n = m->n, np = m->grid.h0_points;
    for (int j = 0; j < n; j++) {
        const swim_steady_cycle *p = &m->point[i * n + j];
        for (int k = 0; k < np; k++) {
            double z[SWIM_Z_MAX], zn[SWIM_Z_MAX];
            memcpy(z, p->z, sizeof z);
            z[0] = swim_map_h0_node(m, k);
            swim_cycle c;
            swim_status s = swim_steady_strobe(sim, p->omega1, p->omega2, z, zn, &c);
            if (s != SWIM_OK)
                return s;
            double *t = swim_map_transient_at(m, i, j, k);
            double hm = c.theta_mean;
            double dx = c.state_end[SWIM_S_X], dy = c.state_end[SWIM_S_Y];
            t[SWIM_TR_DTHETA] = c.state_end[SWIM_S_THETA];
            t[SWIM_TR_OFFSET] = hm;
            t[SWIM_TR_HEND] = zn[0];
            swim_to_heading_frame(hm, dx, dy, &t[SWIM_TR_DFORWARD], &t[SWIM_TR_DLATERAL]);
        }
        tick(b, "transients");
    }
    return SWIM_OK;
}

/* The first failure of a parallel loop's rows, in row order: each row
 * writes only its own status, so no thread reads what another writes. */
static swim_status first_failure(const swim_status *row, int n)
{
    for (int i = 0; i < n; i++)
        if (row[i] != SWIM_OK)
            return row[i];
    return SWIM_OK;
}

/* The h0 range covers rest (h0 = 0, the first cycle) and every steady h0,
 * with a margin. Each (gait, h0) node is one cycle from that h0 and the
 * gait's steady velocity and flap. */
static swim_status build_transients(build_ctx *b)
{
    swim_map *m = b->map;
    int n = m->n;
    double lo = 0, hi = 0;
    for (int k = 0; k < n * n; k++) {
        lo = fmin(lo, m->point[k].z[0]);
        hi = fmax(hi, m->point[k].z[0]);
    }
    double pad = 0.05 * (hi - lo) + 1e-3;
    m->h0_min = lo - pad;
    m->h0_max = hi + pad;
    swim_status *row = malloc(sizeof *row * n);
    if (!row)
        return SWIM_ERR_NOMEM;
#pragma omp parallel
    {
        swim_sim sim;
        swim_status mine = swim_steady_sim_init(&sim, &m->robot, m->amplitude, &m->steady);
#pragma omp for schedule(dynamic)
        for (int i = 0; i < n; i++)
            row[i] = mine == SWIM_OK ? transient_row(b, &sim, i) : mine;
        swim_sim_free(&sim);
    }
    swim_status st = first_failure(row, n);
    free(row);
    return st;
}

/* The corner from rest, then the first column (omega2 = min) along
 * omega1: the start of every row. */
static swim_status first_column(build_ctx *b, swim_steady_memory *row_mem)
{
    swim_map *map = b->map;
    int nz = swim_steady_dim(&map->robot);
    double rest[SWIM_Z_MAX];
    swim_steady_rest(nz, rest);
    swim_steady_memory column_mem;
    swim_steady_memory_init(&column_mem, nz);
    swim_sim sim;
    swim_status st = swim_steady_sim_init(&sim, &map->robot, map->amplitude, &map->steady);
    double w0 = swim_map_node(&map->grid, 0);
    if (st == SWIM_OK)
        st = swim_steady_solve(&sim, &map->steady, w0, w0, rest, &column_mem, &map->point[0]);
    row_mem[0] = column_mem;
    if (st == SWIM_OK) {
        tick(b, "steady");
        st = solve_line(b, &sim, 0, map->n, 0, 0, &column_mem, row_mem);
    }
    swim_sim_free(&sim);
    return st;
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
    int n = map->n;
    build_ctx b = {map, progress, user, 0};
    swim_steady_memory *row_mem = malloc(sizeof *row_mem * n);
    swim_status *row = malloc(sizeof *row * n);
    st = row_mem && row ? first_column(&b, row_mem) : SWIM_ERR_NOMEM;
    /* Every row starts with the Jacobian of its first point's column
     * neighbour; rows are independent of one another. */
    if (st == SWIM_OK) {
#pragma omp parallel
        {
            swim_sim sim;
            swim_status mine = swim_steady_sim_init(&sim, robot, amplitude, steady);
#pragma omp for schedule(dynamic)
            for (int i = 0; i < n; i++) {
                swim_steady_memory mem = row_mem[i];
                row[i] = mine == SWIM_OK ? solve_line(&b, &sim, i * n, 1, 1, i, &mem, NULL) : mine;
            }
            swim_sim_free(&sim);
        }
        st = first_failure(row, n);
    }
    free(row_mem);
    free(row);
    if (st != SWIM_OK)
        swim_map_free(map);
    return st;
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


