/* The MPC's cost on the square course in closed loop against the full
 * model: solve time per cycle for each NLopt algorithm (horizon 6) and for
 * horizons 1..10 (default algorithm), as a share of the cruise period, the
 * estimator's update per cycle (and horizon 6 without it), and for each
 * the optimality gap: at every cycle, the cost the algorithm reached
 * against the best of a dense multistart search of the same cost (LD_LBFGS
 * from 200 random starts and the usual ones), (J - J*) / J*. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "swim_course.h"
#include "swim_loop.h"
#include "swim_quantile.h"
#include "swim_rng.h"

static swim_map map;
static swim_turn_table table;

static double now_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e6 + ts.tv_nsec * 1e-3;
}

typedef struct {
    swim_mpc *m;
    swim_goal goal;
} problem;

static double cost(unsigned n, const double *u, double *g, void *data)
{
    (void)n;
    problem *p = data;
    return swim_mpc_cost(p->m, &p->goal, u, g);
}

/* The best cost a dense multistart search finds for the MPC's problem now. */
static double global_best(swim_mpc *m, int horizon, const swim_goal *goal, swim_rng *rng)
{
    int n = 2 * horizon;
    problem p = {m, *goal};
    nlopt_opt o = nlopt_create(NLOPT_LD_LBFGS, (unsigned)n);
    double lo = map.grid.omega_min, hi = fmin(map.grid.omega_max, map.max_rate / map.amplitude);
    nlopt_set_lower_bounds1(o, lo);
    nlopt_set_upper_bounds1(o, hi);
    nlopt_set_min_objective(o, cost, &p);
    nlopt_set_xtol_rel(o, 1e-8);
    nlopt_set_maxeval(o, 2000);
    double best = INFINITY, u[2 * SWIM_MPC_MAX_HORIZON];
    for (int s = 0; s < 203; s++) {
        for (int q = 0; q < n; q++) {
            if (s == 0)
                u[q] = table.cruise;
            else if (s == 1)
                u[q] = q % 2 ? lo : hi;
            else if (s == 2)
                u[q] = q % 2 ? hi : lo;
            else
                u[q] = lo + (hi - lo) * swim_rng_uniform(rng);
        }
        double J;
        if (nlopt_optimize(o, u, &J) > 0 && J < best)
            best = J;
    }
    nlopt_destroy(o);
    return best;
}

typedef struct {
    double median_us, max_us, est_us, gap_median, gap_max, heading_rms, cross_rms, time;
    int cycles;
} row;

