/* Helpers the unit tests share: the paper robot and short runs. */
#include "support.h"

void test_setup_paper(swim_robot *r, swim_sim_settings *s, double rtol)
{
    swim_robot_preset("paper", r);
    swim_sim_settings_default(s);
    s->rtol = rtol;
    s->atol = rtol * 1e-2;
    s->sample_dt = 0;
}

swim_status test_cycles(swim_sim *sim, int n, double w1, double w2)
{
    for (int k = 0; k < n; k++) {
        swim_status st = swim_sim_cycle(sim, w1, w2, NULL, NULL);
        if (st != SWIM_OK)
            return st;
    }
    return SWIM_OK;
}

swim_status test_swim_on(const swim_robot *r, double amplitude, const swim_sim_settings *s,
                         const swim_sim *from, int n, double w1, double w2, double *end)
{
    swim_sim sim;
    double mid[SWIM_S_COUNT];
    swim_sim_state_si(from, mid);
    swim_status st = swim_sim_init(&sim, r, amplitude, s, (swim_pose){0, 0, 0});
    if (st == SWIM_OK) {
        swim_sim_set_state_si(&sim, mid);
        sim.t = from->t;
        sim.cycle_index = from->cycle_index;
        st = test_cycles(&sim, n, w1, w2);
        swim_sim_state_si(&sim, end);
    }
    swim_sim_free(&sim);
    return st;
}

swim_status test_swim(const swim_robot *r, double amplitude,
                      const swim_sim_settings *s, double w1, double w2, int n,
                      swim_cycle *last, swim_cycle *prev)
{
    swim_sim sim;
    swim_pose p = {0, 0, 0};
    swim_cycle c = {0}, b = {0};
    swim_status st = swim_sim_init(&sim, r, amplitude, s, p);
    for (int k = 0; k < n && st == SWIM_OK; k++) {
        b = c;
        st = swim_sim_cycle(&sim, w1, w2, NULL, &c);
    }
    swim_sim_free(&sim);
    if (last)
        *last = c;
    if (prev)
        *prev = b;
    return st;
}

swim_status test_paper_map(swim_robot *paper, int points, int h0_points, swim_map *map)
{
    const double amplitude = 45 * DEG, max_rate = 5.8;
    swim_robot_preset("paper", paper);
    swim_steady_settings s;
    swim_steady_settings_default(&s);
    swim_map_grid g = {1.0, max_rate / amplitude, points, h0_points};
    return swim_map_build(map, paper, amplitude, max_rate, &g, &s, NULL, NULL);
}
