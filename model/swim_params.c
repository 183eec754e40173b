#include "swim_params.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define DEG (M_PI / 180.0)
#define R_FIELD(f) offsetof(swim_robot, f)
#define S_FIELD(f) offsetof(swim_servo, f)

/* Upper bounds are sanity limits, far beyond any robot of this kind: they
 * stop a typo (1e30) from reaching the integrator. */
const swim_param_desc swim_robot_params[] = {
    {"mass", R_FIELD(mass), 1.0, 0.0, 1e4, 1, "total mass m, kg"},
    {"flap_height", R_FIELD(flap_height), 1.0, 0.0, 100.0, 1, "flap height b, m"},
    {"flap_length", R_FIELD(flap_length), 1.0, 0.0, 100.0, 1, "flap length L, m"},
    {"radius", R_FIELD(radius), 1.0, 0.0, 100.0, 1, "outer body radius R, m"},
    {"water_density", R_FIELD(water_density), 1.0, 0.0, 1e5, 1, "water density rho, kg/m^3"},
    {"wet_height", R_FIELD(wet_height), 1.0, 0.0, 100.0, 1, "wet height h_wet, m"},
    {"inertia_ratio", R_FIELD(inertia_ratio), 1.0, 0.0, 1.0, 1, "I = I_in / (I_in + I_out)"},
    {"inertia_total", R_FIELD(inertia_total), 1.0, 0.0, 1e4, 1, "I_in + I_out, kg m^2"},
    {"flap_location_deg", R_FIELD(flap_location), DEG, 0.0, 90.0, 0, "flap location beta, deg"},
    {"flap_open_deg", R_FIELD(flap_open), DEG, 0.0, 90.0, 0, "flap open angle psi, deg"},
    {"lift_coeff", R_FIELD(lift_coeff), 1.0, 0.0, 100.0, 0, "flap lift coefficient c_L"},
    {"drag_coeff", R_FIELD(drag_coeff), 1.0, 0.0, 100.0, 0, "body drag coefficient c_D"},
    {"flap_arm", R_FIELD(flap_arm), 1.0, 0.0, 100.0, 0, "flap moment arm r_f, m"},
    {"flap_open_time", R_FIELD(flap_open_time), 1.0, 0.0, 10.0, 0, "flap opening time, s (0 = instant)"},
};
const size_t swim_robot_param_count =
    sizeof swim_robot_params / sizeof swim_robot_params[0];

const swim_param_desc swim_servo_params[] = {
    {"amplitude_deg", S_FIELD(amplitude), DEG, 0.0, 180.0, 1, "servo amplitude A, deg"},
    {"max_rate", S_FIELD(max_rate), 1.0, 0.0, 1000.0, 1, "servo rate limit, rad/s"},
};
const size_t swim_servo_param_count =
    sizeof swim_servo_params / sizeof swim_servo_params[0];

const swim_param_desc *swim_param_find(const swim_param_desc *table, size_t n,
                                       const char *key)
{
    for (size_t i = 0; i < n; i++)
        if (strcmp(table[i].key, key) == 0)
            return &table[i];
    return NULL;
}

swim_status swim_param_check(const swim_param_desc *d, double v, char *msg,
                             size_t msg_size)
{
    if (!isfinite(v)) {
        snprintf(msg, msg_size, "must be a finite number");
        return SWIM_ERR_INVALID;
    }
    int low = d->min_open ? !(v > d->min) : !(v >= d->min);
    if (low || v > d->max) {
        snprintf(msg, msg_size, "%g is out of range: need %s%g and <= %g (%s)",
                 v, d->min_open ? "> " : ">= ", d->min, d->max, d->meaning);
        return SWIM_ERR_INVALID;
    }
    return SWIM_OK;
}

swim_status swim_robot_preset(const char *name, swim_robot *r)
{
    if (strcmp(name, "paper") != 0)
        return SWIM_ERR_INVALID;
    /* Table I of the paper. h_wet = 0.35 m is kept as printed although a
     * 1.03 kg body of radius 0.08 m floats about 0.035 m deep (model.md). */
    r->mass = 1.03;
    r->flap_height = 0.044;
    r->flap_length = 0.09;
    r->radius = 0.08;
    r->water_density = 1000.0;
    r->wet_height = 0.35;
    r->inertia_ratio = 0.7421;
    r->flap_location = 30.0 * DEG;
    r->flap_open = 20.0 * DEG;
    /* What Table I leaves out: documented assumptions (model.md). */
    r->inertia_total = 4.0e-3;
    r->lift_coeff = 1.2;
    r->drag_coeff = 1.0;
    r->flap_arm = 0.045; /* L / 2 */
    r->flap_open_time = 0.0;
    return SWIM_OK;
}

