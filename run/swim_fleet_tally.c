/* What the fleet swam, from the plants' truth: separations, contacts and
 * the field against the true water. */
#include "swim_fleet_state.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "swim_cells.h"

#define SAMPLE_S 0.1
#define GRID_MAX 10000      /* points of the field's grid at most */
#define ALL_PAIRS_UP_TO 16  /* robots; beyond, neighbours by cells */

/* Robot R at t: its path between its cycle ends in straight lines, the
 * start before the first, the last end after it. *k is where the last
 * call found t (the samples come in order). */
static void where_at(const swim_fleet_robot *R, double t, long *k, double *x, double *y)
{
    if (R->n_path == 0 || t <= 0) {
        *x = R->F->sc0->fleet.x[R->i];
        *y = R->F->sc0->fleet.y[R->i];
        return;
    }
    while (*k < R->n_path && R->path[*k].t < t)
        (*k)++;
    if (*k >= R->n_path) {
        *x = R->path[R->n_path - 1].x;
        *y = R->path[R->n_path - 1].y;
        return;
    }
    double t0 = 0, x0 = R->F->sc0->fleet.x[R->i], y0 = R->F->sc0->fleet.y[R->i];
    if (*k > 0) {
        t0 = R->path[*k - 1].t;
        x0 = R->path[*k - 1].x;
        y0 = R->path[*k - 1].y;
    }
    const swim_fleet_point *b = &R->path[*k];
    double f = b->t > t0 ? (t - t0) / (b->t - t0) : 1;
    *x = x0 + f * (b->x - x0);
    *y = y0 + f * (b->y - y0);
}

/* Every pair closer than the cell to fn (all pairs for a few robots);
 * near: room for n indices. */
static void close_pairs(const swim_cells *c, const double *x, const double *y, int *near,
                        void (*fn)(void *, int, int, double), void *user)
{
    if (c->n <= ALL_PAIRS_UP_TO) {
        for (int i = 0; i < c->n; i++)
            for (int j = i + 1; j < c->n; j++)
                fn(user, i, j, hypot(x[i] - x[j], y[i] - y[j]));
        return;
    }
    for (int i = 0; i < c->n; i++) {
        int m = swim_cells_near(c, x[i], y[i], near, c->n);
        for (int k = 0; k < m; k++) {
            int j = near[k];
            double d = j > i ? hypot(x[i] - x[j], y[i] - y[j]) : INFINITY;
            if (d < c->cell)
                fn(user, i, j, d);
        }
    }
}

typedef struct {
    double least;
    int n;
    unsigned char *touching, *was; /* n x n */
    double contact;
    int contacts;
} pair_tally;

static void tally_pair(void *user, int i, int j, double d)
{
    pair_tally *p = user;
    p->least = fmin(p->least, d);
    if (d < p->contact) {
        long k = (long)i * p->n + j;
        p->touching[k] = 1;
        if (!p->was[k])
            p->contacts++;
    }
}

swim_status swim_fleet_tally_separation(swim_fleet_run *F)
{
    int n = F->n;
    double t_end = 0;
    for (int i = 0; i < n; i++)
        if (F->r[i].n_path)
            t_end = fmax(t_end, F->r[i].path[F->r[i].n_path - 1].t);
    long steps = (long)floor(t_end / SAMPLE_S) + 1;
    unsigned size = swim_cells_buckets(n);
    double *x = malloc(sizeof *x * (size_t)n), *y = malloc(sizeof *y * (size_t)n);
    long *k = calloc((size_t)n, sizeof *k), *cx = malloc(sizeof *cx * (size_t)n),
         *cy = malloc(sizeof *cy * (size_t)n);
    int *head = malloc(sizeof *head * size), *next = malloc(sizeof *next * (size_t)n),
        *near = malloc(sizeof *near * (size_t)n);
    unsigned char *a = calloc((size_t)n * (size_t)n, 1), *b = calloc((size_t)n * (size_t)n, 1);
    F->sep_t = malloc(sizeof *F->sep_t * (size_t)steps);
    F->sep_d = malloc(sizeof *F->sep_d * (size_t)steps);
    swim_status st = SWIM_ERR_NOMEM;
    if (x && y && k && cx && cy && head && next && near && a && b && F->sep_t && F->sep_d) {
        /* a cell of 1 m: a least distance beyond it is no concern, and
         * reported as the cell when no pair is closer */
        swim_cells c = {1.0, size - 1, head, next, cx, cy, 0};
        pair_tally p = {INFINITY, n, a, b, F->contact, 0};
        double least = INFINITY;
        for (long s = 0; s < steps; s++) {
            double t = s * SAMPLE_S;
            for (int i = 0; i < n; i++)
                where_at(&F->r[i], t, &k[i], &x[i], &y[i]);
            swim_cells_fill(&c, x, y, n);
            memset(p.touching, 0, (size_t)n * (size_t)n);
            p.least = n > ALL_PAIRS_UP_TO ? c.cell : INFINITY;
            close_pairs(&c, x, y, near, tally_pair, &p);
            unsigned char *tmp = p.was;
            p.was = p.touching;
            p.touching = tmp;
            F->sep_t[s] = t;
            F->sep_d[s] = p.least;
            least = fmin(least, p.least);
        }
        F->n_sep = steps;
        F->res->min_separation_m = n > 1 ? least : NAN;
        F->res->contacts = p.contacts;
        st = SWIM_OK;
    }
    free(x), free(y), free(k), free(cx), free(cy), free(head), free(next), free(near), free(a),
        free(b);
    return st;
}