/* The square in closed loop with this MPC; the gap at every cycle if asked. */
static void run(nlopt_algorithm alg, int horizon, int estimate, int with_gap, row *out)
{
    swim_route route;
    swim_route_settings rs = {0.1, 0.3, 0};
    swim_point start = {0, 0}, wp[4] = {{0, 1}, {-1, 1}, {-1, 0}, {0, 0}};
    swim_route_init(&route, &rs, start, wp, 4);
    swim_mpc_settings set;
    swim_mpc_settings_default(&set);
    set.algorithm = alg;
    set.horizon = horizon;
    set.max_time = 0;
    swim_estimator_settings es;
    swim_estimator_settings_default(&es);
    es.enabled = estimate;
    swim_mpc *m;
    char why[300];
    if (swim_mpc_new(&map, &table, &set, &es, &m, why, sizeof why) != SWIM_OK) {
        fprintf(stderr, "bench_mpc: %s refused\n", nlopt_algorithm_to_string(alg));
        exit(1);
    }
    swim_robot rb;
    swim_robot_preset("paper", &rb);
    swim_sim_settings ss;
    swim_sim_settings_default(&ss);
    ss.sample_dt = 0;
    swim_sim sim;
    swim_pose o = {0, 0, 0};
    swim_sim_init(&sim, &rb, M_PI / 4, &ss, o);
    swim_mpc_reset(m, 0, 0, 0);
    swim_rng rng;
    swim_rng_seed(&rng, 5);
    double us[400], est[400], gap[400], x = 0, y = 0, sh = 0, sc = 0;
    int k = 0;
    for (; k < 400 && swim_sim_time(&sim) < 300; k++) {
        swim_goal goal;
        int target;
        if (swim_course_from_route(&route, x, y, NAN, &goal, &target))
            break;
        double best = with_gap ? global_best(m, horizon, &goal, &rng) : NAN;
        swim_mpc_decision d;
        double t0 = now_us();
        swim_mpc_decide(m, &goal, &d);
        us[k] = now_us() - t0;
        gap[k] = with_gap ? (d.cost - best) / fmax(fabs(best), 1e-12) : 0;
        if (gap[k] < 0)
            gap[k] = 0; /* the MPC's own start beat the multistart */
        swim_cycle c;
        swim_sim_cycle(&sim, d.omega1, d.omega2, NULL, &c);
        x = c.state_end[SWIM_S_X];
        y = c.state_end[SWIM_S_Y];
        double e = swim_wrap_angle(goal.heading_ref - c.theta_mean);
        double cr = swim_cross_track(&goal.leg, x, y);
        sh += e * e;
        sc += cr * cr;
        t0 = now_us();
        swim_mpc_observe(m, c.theta_mean, x, y);
        est[k] = now_us() - t0;
    }
    swim_sort_doubles(us, k);
    swim_sort_doubles(est, k);
    out->est_us = swim_quantile_sorted(est, k, 0.5);
    swim_sort_doubles(gap, k);
    out->median_us = swim_quantile_sorted(us, k, 0.5);
    out->max_us = us[k - 1];
    out->gap_median = swim_quantile_sorted(gap, k, 0.5);
    out->gap_max = gap[k - 1];
    out->heading_rms = sqrt(sh / k) * 180 / M_PI;
    out->cross_rms = sqrt(sc / k);
    out->time = swim_sim_time(&sim);
    out->cycles = k;
    swim_mpc_free(m);
    swim_sim_free(&sim);
}

int main(void)
{
    swim_robot rb;
    swim_robot_preset("paper", &rb);
    swim_steady_settings st;
    swim_steady_settings_default(&st);
    swim_map_grid g = {1.0, 5.8 / (M_PI / 4), 41, 9};
    swim_map_build(&map, &rb, M_PI / 4, 5.8, &g, &st, NULL, NULL);
    swim_turn_table_build(&table, &map);
    double period_us = swim_gait_period(table.cruise, table.cruise) * 1e6;
    printf("MPC on the square course (41 x 41 map, NLopt time budget off); cruise period "
           "%.3f s\n\n", period_us * 1e-6);
    printf("| algorithm | horizon | estimator | solve median (us) | solve max (us) | "
           "median / period | estimator update median (us) | gap median | gap max | time (s) | "
           "heading RMS (deg) | cross-track RMS (m) |\n");
    printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    nlopt_algorithm algs[] = {NLOPT_LD_LBFGS, NLOPT_LD_MMA, NLOPT_LD_SLSQP, NLOPT_LN_BOBYQA,
                              NLOPT_LN_COBYLA, NLOPT_LN_SBPLX};
    for (size_t a = 0; a < sizeof algs / sizeof algs[0]; a++)
        for (int h = 1; h <= 10; h++)
            for (int estimate = 1; estimate >= 0; estimate--) {
                int first = a == 0 && h == 6;
                if ((h != 6 && a != 0) || (!estimate && !first))
                    continue;
                row r;
                run(algs[a], h, estimate, 1, &r);
                printf("| %s | %d | %s | %.0f | %.0f | %.4f %% | %.1f | %.3f %% | %.2f %% | %.1f | "
                       "%.2f | %.4f |\n",
                       nlopt_algorithm_to_string(algs[a]), h, estimate ? "on" : "off",
                       r.median_us, r.max_us, 100 * r.median_us / period_us, r.est_us,
                       100 * r.gap_median, 100 * r.gap_max, r.time, r.heading_rms, r.cross_rms);
            }
    swim_map_free(&map);
    return 0;
}
