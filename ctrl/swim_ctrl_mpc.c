/* [controller] kind = mpc: the model-predictive controller (swim_mpc) with
 * its estimator. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "swim_controller.h"
#include "swim_mpc_testing.h"

typedef struct {
    swim_mpc *mpc;
    long rescued;
    int oracle;     /* [estimator] truth: the plant's truth is the estimate */
    int told;       /* [estimator] told_changes: the current's steps are told */
} mpc_state;

static void mpc_settings_default(void *settings)
{
    swim_ctrl_mpc_settings *s = settings;
    swim_mpc_settings_default(&s->mpc);
    swim_estimator_settings_default(&s->estimator);
}

static swim_status mpc_alloc(const swim_ctrl_config *cfg, const void *settings, void **state,
                             char *why, size_t size)
{
    const swim_ctrl_mpc_settings *set = settings;
    if (!cfg->map || !cfg->turns) {
        snprintf(why, size, "kind = mpc needs the map and its inverse");
        return SWIM_ERR_INVALID;
    }
    mpc_state *s = calloc(1, sizeof *s);
    if (!s)
        return SWIM_ERR_NOMEM;
    swim_status st = swim_mpc_new(cfg->map, cfg->turns, &set->mpc, &set->estimator, &s->mpc, why,
                                  size);
    if (st != SWIM_OK) {
        free(s);
        return st;
    }
    s->oracle = set->estimator.truth;
    s->told = set->estimator.told_changes;
    *state = s;
    return SWIM_OK;
}

static void mpc_reset(void *state, swim_pose start)
{
    mpc_state *s = state;
    swim_mpc_reset(s->mpc, start.x, start.y, start.theta);
    s->rescued = 0;
}

static void mpc_observe(void *state, const swim_ctrl_measurement *m)
{
    mpc_state *s = state;
    if (m->pose_noise > 0)
        swim_mpc_tracker_noise(s->mpc, m->pose_noise);
    if (s->oracle && isfinite(m->true_current_x) && isfinite(m->true_current_y))
        swim_mpc_know(s->mpc, m->true_current_x, m->true_current_y,
                      isfinite(m->true_bias) ? m->true_bias : 0);
    if (s->told && isfinite(m->true_current_x) && isfinite(m->true_current_y))
        swim_mpc_tell_current(s->mpc, m->true_current_x, m->true_current_y);
    swim_mpc_observe_aged(s->mpc, m->heading, m->x, m->y, m->pose_age);
}

static int mpc_share_water(void *state, double current_x, double current_y, double sigma)
{
    mpc_state *s = state;
    return !s->oracle && swim_mpc_share_current(s->mpc, current_x, current_y, sigma);
}

/* The MPC's decision as the loop takes it. */
static swim_status taken(mpc_state *s, swim_status st, const swim_mpc_decision *d,
                         swim_ctrl_decision *out)
{
    out->omega1 = d->omega1;
    out->omega2 = d->omega2;
    out->status = d->fallback ? "fallback" : d->rescued ? "rescued" : "ok";
    s->rescued += d->rescued;
    return st;
}

static swim_status mpc_decide(void *state, const swim_goal *goal, swim_ctrl_decision *out)
{
    mpc_state *s = state;
    swim_mpc_decision d;
    return taken(s, swim_mpc_decide(s->mpc, goal, &d), &d, out);
}

static swim_status mpc_decide_after(void *state, const swim_goal *goal, double pending1,
                                    double pending2, swim_ctrl_decision *out)
{
    mpc_state *s = state;
    swim_mpc_decision d;
    return taken(s, swim_mpc_decide_after(s->mpc, goal, pending1, pending2, &d), &d, out);
}

static int mpc_estimate(const void *state, swim_estimate *out)
{
    const mpc_state *s = state;
    *out = *swim_mpc_estimate(s->mpc);
    return swim_mpc_estimating(s->mpc);
}

