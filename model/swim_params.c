/* Robot and servo parameters: their keys, the paper preset, validation and
 * the coefficients of the equations of motion. */
#include "swim_params.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define DEG (M_PI / 180.0)
#define R_FIELD(f) offsetof(swim_robot, f)
#define S_FIELD(f) offsetof(swim_servo, f)

/* Upper bounds are sanity limits, far beyond any robot of this kind: they
 * stop a typo (1e30) from reaching the integrator. */
static const swim_key robot_keys[] = {
    SWIM_KEY_R("mass", R_FIELD(mass), 1.0, 0.0, 1e4, 1, "kg", "total mass m"),
    SWIM_KEY_R("flap_height", R_FIELD(flap_height), 1.0, 0.0, 100.0, 1, "m", "flap height b"),
    SWIM_KEY_R("flap_length", R_FIELD(flap_length), 1.0, 0.0, 100.0, 1, "m", "flap length L"),
    SWIM_KEY_R("radius", R_FIELD(radius), 1.0, 0.0, 100.0, 1, "m", "outer body radius R"),
    SWIM_KEY_R("water_density", R_FIELD(water_density), 1.0, 0.0, 1e5, 1, "kg/m^3", "water density rho"),
    SWIM_KEY_R("wet_height", R_FIELD(wet_height), 1.0, 0.0, 100.0, 1, "m", "wet height h_wet"),
    SWIM_KEY_R("inertia_ratio", R_FIELD(inertia_ratio), 1.0, 0.0, 1.0, 1, "1", "I = I_in / (I_in + I_out)"),
    SWIM_KEY_R("inertia_total", R_FIELD(inertia_total), 1.0, 0.0, 1e4, 1, "kg m^2", "I_in + I_out"),
    SWIM_KEY_R("flap_location_deg", R_FIELD(flap_location), DEG, 0.0, 90.0, 0, "deg", "flap location beta"),
    SWIM_KEY_R("flap_open_deg", R_FIELD(flap_open), DEG, 0.0, 90.0, 0, "deg", "flap open angle psi"),
    SWIM_KEY_R("lift_coeff", R_FIELD(lift_coeff), 1.0, 0.0, 100.0, 0, "1", "flap lift coefficient c_L"),
    SWIM_KEY_R("drag_coeff", R_FIELD(drag_coeff), 1.0, 0.0, 100.0, 0, "1", "body drag coefficient c_D"),
    SWIM_KEY_R("flap_arm", R_FIELD(flap_arm), 1.0, 0.0, 100.0, 0, "m", "flap moment arm r_f"),
    SWIM_KEY_R("flap_open_time", R_FIELD(flap_open_time), 1.0, 0.0, 10.0, 0, "s", "flap opening time, s (0, or under 1e-4: instant)"),
};
const swim_key_table swim_robot_keys = SWIM_KEY_TABLE(robot_keys);

static const swim_key servo_keys[] = {
    SWIM_KEY_R("amplitude_deg", S_FIELD(amplitude), DEG, 0.0, 180.0, 1, "deg", "servo amplitude A"),
    SWIM_KEY_R("max_rate", S_FIELD(max_rate), 1.0, 0.0, 1000.0, 1, "rad/s", "servo rate limit"),
};
const swim_key_table swim_servo_keys = SWIM_KEY_TABLE(servo_keys);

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

swim_status swim_robot_validate(const swim_robot *r, const char **bad_key,
                                char *msg, size_t msg_size)
{
    swim_status st = swim_keys_validate(&swim_robot_keys, r, bad_key, msg, msg_size);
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
    return swim_keys_validate(&swim_servo_keys, s, bad_key, msg, msg_size);
}

/* The preset is the reader's to apply before the robot's other keys
 * (swim_robot_preset); as an entry, it is only checked. */
static swim_status preset_key(void *obj, const swim_ini_entry *e, char *why, size_t size)
{
    swim_robot r;
    (void)obj;
    if (swim_robot_preset(e->value, &r) == SWIM_OK)
        return SWIM_OK;
    snprintf(why, size, "unknown preset '%s' (known: paper)", e->value);
    return SWIM_ERR_INVALID;
}

static const swim_custom_key robot_custom[] = {
    {"preset", preset_key, "name", "", "paper",
     "the preset the other robot keys start from (paper)", 0}};

SWIM_SECTION_VALIDATE(robot, swim_robot_validate)

SWIM_SECTION_VALIDATE(servo, swim_servo_validate)

SWIM_SECTION_DEFAULTS(servo, swim_servo_default)

const swim_section_part swim_robot_part = {"robot", &swim_robot_keys,
                                           SWIM_CUSTOM_KEYS(robot_custom), NULL, robot_ok};
const swim_section_part swim_servo_part = {"servo", &swim_servo_keys, NULL, 0, servo_defaults,
                                           servo_ok};

double swim_flap_lag_from_open_time(double flap_open_time)
{
    /* a flap that opens within a tenth of a millisecond opens at once: a
     * lag so short (a denormal, say) would only make the equations stiff
     * past what the integrator can step */
    return flap_open_time >= SWIM_FLAP_OPEN_INSTANT ? flap_open_time / 3.0 : 0.0;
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
