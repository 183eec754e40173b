/* Map identification: simulated cycles per grid point and wall time of
 * each way to find the steady states, side by side (41 x 41, residual
 * 1e-9), for the paper preset and the lighter body drag wet_height = 0.035.
 * Prints a Markdown table. A benchmark, not a test: nothing here fails on
 * a time. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "swim_map.h"

static double wall(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

typedef struct {
    double cycles_per_point, seconds;
    int converged, total, most;
} result;

static void summarise(const swim_map *m, double t, result *r)
{
    long c = 0;
    r->most = 0;
    for (int k = 0; k < m->n * m->n; k++) {
        c += m->point[k].cycles;
        if (m->point[k].cycles > r->most)
            r->most = m->point[k].cycles;
    }
    r->total = m->n * m->n;
    r->cycles_per_point = (double)c / r->total;
    r->seconds = t;
    r->converged = swim_map_converged_count(m);
}

/* Every point on its own from rest, forward iteration: the naive way. */
static void naive(const swim_robot *rb, const swim_map_grid *g,
                  const swim_steady_settings *s0, result *r)
{
    swim_map m;
    swim_map_alloc(&m, g);
    swim_steady_settings s = *s0;
    s.method = SWIM_STEADY_FORWARD;
    int n = g->points;
    double t = wall();
#pragma omp parallel
    {
        swim_sim sim;
        swim_steady_sim_init(&sim, rb, M_PI / 4, &s);
#pragma omp for schedule(dynamic)
        for (int k = 0; k < n * n; k++) {
            double rest[SWIM_Z_MAX] = {0};
            swim_steady_solve(&sim, &s, swim_map_node(g, k / n), swim_map_node(g, k % n), rest,
                              NULL, &m.point[k]);
        }
        swim_sim_free(&sim);
    }
    summarise(&m, wall() - t, r);
    swim_map_free(&m);
}

static void continuation(const swim_robot *rb, const swim_map_grid *g,
                         const swim_steady_settings *s0, swim_steady_method method,
                         result *r)
{
    swim_map m;
    swim_steady_settings s = *s0;
    s.method = method;
    double t = wall();
    swim_map_identify_steady(&m, rb, M_PI / 4, 5.8, g, &s, NULL, NULL);
    summarise(&m, wall() - t, r);
    swim_map_free(&m);
}

static void row(const char *variant, const char *method, const result *r)
{
    printf("| %s | %s | %.2f | %d | %.2f | %d/%d |\n", variant, method,
           r->cycles_per_point, r->most, r->seconds, r->converged, r->total);
}

int main(void)
{
    swim_steady_settings s;
    swim_steady_settings_default(&s);
    swim_map_grid g = {1.0, 5.8 / (M_PI / 4), 41, 9};
    printf("Map identification, %dx%d gaits, omega %.3g..%.3g rad/s, residual %.0e, "
           "integrator rtol %.0e\n\n", g.points, g.points, g.omega_min, g.omega_max,
           s.residual, s.sim.rtol);
    printf("| variant | method | cycles per point | most | wall s | converged |\n");
    printf("|---|---|---|---|---|---|\n");
    const char *names[2] = {"paper (wet_height 0.35)", "wet_height 0.035"};
    for (int v = 0; v < 2; v++) {
        swim_robot rb;
        swim_robot_preset("paper", &rb);
        if (v)
            rb.wet_height = 0.035;
        result r;
        continuation(&rb, &g, &s, SWIM_STEADY_BROYDEN, &r);
        row(names[v], "continuation + Broyden (default)", &r);
        continuation(&rb, &g, &s, SWIM_STEADY_NEWTON, &r);
        row(names[v], "continuation + Newton (FD Jacobian)", &r);
        continuation(&rb, &g, &s, SWIM_STEADY_FORWARD, &r);
        row(names[v], "continuation + forward iteration", &r);
        naive(&rb, &g, &s, &r);
        row(names[v], "naive: from rest, forward iteration", &r);
    }
    swim_map m;
    swim_robot rb;
    swim_robot_preset("paper", &rb);
    double t = wall();
    swim_map_build(&m, &rb, M_PI / 4, 5.8, &g, &s, NULL, NULL);
    printf("\nWhole map with its transient table (%d h0 nodes, one cycle each): %.2f s\n",
           g.h0_points, wall() - t);
    swim_map_free(&m);

    /* the interpolant against the full model at cell centres (every third
     * cell of the finer grids) */
    printf("\nInterpolant against the full model at cell centres (paper preset)\n\n"
           "| grid | dtheta max error (deg/cycle) | dforward max error (m) | offset max error (deg) |\n"
           "|---|---|---|---|\n");
    int sizes[3] = {11, 21, 41};
    swim_sim sim;
    swim_steady_sim_init(&sim, &rb, M_PI / 4, &s);
    for (int q = 0; q < 3; q++) {
        swim_map_grid gq = {1.0, 5.8 / (M_PI / 4), sizes[q], 9};
        swim_map_build(&m, &rb, M_PI / 4, 5.8, &gq, &s, NULL, NULL);
        double e0 = 0, e1 = 0, e2 = 0, rest[SWIM_Z_MAX] = {0};
        int every = sizes[q] > 20 ? 3 : 1;
        for (int i = 0; i < sizes[q] - 1; i += every)
            for (int j = 0; j < sizes[q] - 1; j += every) {
                double w1 = 0.5 * (swim_map_node(&gq, i) + swim_map_node(&gq, i + 1));
                double w2 = 0.5 * (swim_map_node(&gq, j) + swim_map_node(&gq, j + 1));
                swim_steady_cycle c;
                swim_steady_solve(&sim, &s, w1, w2, rest, NULL, &c);
                e0 = fmax(e0, fabs(swim_map_eval(&m, SWIM_MAP_DTHETA, w1, w2, 0, 0) - c.dtheta));
                e1 = fmax(e1, fabs(swim_map_eval(&m, SWIM_MAP_DFORWARD, w1, w2, 0, 0) - c.dforward));
                e2 = fmax(e2, fabs(swim_map_eval(&m, SWIM_MAP_OFFSET, w1, w2, 0, 0) - c.offset));
            }
        printf("| %d x %d | %.4f | %.2e | %.4f |\n", sizes[q], sizes[q], e0 * 180 / M_PI, e1,
               e2 * 180 / M_PI);
        swim_map_free(&m);
    }
    swim_sim_free(&sim);
    return 0;
}
