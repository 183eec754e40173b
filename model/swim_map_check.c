/* The map's one-cycle-ahead predictions against the full model. */
#include "swim_map_check.h"

#include <math.h>
#include <stdlib.h>

#include "swim_geom.h"
#include "swim_rng.h"

const char *const swim_sequence_names[SWIM_SEQ_COUNT] = {"random", "small", "jumps"};

/* The gait of cycle k of a sequence. */
static void next_gait(const swim_map *m, swim_sequence_kind kind, swim_rng *r,
                      int k, double *w1, double *w2)
{
    double lo = m->grid.omega_min;
    double hi = fmin(m->grid.omega_max, m->max_rate / fabs(m->amplitude));
    switch (kind) {
    case SWIM_SEQ_RANDOM:
        *w1 = lo + (hi - lo) * swim_rng_uniform(r);
        *w2 = lo + (hi - lo) * swim_rng_uniform(r);
        break;
    case SWIM_SEQ_SMALL:
        if (k == 0) {
            *w1 = *w2 = 0.5 * (lo + hi);
        } else {
            *w1 = fmin(hi, fmax(lo, *w1 + 0.6 * (swim_rng_uniform(r) - 0.5)));
            *w2 = fmin(hi, fmax(lo, *w2 + 0.6 * (swim_rng_uniform(r) - 0.5)));
        }
        break;
    default: { /* blocks of 2-5 straight cycles, then 1-3 of a hard turn */
        static const int pattern = 8;
        int phase = k % pattern;
        double u = swim_rng_uniform(r);
        if (phase < 5 && !(phase >= 2 && u < 0.3)) {
            *w1 = *w2 = hi;
        } else if (u < 0.5) {
            *w1 = hi;
            *w2 = lo;
        } else {
            *w1 = lo;
            *w2 = hi;
        }
    }
    }
}

/* The steady map's one-cycle prediction of the cycle-mean heading and end
 * position, from the measured cycle before. */
static void predict_steady(const swim_map *m, double pw1, double pw2, double w1,
                           double w2, const swim_cycle *prev, double *hm,
                           double *x, double *y)
{
    double start = prev->theta_mean -
                   swim_map_eval(m, SWIM_MAP_OFFSET, pw1, pw2, NULL, NULL) +
                   swim_map_eval(m, SWIM_MAP_DTHETA, pw1, pw2, NULL, NULL);
    *hm = start + swim_map_eval(m, SWIM_MAP_OFFSET, w1, w2, NULL, NULL);
    double f = swim_map_eval(m, SWIM_MAP_DFORWARD, w1, w2, NULL, NULL);
    double l = swim_map_eval(m, SWIM_MAP_DLATERAL, w1, w2, NULL, NULL);
    *x = prev->state_end[SWIM_S_X] - sin(*hm) * f + cos(*hm) * l;
    *y = prev->state_end[SWIM_S_Y] + cos(*hm) * f + sin(*hm) * l;
}

static swim_status check_with(swim_sim *sim, const swim_map *map,
                              swim_sequence_kind kind, int cycles, uint64_t seed,
                              int steady_only, swim_prediction_error *out)
{
    swim_status st;
    swim_rng rng;
    swim_rng_seed(&rng, seed);
    double w1 = 0, w2 = 0, pw1 = 0, pw2 = 0;
    swim_cycle c, prev = {0};
    swim_map_start start;
    swim_map_start_rest(0, 0, 0, &start);
    double sh = 0, sp = 0;
    out->cycles = 0;
    out->heading_max = out->position_max = 0;
    for (int k = 0; k < cycles; k++) {
        next_gait(map, kind, &rng, k, &w1, &w2);
        if ((st = swim_sim_cycle(sim, w1, w2, NULL, &c)) != SWIM_OK)
            return st;
        double hm, px, py;
        swim_map_start pred;
        swim_map_step(map, &start, w1, w2, &hm, &pred);
        px = pred.x;
        py = pred.y;
        if (steady_only)
            predict_steady(map, pw1, pw2, w1, w2, &prev, &hm, &px, &py);
        if (k >= 2) {
            double eh = fabs(swim_wrap_angle(c.theta_mean - hm));
            double ep = hypot(c.state_end[SWIM_S_X] - px, c.state_end[SWIM_S_Y] - py);
            sh += eh * eh;
            sp += ep * ep;
            out->heading_max = fmax(out->heading_max, eh);
            out->position_max = fmax(out->position_max, ep);
            out->cycles++;
        }
        /* the controller's view: correct with what was measured */
        swim_map_correct(map, start.h0, w1, w2, c.theta_mean,
                         c.state_end[SWIM_S_X], c.state_end[SWIM_S_Y], &start);
        prev = c;
        pw1 = w1;
        pw2 = w2;
    }
    out->heading_rms = out->cycles ? sqrt(sh / out->cycles) : 0;
    out->position_rms = out->cycles ? sqrt(sp / out->cycles) : 0;
    return SWIM_OK;
}

static swim_status check(const swim_map *map, const swim_sim_settings *set,
                         swim_sequence_kind kind, int cycles, uint64_t seed,
                         int steady_only, swim_prediction_error *out)
{
    swim_sim sim;
    swim_pose origin = {0, 0, 0};
    swim_sim_settings s = *set;
    s.sample_dt = 0;
    swim_status st = swim_sim_init(&sim, &map->robot, map->amplitude, &s, origin);
    if (st == SWIM_OK)
        st = check_with(&sim, map, kind, cycles, seed, steady_only, out);
    swim_sim_free(&sim);
    return st;
}

swim_status swim_map_check_sequence(const swim_map *map,
                                    const swim_sim_settings *set,
                                    swim_sequence_kind kind, int cycles,
                                    uint64_t seed, swim_prediction_error *out)
{
    return check(map, set, kind, cycles, seed, 0, out);
}

swim_status swim_map_check_sequence_steady(const swim_map *map,
                                           const swim_sim_settings *set,
                                           swim_sequence_kind kind, int cycles,
                                           uint64_t seed,
                                           swim_prediction_error *out)
{
    return check(map, set, kind, cycles, seed, 1, out);
}