void swim_fleet_extent(const swim_fleet_run *F, double *x0, double *x1, double *y0, double *y1)
{
    const swim_fleet_settings *f = &F->sc0->fleet;
    *x0 = *y0 = INFINITY;
    *x1 = *y1 = -INFINITY;
    for (int i = 0; i < F->n; i++) {
        *x0 = fmin(*x0, f->x[i]), *x1 = fmax(*x1, f->x[i]);
        *y0 = fmin(*y0, f->y[i]), *y1 = fmax(*y1, f->y[i]);
        for (long s = 0; s < F->r[i].n_path; s++) {
            *x0 = fmin(*x0, F->r[i].path[s].x), *x1 = fmax(*x1, F->r[i].path[s].x);
            *y0 = fmin(*y0, F->r[i].path[s].y), *y1 = fmax(*y1, F->r[i].path[s].y);
        }
    }
    double pad = 0.1;
    *x0 -= pad, *x1 += pad, *y0 -= pad, *y1 += pad;
}

swim_status swim_fleet_make_grid(swim_fleet_run *F)
{
    F->res->field_rms_grid_m_s = NAN;
    if (!F->field.fitted)
        return SWIM_OK;
    double x0, x1, y0, y1, h = F->sc0->fleet.field_spacing;
    swim_fleet_extent(F, &x0, &x1, &y0, &y1);
    while (((x1 - x0) / h + 1) * ((y1 - y0) / h + 1) > GRID_MAX)
        h *= 2;
    long nx = (long)floor((x1 - x0) / h + 1e-9) + 1, ny = (long)floor((y1 - y0) / h + 1e-9) + 1;
    if (!(F->grid = malloc(sizeof *F->grid * (size_t)(nx * ny))))
        return SWIM_ERR_NOMEM;
    F->grid_h = h;
    const swim_sim_settings *w = &F->sc0->sim;
    swim_gust g;
    int gust = swim_gust_init(&g, &w->water) == SWIM_OK &&
               swim_gust_cover(&g, F->res->time_s + 1) == SWIM_OK;
    double sum = 0;
    for (long i = 0; i < nx; i++)
        for (long j = 0; j < ny; j++) {
            swim_fleet_grid_point *q = &F->grid[F->n_grid++];
            q->x = x0 + i * h;
            q->y = y0 + j * h;
            swim_water_field_at(&F->field, q->x, q->y, &q->cx, &q->cy, &q->sigma);
            if (F->o->live) /* the tank's water is not known */
                q->tx = q->ty = NAN;
            else
                swim_water_at(&w->water, w->current_x, w->current_y, gust ? &g : NULL,
                              F->res->time_s, q->x, q->y, &q->tx, &q->ty);
            sum += (q->cx - q->tx) * (q->cx - q->tx) + (q->cy - q->ty) * (q->cy - q->ty);
        }
    swim_gust_free(&g);
    F->res->field_rms_grid_m_s = sqrt(sum / F->n_grid);
    return SWIM_OK;
}
