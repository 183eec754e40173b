/* The MPC's cost: solve time per cycle on the square course in closed loop
 * against the full model, for several NLopt algorithms (horizon 6) and
 * horizons 1..10 (default algorithm), as a share of the cruise gait's
 * period; and what each does to the course. A benchmark, not a test. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "course.h"
#include "swim_loop.h"

static swim_map map;
static swim_turn_table table;

static void run(nlopt_algorithm alg, int horizon, swim_loop_result *r)
{
    swim_route route;
    swim_route_settings rs = {0.1, 0.3, 0};
    swim_point start = {0, 0}, wp[4] = {{0, 1}, {-1, 1}, {-1, 0}, {0, 0}};
    swim_route_init(&route, &rs, start, wp, 4);
    swim_course course = {swim_course_from_route, &route};
    swim_loop_settings s;
    memset(&s, 0, sizeof s);
    s.kind = SWIM_CTRL_MPC;
    s.map = &map;
    s.table = &table;
    swim_mpc_settings_default(&s.mpc);
    s.mpc.algorithm = alg;
    s.mpc.horizon = horizon;
    swim_pid_gains_default(&s.pid);
    swim_robot_preset("paper", &s.plant);
    s.amplitude = M_PI / 4;
    swim_sim_settings_default(&s.sim);
    s.sim.sample_dt = 0;
    s.max_time = 300;
    swim_loop_run(&s, &course, r);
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
    printf("MPC on the square course (41 x 41 map); cruise period %.3f s\n\n", period_us * 1e-6);
    printf("| algorithm | horizon | solve median (us) | solve max (us) | median / period | "
           "time (s) | heading RMS (deg) | cross-track RMS (m) | fallbacks |\n");
    printf("|---|---|---|---|---|---|---|---|---|\n");
    nlopt_algorithm algs[] = {NLOPT_LD_LBFGS, NLOPT_LD_MMA, NLOPT_LD_SLSQP, NLOPT_LN_BOBYQA,
                              NLOPT_LN_COBYLA, NLOPT_LN_SBPLX};
    for (size_t a = 0; a < sizeof algs / sizeof algs[0]; a++)
        for (int h = 1; h <= 10; h++) {
            if (h != 6 && algs[a] != NLOPT_LD_LBFGS)
                continue;
            swim_loop_result r;
            run(algs[a], h, &r);
            printf("| %s | %d | %.0f | %.0f | %.4f %% | %.1f | %.2f | %.4f | %ld |\n",
                   nlopt_algorithm_to_string(algs[a]), h, r.solve_us_median, r.solve_us_max,
                   100 * r.solve_us_median / period_us, r.time, r.heading_rms * 180 / M_PI,
                   r.cross_rms, r.fallbacks);
        }
    swim_map_free(&map);
    return 0;
}
