/* The closed loop: course, controller, one cycle of the full model, measurement. */
#include "swim_loop.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "swim_rng.h"

#define DEG (M_PI / 180)

void swim_loop_settings_default(swim_loop_settings *s)
{
    s->max_time = 600;
    s->hold_cycles = 0;
    s->progress_window = 60;
    s->progress_min = 0.05;
    s->heading_noise = 0;
    s->heading_bias = 0;
    s->seed = 0;
}

#define LOOP(f) offsetof(swim_loop_settings, f)
static const swim_key run_keys[] = {
    SWIM_KEY_R("max_time", LOOP(max_time), 1.0, 1e-3, 1e6, 0, "s of simulated time at most"),
    SWIM_KEY_I("hold_cycles", LOOP(hold_cycles), 0, 1000000, "cycles swum after the course"),
    SWIM_KEY_R("progress_window", LOOP(progress_window), 1.0, 0, 1e6, 0,
               "s without progress towards the waypoint before the run stops (0: never)"),
    SWIM_KEY_R("progress_min", LOOP(progress_min), 1.0, 0, 1e3, 0,
               "m closer to the waypoint that count as progress"),
};
const swim_key_table swim_run_keys = SWIM_KEY_TABLE(run_keys);

static const swim_key sensor_keys[] = {
    SWIM_KEY_R("heading_noise_deg", LOOP(heading_noise), DEG, 0, 90, 0,
               "Gaussian noise on the measured heading, deg"),
    SWIM_KEY_R("heading_bias_deg", LOOP(heading_bias), DEG, -90, 90, 0,
               "bias of the measured heading, deg"),
    SWIM_KEY_L("seed", LOOP(seed), 0, 2147483647L, "seed of the noise"),
};
const swim_key_table swim_sensor_keys = SWIM_KEY_TABLE(sensor_keys);

swim_status swim_loop_settings_validate(const swim_loop_settings *s, const char **bad_key,
                                        char *why, size_t size)
{
    swim_status st = swim_keys_validate(&swim_run_keys, s, bad_key, why, size);
    return st == SWIM_OK ? swim_keys_validate(&swim_sensor_keys, s, bad_key, why, size) : st;
}

static const struct {
    const char *name;
} stop_names[] = {{"completed"}, {"max_time"}, {"no_progress"}, {"failed"}};
const swim_names swim_stop_reasons = SWIM_NAMES(stop_names);

const char *swim_stop_reason_name(swim_stop_reason r)
{
    return (size_t)r < swim_stop_reasons.count ? swim_names_name(&swim_stop_reasons, r) : "?";
}

static double now_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e6 + ts.tv_nsec * 1e-3;
}

/* The record of a cycle swum with goal g and decision d. */
static void record(swim_loop_cycle *rec, int k, const swim_cycle *c, double measured,
                   const swim_goal *g, const swim_ctrl_decision *d, int target,
                   double solve_us, int holding)
{
    rec->k = k;
    rec->t = c->t_end;
    rec->x = c->state_end[SWIM_S_X];
    rec->y = c->state_end[SWIM_S_Y];
    rec->heading_meas = measured;
    rec->heading_ref = g->heading_ref;
    rec->heading_true = c->theta_mean;
    rec->heading_err = swim_wrap_angle(g->heading_ref - c->theta_mean);
    rec->cross = swim_cross_track(&g->leg, rec->x, rec->y);
    rec->omega1 = d->omega1;
    rec->omega2 = d->omega2;
    rec->target = target;
    rec->solve_us = solve_us;
    rec->status = holding ? "hold" : d->status;
}

/* The course's next goal; *done when it has none (the last is held). */
static void next_goal(const swim_course *course, double x, double y, double measured,
                      swim_goal *goal, int *target, int *done)
{
    swim_goal next;
    if (*done)
        return;
    if (course->next(course->user, x, y, measured, &next, target))
        *done = 1;
    else
        *goal = next;
}

swim_status swim_loop_run(const swim_loop_config *cfg, swim_controller *ctrl,
                          const swim_course *course, swim_loop_result *out)
{
    const swim_loop_settings *s = &cfg->set;
    memset(out, 0, sizeof *out);
    swim_sim sim;
    swim_status st = swim_sim_init(&sim, &cfg->plant, cfg->amplitude, &cfg->sim, cfg->start);
    swim_rng rng;
    swim_rng_seed(&rng, (uint64_t)s->seed);
    swim_controller_reset(ctrl, cfg->start);
    swim_loop_tally t = {0};
    swim_loop_progress prog = {-1, INFINITY, 0};
    double x = cfg->start.x, y = cfg->start.y, measured = NAN; /* no cycle swum yet */
    int hold_left = s->hold_cycles, done = 0, target = 0;
    swim_goal goal = swim_goal_plain(cfg->start.theta, swim_line_along(x, y, cfg->start.theta));
    out->stop = SWIM_STOP_MAX_TIME;
    for (int k = 0; st == SWIM_OK; k++) {
        int was_done = done;
        next_goal(course, x, y, measured, &goal, &target, &done);
        if (done && !was_done)
            out->completed = 1;
        if (done && hold_left-- <= 0) {
            out->stop = SWIM_STOP_COMPLETED;
            break;
        }
        if (swim_sim_time(&sim) >= s->max_time)
            break;
        if (!done && swim_loop_stalled(&prog, s, &goal, target, swim_sim_time(&sim), out)) {
            out->stop = SWIM_STOP_NO_PROGRESS;
            break;
        }
        swim_ctrl_decision d;
        double t0 = now_us();
        if ((st = swim_controller_decide(ctrl, &goal, &d)) != SWIM_OK)
            break;
        double solve_us = now_us() - t0;
        if ((st = swim_loop_tally_solve(&t, solve_us)) != SWIM_OK)
            break;
        swim_cycle c;
        if ((st = swim_sim_cycle(&sim, d.omega1, d.omega2, &cfg->observer, &c)) != SWIM_OK)
            break;
        x = c.state_end[SWIM_S_X];
        y = c.state_end[SWIM_S_Y];
        measured = c.theta_mean + s->heading_bias +
                   (s->heading_noise > 0 ? s->heading_noise * swim_rng_gaussian(&rng) : 0);
        swim_ctrl_measurement m = {measured, x, y};
        swim_controller_observe(ctrl, &m);
        swim_loop_cycle rec;
        record(&rec, k, &c, measured, &goal, &d, target, solve_us, done);
        swim_controller_stats(ctrl, &out->stats);
        rec.estimating = out->stats.estimating;
        rec.estimate = out->stats.estimate;
        if (!done)
            swim_loop_tally_cycle(&t, &rec, out);
        if (cfg->on_cycle && cfg->on_cycle(cfg->user, &rec)) {
            st = SWIM_ERR_STOPPED;
            break;
        }
    }
    if (out->completed && out->stop == SWIM_STOP_MAX_TIME)
        out->stop = SWIM_STOP_COMPLETED; /* max_time came during the hold */
    if (st != SWIM_OK)
        out->stop = SWIM_STOP_FAILED;
    out->status = st;
    out->time = swim_sim_time(&sim);
    out->target = target;
    out->distance = done ? NAN : goal.distance;
    swim_controller_stats(ctrl, &out->stats);
    out->fallbacks = out->stats.fallbacks;
    swim_loop_tally_finish(&t, out);
    swim_sim_free(&sim);
    return st;
}
