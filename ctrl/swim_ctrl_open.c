/* [controller] kind = open: the scenario's gait schedule (or the cruise
 * gait), no feedback. */
#include <stdio.h>
#include <stdlib.h>

#include "swim_controller.h"

typedef struct {
    const swim_gait *schedule;
    double cruise;
    int cycle;
} open_state;

static swim_status open_alloc(const swim_ctrl_config *cfg, const void *settings, void **state,
                              char *why, size_t size)
{
    (void)settings;
    if (!cfg->schedule && !cfg->turns) {
        snprintf(why, size, "kind = open needs a [gait] schedule or the map's cruise gait");
        return SWIM_ERR_INVALID;
    }
    open_state *s = calloc(1, sizeof *s);
    if (!s)
        return SWIM_ERR_NOMEM;
    s->schedule = cfg->schedule;
    s->cruise = cfg->turns ? cfg->turns->cruise : 0;
    *state = s;
    return SWIM_OK;
}

static void open_reset(void *state, swim_pose start)
{
    (void)start;
    ((open_state *)state)->cycle = 0;
}

static void open_observe(void *state, const swim_ctrl_measurement *m)
{
    (void)state;
    (void)m;
}

/* Segment by segment, the last one repeated. */
static swim_status open_decide(void *state, const swim_goal *goal, swim_ctrl_decision *out)
{
    (void)goal;
    open_state *s = state;
    const swim_gait *g = s->schedule;
    out->status = "open";
    if (!g) {
        out->omega1 = out->omega2 = s->cruise;
    } else {
        int i = 0, k = s->cycle;
        while (i < g->n_segments - 1 && k >= g->segment[i].cycles) {
            k -= g->segment[i].cycles;
            i++;
        }
        out->omega1 = g->segment[i].omega1;
        out->omega2 = g->segment[i].omega2;
    }
    s->cycle++;
    return SWIM_OK;
}

const swim_controller_type swim_ctrl_open = {
    .name = "open",
    .alloc = open_alloc,
    .reset = open_reset,
    .observe = open_observe,
    .decide = open_decide,
    .free = free,
};
