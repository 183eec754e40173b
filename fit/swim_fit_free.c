/* The fit's free keys beside the robot's: the extras (the servo's rate,
 * a phi marker's offset, the current), an experiment's start corrections,
 * and the values they take. A leaf of fit/: the solver, the residuals and
 * the statistics all read it. */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "swim_fit.h"

#define X(f) offsetof(swim_fit_extras, f)
static const swim_key extra_keys[] = {
    SWIM_KEY_R("max_rate", X(max_rate), 1.0, 0.0, 1000.0, 1, "rad/s",
               "the servo's rate limit ([servo] max_rate), the servo model's"),
    SWIM_KEY_R("phi_offset", X(phi_offset), 1.0, -0.5, 0.5, 0, "rad",
               "a tracked phi's misalignment: the model's phi is the tracked one plus this"),
    SWIM_KEY_R("current_x", X(current_x), 1.0, -0.5, 0.5, 0, "m/s",
               "the water's current in every experiment, in place of the declared one"),
    SWIM_KEY_R("current_y", X(current_y), 1.0, -0.5, 0.5, 0, "m/s", "likewise"),
};
#undef X
const swim_key_table swim_fit_extra_keys = SWIM_KEY_TABLE(extra_keys);

int swim_fit_is_extra(const swim_fit_settings *s, int j)
{
    const swim_key *k = s->key[j];
    return k && k >= extra_keys && k < extra_keys + sizeof extra_keys / sizeof *extra_keys;
}

int swim_fit_frees_current(const swim_fit_settings *s)
{
    for (int j = 0; j < s->n_free; j++)
        if (swim_fit_is_extra(s, j) && strncmp(s->key[j]->key, "current_", 8) == 0)
            return 1;
    return 0;
}

double swim_fit_start_value(const swim_fit_settings *s, const swim_robot *robot, int j)
{
    if (!s->key[j])
        return s->kind[j] == SWIM_FIT_PARAM_TIME ? s->time_offset : 0;
    return swim_key_get(s->key[j], swim_fit_is_extra(s, j) ? (const void *)&s->extras
                                                           : (const void *)robot);
}

void swim_fit_set_start(swim_fit_settings *s, int j, int e, int kind)
{
    static const char *const names[] = {"", "start_x", "start_y", "start_heading"};
    double b = kind == SWIM_FIT_PARAM_START_HEADING ? SWIM_FIT_START_BOUND_DEG
                                                    : SWIM_FIT_START_BOUND_M;
    s->key[j] = NULL;
    s->kind[j] = kind;
    s->offset_of[j] = e;
    snprintf(s->offset_name[j], sizeof s->offset_name[j], "%s_%d", names[kind], e + 1);
    s->lo[j] = -b;
    s->hi[j] = b;
}

swim_pose swim_fit_start_with(const swim_fit_settings *s, const double *values,
                              const swim_pose *given, int e)
{
    swim_pose p = *given;
    for (int j = 0; j < s->n_free; j++)
        if (!s->key[j] && s->offset_of[j] == e) {
            if (s->kind[j] == SWIM_FIT_PARAM_START_X)
                p.x += values[j];
            else if (s->kind[j] == SWIM_FIT_PARAM_START_Y)
                p.y += values[j];
            else if (s->kind[j] == SWIM_FIT_PARAM_START_HEADING)
                p.theta += values[j] * M_PI / 180;
        }
    return p;
}

