/* [controller] kind = mpc: the model-predictive controller (swim_mpc). */
#include <stdio.h>
#include <stdlib.h>

#include "swim_controller.h"
#include "swim_mpc_testing.h"

typedef struct {
    swim_mpc *mpc;
    long rescued;
} mpc_state;

static swim_status mpc_alloc(const swim_ctrl_config *cfg, void **state, char *why, size_t size)
{
    const char *bad;
    if (!cfg->map || !cfg->turns) {
        snprintf(why, size, "kind = mpc needs the map and its inverse");
        return SWIM_ERR_INVALID;
    }
    if (swim_mpc_settings_validate(&cfg->mpc, &bad, why, size) != SWIM_OK ||
        swim_estimator_settings_validate(&cfg->estimator, &bad, why, size) != SWIM_OK)
        return SWIM_ERR_INVALID;
    mpc_state *s = calloc(1, sizeof *s);
    if (!s)
        return SWIM_ERR_NOMEM;
    swim_status st = swim_mpc_new(cfg->map, cfg->turns, &cfg->mpc, &cfg->estimator, &s->mpc);
    if (st != SWIM_OK) {
        snprintf(why, size, "%s", st == SWIM_ERR_NOMEM ? "out of memory"
                                                      : "NLopt refused the MPC's settings");
        free(s);
        return st;
    }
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
    swim_mpc_observe(s->mpc, m->heading, m->x, m->y);
}

static swim_status mpc_decide(void *state, const swim_goal *goal, swim_ctrl_decision *out)
{
    mpc_state *s = state;
    swim_mpc_decision d;
    swim_status st = swim_mpc_decide(s->mpc, goal, &d);
    out->omega1 = d.omega1;
    out->omega2 = d.omega2;
    out->status = d.fallback ? "fallback" : d.rescued ? "rescued" : "ok";
    s->rescued += d.rescued;
    return st;
}

static void mpc_stats(const void *state, swim_ctrl_stats *out)
{
    const mpc_state *s = state;
    out->fallbacks = swim_mpc_fallbacks(s->mpc);
    out->rescued = s->rescued;
    swim_mpc_results(s->mpc, out->results);
    out->estimating = swim_mpc_estimating(s->mpc);
    out->estimate = *swim_mpc_estimate(s->mpc);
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
    "mpc", mpc_alloc, mpc_reset, mpc_observe, mpc_decide, mpc_stats, mpc_free,
};
