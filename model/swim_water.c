/* The current where and when the robot is: steps, gradient, gust. */
#include "swim_water.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int swim_water_varies(const swim_water *w)
{
    return w->n_changes > 0 || w->gust_sigma > 0 || w->gradient[0] != 0 ||
           w->gradient[1] != 0 || w->gradient[2] != 0 || w->gradient[3] != 0;
}

void swim_water_at(const swim_water *w, double base_x, double base_y, const swim_gust *g,
                   double t, double x, double y, double *cx, double *cy)
{
    double ux = base_x, uy = base_y;
    for (int i = 0; i < w->n_changes && w->change[i].t <= t; i++) {
        ux = w->change[i].vx;
        uy = w->change[i].vy;
    }
    swim_flow f = {{w->gradient[0], w->gradient[1], w->gradient[2], w->gradient[3]},
                   g && g->n > 0 ? g : NULL, 1, 1};
    swim_flow_add(&f, t, x, y, &ux, &uy);
    *cx = ux;
    *cy = uy;
}

swim_status swim_water_add_change(swim_water *w, double t, double vx, double vy)
{
    if (w->n_changes == SWIM_WATER_MAX_CHANGES ||
        (w->n_changes > 0 && !(t > w->change[w->n_changes - 1].t)))
        return SWIM_ERR_INVALID;
    w->change[w->n_changes++] = (swim_current_change){t, vx, vy};
    return SWIM_OK;
}

/* ---- the gust ------------------------------------------------------------ */

swim_status swim_gust_init(swim_gust *g, const swim_water *w)
{
    memset(g, 0, sizeof *g);
    if (!(w->gust_sigma > 0 && w->gust_tau > 0))
        return SWIM_OK;
    /* a tenth of the correlation time resolves the process; nodes closer
     * than 10 ms would only cost memory */
    g->dt = fmax(w->gust_tau / 10, 0.01);
    g->decay = exp(-g->dt / w->gust_tau);
    g->kick = w->gust_sigma * sqrt(1 - g->decay * g->decay);
    swim_rng_seed(&g->rng, w->seed ^ 0x6a09e667f3bcc909ULL);
    g->cap = 1024;
    g->gx = malloc(sizeof(double) * (size_t)g->cap);
    g->gy = malloc(sizeof(double) * (size_t)g->cap);
    if (!g->gx || !g->gy) {
        swim_gust_free(g);
        return SWIM_ERR_NOMEM;
    }
    /* the process in its stationary state from the start */
    g->gx[0] = w->gust_sigma * swim_rng_gaussian(&g->rng);
    g->gy[0] = w->gust_sigma * swim_rng_gaussian(&g->rng);
    g->n = 1;
    return SWIM_OK;
}

void swim_gust_free(swim_gust *g)
{
    free(g->gx);
    free(g->gy);
    g->gx = g->gy = NULL;
    g->n = g->cap = 0;
}

swim_status swim_gust_cover(swim_gust *g, double t_end)
{
    if (g->n == 0)
        return SWIM_OK;
    long need = (long)ceil(t_end / g->dt) + 2;
    if (need > g->cap) {
        long cap = g->cap;
        while (cap < need)
            cap *= 2;
        double *gx = realloc(g->gx, sizeof(double) * (size_t)cap);
        if (gx)
            g->gx = gx;
        double *gy = gx ? realloc(g->gy, sizeof(double) * (size_t)cap) : NULL;
        if (!gx || !gy)
            return SWIM_ERR_NOMEM;
        g->gy = gy;
        g->cap = cap;
    }
    /* the exact discretisation of the Ornstein-Uhlenbeck process */
    for (; g->n < need; g->n++) {
        g->gx[g->n] = g->decay * g->gx[g->n - 1] + g->kick * swim_rng_gaussian(&g->rng);
        g->gy[g->n] = g->decay * g->gy[g->n - 1] + g->kick * swim_rng_gaussian(&g->rng);
    }
    return SWIM_OK;
}

static double catmull_rom(double p0, double p1, double p2, double p3, double f)
{
    return p1 + 0.5 * f * (p2 - p0 + f * (2 * p0 - 5 * p1 + 4 * p2 - p3 + f * (3 * (p1 - p2) + p3 - p0)));
}

void swim_gust_at(const swim_gust *g, double t, double *gx, double *gy)
{
    if (g->n == 0) {
        *gx = *gy = 0;
        return;
    }
    double u = t / g->dt;
    long k = (long)floor(u);
    if (k < 0)
        k = 0, u = 0;
    if (k >= g->n - 1) {
        *gx = g->gx[g->n - 1];
        *gy = g->gy[g->n - 1];
        return;
    }
    /* Catmull-Rom through the nodes: continuous with its slope, so that the
     * integrator's steps are not cut at every node */
    double f = u - (double)k;
    long a = k > 0 ? k - 1 : 0, d = k + 2 < g->n ? k + 2 : g->n - 1;
    *gx = catmull_rom(g->gx[a], g->gx[k], g->gx[k + 1], g->gx[d], f);
    *gy = catmull_rom(g->gy[a], g->gy[k], g->gy[k + 1], g->gy[d], f);
}