void swim_servo_default(swim_servo *s)
{
    s->amplitude = 45.0 * DEG;
    s->max_rate = 5.8; /* HS-5645MG at 6 V: 0.18 s per 60 deg */
}

static swim_status check_table(const void *obj, const swim_param_desc *t,
                               size_t n, const char **bad_key, char *msg,
                               size_t msg_size)
{
    for (size_t i = 0; i < n; i++) {
        double si = *(const double *)((const char *)obj + t[i].offset);
        if (swim_param_check(&t[i], si / t[i].to_si, msg, msg_size) != SWIM_OK) {
            *bad_key = t[i].key;
            return SWIM_ERR_INVALID;
        }
    }
    return SWIM_OK;
}

swim_status swim_robot_validate(const swim_robot *r, const char **bad_key,
                                char *msg, size_t msg_size)
{
    swim_status st = check_table(r, swim_robot_params, swim_robot_param_count,
                                 bad_key, msg, msg_size);
    if (st != SWIM_OK)
        return st;
    if (r->flap_location + r->flap_open > M_PI / 2 + 1e-12) {
        *bad_key = "flap_open_deg";
        snprintf(msg, msg_size,
                 "flap_location_deg + flap_open_deg must not exceed 90");
        return SWIM_ERR_INVALID;
    }
    return SWIM_OK;
}

swim_status swim_servo_validate(const swim_servo *s, const char **bad_key,
                                char *msg, size_t msg_size)
{
    return check_table(s, swim_servo_params, swim_servo_param_count, bad_key,
                       msg, msg_size);
}

double swim_flap_lag_from_open_time(double flap_open_time)
{
    return flap_open_time / 3.0;
}

void swim_coeffs_from_robot(const swim_robot *r, swim_coeffs *c)
{
    double L = r->flap_length, R = r->radius;
    double lever = R * cos(r->flap_open) + r->flap_arm;
    c->alpha_lift = 0.5 * r->water_density * r->lift_coeff * r->flap_height *
                    L * (R + L / 2) * (R + L / 2);
    c->alpha_drag = 0.5 * r->water_density * r->drag_coeff * M_PI * R *
                    r->wet_height;
    c->force_per_mass = c->alpha_lift / r->mass;
    c->drag_per_mass = c->alpha_drag / r->mass;
    c->moment_per_inertia = c->alpha_lift * lever / r->inertia_total;
    c->inertia_ratio = r->inertia_ratio;
    c->sin_bp = sin(r->flap_location + r->flap_open);
    c->cos_bp = cos(r->flap_location + r->flap_open);
    c->flap_lag = swim_flap_lag_from_open_time(r->flap_open_time);
}

void swim_coeffs_nd_from_robot(const swim_robot *r, double omega_ref,
                               swim_coeffs_nd *c)
{
    double L = r->flap_length, R = r->radius, b = r->flap_height;
    double rho = r->water_density, cl = r->lift_coeff;
    double lever = R * cos(r->flap_open) + r->flap_arm;
    /* The paper's printed c1, c2; the drag term is ours (model.md, 3). */
    c->c1 = rho * cl * b * (2 * R + L) * (2 * R + L) / (8 * r->mass);
    c->c2 = rho * cl * b * L * (2 * R + L) * (2 * R + L) * lever /
            (8 * r->inertia_total);
    c->drag = 0.5 * rho * r->drag_coeff * M_PI * R * r->wet_height * L / r->mass;
    c->inertia_ratio = r->inertia_ratio;
    c->sin_bp = sin(r->flap_location + r->flap_open);
    c->cos_bp = cos(r->flap_location + r->flap_open);
    c->flap_lag = swim_flap_lag_from_open_time(r->flap_open_time) * omega_ref;
    c->length = L;
    c->omega_ref = omega_ref;
}