/* The estimate and, under "sigma", its standard deviations, in the units
 * of cycles.csv. */
static void report_estimate(swim_report *r, const swim_estimate *e)
{
    static const char *const names[SWIM_EST_NP] = {
        "current_x",   "current_y",        "turn_scale",   "turn_offset_deg",
        "speed_scale", "heading_bias_deg", "gradient_xx",  "gradient_xy",
        "gradient_yx", "gradient_yy"};
    const double deg = 180 / M_PI, scale[SWIM_EST_NP] = {1, 1, 1, deg, 1, deg, 1, 1, 1, 1};
    const double value[SWIM_EST_NP] = {
        e->current_x,   e->current_y,     e->turn_scale,  e->turn_offset,  e->speed_scale,
        e->heading_bias, e->gradient[0],  e->gradient[1], e->gradient[2],  e->gradient[3]};
    swim_report_begin(r, "estimate");
    for (int i = 0; i < SWIM_EST_NP; i++)
        swim_report_number(r, names[i], value[i] * scale[i]);
    swim_report_begin(r, "sigma");
    for (int i = 0; i < SWIM_EST_NP; i++)
        swim_report_number(r, names[i], e->sigma[i] * scale[i]);
    swim_report_end(r);
    swim_report_number(r, "updates", (double)e->updates);
    swim_report_number(r, "current_changes", (double)e->changes);
    swim_report_number(r, "current_shared", (double)e->shared);
    swim_report_number(r, "displacement_sigma_m", e->displacement_sigma);
    swim_report_number(r, "heading_noise_deg", e->heading_noise * 180 / M_PI);
    swim_report_number(r, "tracker_noise_at_rest_m", e->rest_noise);
    swim_report_end(r);
}

static void mpc_report(const void *state, swim_report *r)
{
    const mpc_state *s = state;
    swim_report_text(r, "algorithm", nlopt_algorithm_to_string(swim_mpc_settings_of(s->mpc)->algorithm));
    swim_report_number(r, "fallbacks", (double)swim_mpc_fallbacks(s->mpc));
    swim_report_number(r, "rescued", (double)s->rescued);
    long results[SWIM_MPC_RESULT_SLOTS];
    swim_mpc_results(s->mpc, results);
    swim_report_begin(r, "nlopt_results");
    for (int k = 0; k < SWIM_MPC_RESULT_SLOTS; k++)
        if (results[k])
            swim_report_number(r, nlopt_result_to_string((nlopt_result)(k - SWIM_MPC_RESULT_BASE)),
                               (double)results[k]);
    swim_report_end(r);
    if (swim_mpc_estimating(s->mpc))
        report_estimate(r, swim_mpc_estimate(s->mpc));
}

static void mpc_free(void *state)
{
    mpc_state *s = state;
    if (s)
        swim_mpc_free(s->mpc);
    free(s);
}

void swim_ctrl_mpc_testing_stop_after(swim_controller *c, int evaluations)
{
    mpc_state *s = swim_controller_state(c, &swim_ctrl_mpc);
    if (s)
        swim_mpc_testing_stop_after(s->mpc, evaluations);
}

const swim_controller_type swim_ctrl_mpc = {
    .name = "mpc",
    .settings_size = sizeof(swim_ctrl_mpc_settings),
    .settings_default = mpc_settings_default,
    .parts = {{&swim_mpc_part, offsetof(swim_ctrl_mpc_settings, mpc)},
              {&swim_estimator_part, offsetof(swim_ctrl_mpc_settings, estimator)}},
    .n_parts = 2,
    .solves = 1,
    .alloc = mpc_alloc,
    .reset = mpc_reset,
    .observe = mpc_observe,
    .decide = mpc_decide,
    .decide_after = mpc_decide_after,
    .estimate = mpc_estimate,
    .share_water = mpc_share_water,
    .report = mpc_report,
    .free = mpc_free,
};
