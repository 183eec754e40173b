/* The simulation driver: runs the full model cycle by cycle through a gait.
 *
 * Every half-lobe of phi is integrated as its own interval, so the
 * integrator lands exactly on each breakpoint (where phi_dot jumps) and
 * restarts there; the flap switch theta_dot = 0 is located on the dense
 * output, the step is cut there (swim_ode_truncate) and the flap mode flips
 * at the located time. Samples on a fixed time grid come from the dense
 * output, never from extra steps. */
#ifndef SWIM_SIM_H
#define SWIM_SIM_H

#include "swim_dynamics.h"
#include "swim_keys.h"
#include "swim_section.h"
#include "swim_ode.h"
#include "swim_robot_change.h"
#include "swim_water.h"

typedef enum { SWIM_FORM_DIMENSIONAL = 0, SWIM_FORM_NONDIMENSIONAL } swim_form;

typedef struct {
    const swim_ode_type *integrator; /* see swim_ode.h */
    double rtol, atol;      /* integrator tolerances, see swim_ode.h */
    double sample_dt;       /* s between output samples; <= 0: none */
    swim_form form;
    double omega_ref;       /* rad/s, time unit of the non-dimensional form */
    long max_steps_per_cycle;
    double current_x, current_y; /* uniform water current, m/s */
    double max_output_mb;   /* the trajectory a command may write: refused above this */
    swim_water water;       /* what varies of it: steps, a gradient, a gust */
    swim_robot_changes robot_changes; /* the robot's keys that step in time (the
                                       * dimensional form only) */
} swim_sim_settings;

void swim_sim_settings_default(swim_sim_settings *s);

/* [sim] (integrator, rtol, atol, sample_dt, form, max_steps, max_output_mb) and the water
 * current of [disturbance] (current_x, current_y), onto swim_sim_settings. */
extern const swim_key_table swim_sim_keys;
extern const swim_key_table swim_current_keys;
swim_status swim_sim_settings_validate(const swim_sim_settings *s, const char **bad_key,
                                       char *why, size_t why_size);

typedef struct {
    double x, y, theta;     /* m, m, rad */
} swim_pose;

/* [initial]: x, y, heading_deg. */
extern const swim_key_table swim_pose_keys;

/* The scenario's parts (swim_sim_settings.c): [sim] and the current of
 * [disturbance] (its uniform keys, current_change, current_gradient,
 * current_turbulence) onto swim_sim_settings, [initial] onto a swim_pose. */
extern const swim_section_part swim_sim_part, swim_current_part, swim_initial_part;

/* One output row (SI units), the columns of the trajectory CSV. */
typedef struct {
    double t, x, y, theta, theta_dot, phi, phi_dot, vx, vy;
    int open_flap;          /* -1 right, +1 left, 0 none */
} swim_sample;

/* One gait cycle as swum (SI units). */
typedef struct {
    long index;
    double omega1, omega2;
    double t_start, t_end;
    double theta_start, theta_mean, theta_min, theta_max;
    double state_start[SWIM_S_COUNT], state_end[SWIM_S_COUNT];
    int flap_switches;
} swim_cycle;

/* Any callback may be NULL. on_switch sees each located flap switch: the
 * time (s) and the state there (SI units), with the flap that now opens. */
typedef struct {
    void (*on_sample)(void *user, const swim_sample *s);
    int (*on_cycle)(void *user, const swim_cycle *c); /* nonzero: stop (SWIM_ERR_STOPPED) */
    void *user;
    void (*on_switch)(void *user, double t, const double *state, int open_flap);
} swim_observer;

typedef struct {
    swim_ode_counts ode;
    long events;            /* located flap switches */
    long cycles;
} swim_sim_counts;

typedef struct {
    swim_sim_settings set;
    swim_robot robot;
    double amplitude;
    swim_rhs_ctx rhs;
    swim_ode ode;
    double t_unit, l_unit;  /* SI value of one integration time / length unit */
    double t;               /* integration time */
    double y[SWIM_S_COUNT]; /* integration units */
    long cycle_index;
    long next_sample;
    const double *sample_t; /* swim_sim_sample_at: SI times, or NULL for the grid */
    long n_sample_t;
    swim_sim_counts counts;
    swim_flow flow;         /* the varying current, when the water varies */
    swim_gust gust;
    int next_change;        /* the water's next step of the current */
    int next_robot_change;  /* and of the robot */
    swim_robot robot_start; /* the robot before its changes */
} swim_sim;

/* Starts at rest at the pose (model.md: both bodies still, h = 0). The
 * simulation holds the integrator's memory until swim_sim_free, which is
 * also safe after a failed init. */
swim_status swim_sim_init(swim_sim *sim, const swim_robot *robot,
                          double amplitude, const swim_sim_settings *set,
                          swim_pose start);
void swim_sim_free(swim_sim *sim);

/* Starts again at rest at the pose with the same robot and settings,
 * keeping the integrator's memory: the run is the one a fresh
 * swim_sim_init would give. */
void swim_sim_reset(swim_sim *sim, swim_pose start);

/* Samples at the n given times (SI, increasing; the caller keeps them)
 * instead of on the sample_dt grid, from the dense output as the grid's
 * are: a track's irregular instants (swim fit). NULL returns to the grid.
 * A time at the very end of the gait comes from swim_sim_gait's last
 * sample. Kept by swim_sim_reset. */
void swim_sim_sample_at(swim_sim *sim, const double *t, long n);

/* Swims one cycle of (omega1, omega2) from the current state. */
swim_status swim_sim_cycle(swim_sim *sim, double omega1, double omega2,
                           const swim_observer *obs, swim_cycle *out);

/* Swims phi(t) = phi0 + rate (t - now) until t_end (SI units): a servo's
 * straight move, for a caller that drives phi itself (the board in the
 * loop, sitl/). phi must be continuous from the last call (phi_dot may
 * jump: the state carries h, so theta_dot jumps by exactly -I times it);
 * the integral of theta is not reset (swim_sim_theta_integral). */
swim_status swim_sim_follow(swim_sim *sim, double t_end, double phi0, double rate,
                            const swim_observer *obs);
/* The integral of theta from the start of the last swim_sim_cycle (or of
 * the run, for swim_sim_follow), rad s. */
double swim_sim_theta_integral(const swim_sim *sim);

/* Swims the whole gait and emits the final sample (the last CSV row). */
swim_status swim_sim_gait(swim_sim *sim, const swim_gait *gait,
                          const swim_observer *obs);

/* The current state (SI units) and a sample of it; set_state_si replaces
 * the state (for instance with a periodic steady state). */
void swim_sim_state_si(const swim_sim *sim, double *state);
void swim_sim_set_state_si(swim_sim *sim, const double *state);
double swim_sim_time(const swim_sim *sim);
void swim_sim_sample_now(const swim_sim *sim, swim_sample *s);
/* The water's current at (x, y) m now (swim_water.h), m/s. */
void swim_sim_current_at(const swim_sim *sim, double x, double y, double *cx, double *cy);

#endif
