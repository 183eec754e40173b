/* [controller] kind = pid: the PID baseline (swim_pid) on the heading error. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "swim_controller.h"

typedef struct {
    swim_pid pid;
    swim_pid_gains gains;
    const swim_turn_table *turns;
    double heading;         /* the last measured (at first: the start's) */
} pid_state;

static void gains_default(void *settings)
{
    swim_pid_gains_default(settings);
}

static swim_status pid_alloc(const swim_ctrl_config *cfg, const void *settings, void **state,
                             char *why, size_t size)
{
    const char *bad;
    if (!cfg->turns) {
        snprintf(why, size, "kind = pid needs the map's inverse (a turn table)");
        return SWIM_ERR_INVALID;
    }
    if (swim_pid_gains_validate(settings, &bad, why, size) != SWIM_OK)
        return SWIM_ERR_INVALID;
    pid_state *s = calloc(1, sizeof *s);
    if (!s)
        return SWIM_ERR_NOMEM;
    s->gains = *(const swim_pid_gains *)settings;
    s->turns = cfg->turns;
    *state = s;
    return SWIM_OK;
}

static void pid_reset(void *state, swim_pose start)
{
    pid_state *s = state;
    swim_pid_init(&s->pid, &s->gains, s->turns);
    s->heading = start.theta;
}

static void pid_observe(void *state, const swim_ctrl_measurement *m)
{
    ((pid_state *)state)->heading = m->heading;
}

static swim_status pid_decide(void *state, const swim_goal *goal, swim_ctrl_decision *out)
{
    pid_state *s = state;
    swim_pid_step(&s->pid, swim_wrap_angle(goal->heading_ref - s->heading), &out->omega1,
                  &out->omega2);
    out->status = "pid";
    return SWIM_OK;
}

const swim_controller_type swim_ctrl_pid = {
    .name = "pid",
    .settings_size = sizeof(swim_pid_gains),
    .settings_default = gains_default,
    .parts = {{&swim_pid_part, 0}},
    .n_parts = 1,
    .alloc = pid_alloc,
    .reset = pid_reset,
    .observe = pid_observe,
    .decide = pid_decide,
    .free = free,
};
