/* Robot and servo parameters, the `paper` preset, validation and the
 * derived coefficients of the equations of motion (docs: docs/simulation.md "Model"). */
#ifndef SWIM_PARAMS_H
#define SWIM_PARAMS_H

#include <stddef.h>

#include "swim_keys.h"
#include "swim_section.h"

typedef struct {
    double mass;            /* m, kg */
    double flap_height;     /* b, m */
    double flap_length;     /* L, m */
    double radius;          /* R, m */
    double water_density;   /* rho, kg/m^3 */
    double wet_height;      /* h_wet, m */
    double inertia_ratio;   /* I = I_in / (I_in + I_out) */
    double inertia_total;   /* I_in + I_out, kg m^2 */
    double flap_location;   /* beta, rad */
    double flap_open;       /* psi, rad */
    double lift_coeff;      /* c_L */
    double drag_coeff;      /* c_D */
    double flap_arm;        /* r_f, m */
    double flap_open_time;  /* s; 0 = instant flaps */
} swim_robot;

typedef struct {
    double amplitude;       /* A, rad */
    double max_rate;        /* rad/s, |phi_dot| limit */
} swim_servo;

/* The scenario keys of [robot] (and [plant]) and [servo], with units and
 * admissible ranges: parsing, validation and file headers read these. */
extern const swim_key_table swim_robot_keys;
extern const swim_key_table swim_servo_keys;

/* Presets by name ("paper"); SWIM_ERR_INVALID for an unknown name. */
swim_status swim_robot_preset(const char *name, swim_robot *robot);
void swim_servo_default(swim_servo *servo);

/* Validates every field; on failure *bad_key names the scenario key. */
swim_status swim_robot_validate(const swim_robot *r, const char **bad_key,
                                char *msg, size_t msg_size);
swim_status swim_servo_validate(const swim_servo *s, const char **bad_key,
                                char *msg, size_t msg_size);

/* The scenario's parts: [robot] (its keys and preset, which the reader
 * applies before them) and [servo]. */
extern const swim_section_part swim_robot_part, swim_servo_part;

/* Coefficients of the dimensional equations (model.md). */
typedef struct {
    double alpha_lift;      /* 1/2 rho c_L b L (R + L/2)^2 */
    double alpha_drag;      /* 1/2 rho c_D pi R h_wet */
    double force_per_mass;  /* alpha_L / m */
    double drag_per_mass;   /* alpha_D / m */
    double moment_per_inertia; /* alpha_L (R cos psi + r_f) / (I_in + I_out) */
    double inertia_ratio;   /* I */
    double sin_bp, cos_bp;  /* sin, cos (beta + psi) */
    double flap_lag;        /* first-order lag time constant of a flap, s */
} swim_coeffs;

/* Coefficients of the non-dimensional form (time 1/omega, length L),
 * computed from the paper's printed formulas for c1 and c2. */
typedef struct {
    double c1, c2;          /* paper (7)-(9) */
    double drag;            /* alpha_D L / m */
    double inertia_ratio;
    double sin_bp, cos_bp;
    double flap_lag;        /* flap lag in units of 1/omega_ref */
    double length;          /* L, m: the length unit */
    double omega_ref;       /* rad/s: the inverse time unit */
} swim_coeffs_nd;

void swim_coeffs_from_robot(const swim_robot *r, swim_coeffs *c);
void swim_coeffs_nd_from_robot(const swim_robot *r, double omega_ref,
                               swim_coeffs_nd *c);

/* The flap's force follows a first-order lag that reaches 95 % of its
 * final value after flap_open_time: lag = flap_open_time / 3; under
 * SWIM_FLAP_OPEN_INSTANT the flaps are instant (lag 0). */
#define SWIM_FLAP_OPEN_INSTANT 1e-4
double swim_flap_lag_from_open_time(double flap_open_time);

#endif
