/* The simulation's settings: [sim], [initial] and the water of
 * [disturbance]: defaults, key tables, checks, and the parts of the
 * scenario's sections they fill (the water's keys of several numbers read
 * here). */
#include "swim_sim.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "swim_number.h"

void swim_sim_settings_default(swim_sim_settings *s)
{
    s->integrator = swim_ode_rk8pd;
    s->rtol = 1e-8;
    s->atol = 1e-10;
    s->sample_dt = 0.01;
    s->form = SWIM_FORM_DIMENSIONAL;
    s->omega_ref = 5.0;
    s->max_steps_per_cycle = 1000000;
    s->current_x = 0.0;
    s->current_y = 0.0;
    s->max_output_mb = 2000;
    memset(&s->water, 0, sizeof s->water);
    memset(&s->robot_changes, 0, sizeof s->robot_changes);
}

static const struct {
    const char *name;
} form_names[] = {{"dimensional"}, {"nondimensional"}};
static const swim_names forms = SWIM_NAMES(form_names);

#define SIM(f) offsetof(swim_sim_settings, f)
static const swim_key sim_keys[] = {
    SWIM_KEY_N("integrator", SIM(integrator), &swim_ode_names, "the integration method"),
    SWIM_KEY_R("rtol", SIM(rtol), 1.0, 1e-14, 0.1, 0, "1", "relative tolerance"),
    SWIM_KEY_R("atol", SIM(atol), 1.0, 1e-16, 0.1, 0, "1", "absolute tolerance"),
    SWIM_KEY_R("sample_dt", SIM(sample_dt), 1.0, 1e-5, 1e4, 0, "s", "s between output rows"),
    SWIM_KEY_E("form", SIM(form), &forms, "the form of the equations"),
    SWIM_KEY_L("max_steps", SIM(max_steps_per_cycle), 1, 100000000L,
               "count", "integrator steps a cycle"),
    SWIM_KEY_R("max_output_mb", SIM(max_output_mb), 1.0, 1, 1e7, 0,
               "MB", "MB of trajectory a command may write (sample_dt over the swim's duration)"),
};
const swim_key_table swim_sim_keys = SWIM_KEY_TABLE(sim_keys);

static const swim_key current_keys[] = {
    SWIM_KEY_R("current_x", SIM(current_x), 1.0, -10, 10, 0, "m/s", "water current along x"),
    SWIM_KEY_R("current_y", SIM(current_y), 1.0, -10, 10, 0, "m/s", "water current along y"),
};
const swim_key_table swim_current_keys = SWIM_KEY_TABLE(current_keys);

#define POSE(f) offsetof(swim_pose, f)
static const swim_key pose_keys[] = {
    SWIM_KEY_R("x", POSE(x), 1.0, -1e6, 1e6, 0, "m", "start x"),
    SWIM_KEY_R("y", POSE(y), 1.0, -1e6, 1e6, 0, "m", "start y"),
    SWIM_KEY_R("heading_deg", POSE(theta), M_PI / 180, -3600, 3600, 0, "deg", "start heading"),
};
const swim_key_table swim_pose_keys = SWIM_KEY_TABLE(pose_keys);

swim_status swim_sim_settings_validate(const swim_sim_settings *s, const char **bad_key,
                                       char *why, size_t size)
{
    swim_status st = swim_keys_validate(&swim_sim_keys, s, bad_key, why, size);
    if (st == SWIM_OK)
        st = swim_keys_validate(&swim_current_keys, s, bad_key, why, size);
    return st;
}

SWIM_SECTION_DEFAULTS(sim, swim_sim_settings_default)

const swim_section_part swim_sim_part = {"sim", &swim_sim_keys, NULL, 0, sim_defaults, NULL};

const swim_section_part swim_initial_part = {"initial", &swim_pose_keys, NULL, 0, NULL,
                                             NULL};

/* ---- [disturbance]: the water that changes ------------------------------ */

static swim_status current_change_key(void *obj, const swim_ini_entry *e, char *why,
                                      size_t size)
{
    double v[3];
    swim_water *w = &((swim_sim_settings *)obj)->water;
    if (swim_parse_doubles(e->value, ' ', v, 3) != 3 || !(v[0] >= 0 && v[0] <= 1e6) ||
        fabs(v[1]) > 10 || fabs(v[2]) > 10) {
        snprintf(why, size, "'%s' is not 'T VX VY' (s in 0..1e6, then m/s within +-10)",
                 e->value);
        return SWIM_ERR_INVALID;
    }
    if (w->n_changes == SWIM_WATER_MAX_CHANGES) {
        snprintf(why, size, "more than %d changes", SWIM_WATER_MAX_CHANGES);
        return SWIM_ERR_INVALID;
    }
    if (swim_water_add_change(w, v[0], v[1], v[2]) != SWIM_OK) {
        snprintf(why, size, "T = %g s is not after the change before (at %g s): give them in "
                 "time order", v[0], w->change[w->n_changes - 1].t);
        return SWIM_ERR_INVALID;
    }
    return SWIM_OK;
}

static swim_status current_gradient_key(void *obj, const swim_ini_entry *e, char *why,
                                        size_t size)
{
    double v[4];
    if (swim_parse_doubles(e->value, ' ', v, 4) != 4 || fabs(v[0]) > 10 || fabs(v[1]) > 10 ||
        fabs(v[2]) > 10 || fabs(v[3]) > 10) {
        snprintf(why, size, "'%s' is not 'DUX_DX DUX_DY DUY_DX DUY_DY' (four numbers within "
                 "+-10 1/s)", e->value);
        return SWIM_ERR_INVALID;
    }
    memcpy(((swim_sim_settings *)obj)->water.gradient, v, sizeof v);
    return SWIM_OK;
}

static swim_status current_turbulence_key(void *obj, const swim_ini_entry *e, char *why,
                                          size_t size)
{
    double v[2];
    swim_water *w = &((swim_sim_settings *)obj)->water;
    if (swim_parse_doubles(e->value, ' ', v, 2) != 2 || !(v[0] >= 0 && v[0] <= 1) ||
        !(v[1] > 0 && v[1] <= 1e4)) {
        snprintf(why, size, "'%s' is not 'SIGMA TAU' (m/s in 0..1, then s in (0, 1e4])",
                 e->value);
        return SWIM_ERR_INVALID;
    }
    w->gust_sigma = v[0];
    w->gust_tau = v[1];
    return SWIM_OK;
}

static const swim_custom_key water_keys[] = {
    {"current_change", current_change_key, "T VX VY", "s, m/s", "",
     "repeatable, in time order: from T s on the uniform current is (VX, VY) m/s", 1},
    {"current_gradient", current_gradient_key, "DUX_DX DUX_DY DUY_DX DUY_DY", "1/s", "0 0 0 0",
     "the current at (x, y) is the uniform one plus G (x, y)", 0},
    {"current_turbulence", current_turbulence_key, "SIGMA TAU", "m/s, s", "",
     "an Ornstein-Uhlenbeck gust of SIGMA m/s per axis, correlation time TAU s", 0},
};

const swim_section_part swim_current_part = {"disturbance", &swim_current_keys,
                                             SWIM_CUSTOM_KEYS(water_keys), NULL, NULL};
