/* The periodic steady state of one gait (omega1, omega2).
 *
 * Heading and position are symmetries of the model, so what one cycle does
 * depends only on the reduced state at the cycle start,
 *
 *     z = (h, u, v [, a]),  h = theta_dot + I phi_dot, (u, v) = R(theta)^T V
 *     (the body-frame velocity), a = the open flap's activation (lagged flaps),
 *
 * and one cycle is the stroboscopic map z -> P(z). The steady state is its
 * fixed point, found by
 *   - forward iteration   z <- P(z)                     (1 cycle a step)
 *   - Newton shooting     finite-difference Jacobian    (n + 1 cycles a step)
 *   - Broyden             quasi-Newton on P(z) - z with a Jacobian that is
 *                         carried from the neighbouring gait (1 cycle a step)
 * and a fallback to forward iteration, which always converges here (the
 * flap moment and the body drag contract the reduced state every cycle).
 * A point is converged when max |P(z) - z| <= residual (SI units); the
 * figures of the steady cycle come from the last cycle simulated. */
#ifndef SWIM_STEADY_H
#define SWIM_STEADY_H

#include "swim_sim.h"

#define SWIM_Z_MAX 4

typedef enum {
    SWIM_STEADY_BROYDEN = 0,
    SWIM_STEADY_NEWTON,
    SWIM_STEADY_FORWARD,
} swim_steady_method;

/* The methods by name, in the enum's order. */
extern const swim_names swim_steady_methods;
const char *swim_steady_method_name(swim_steady_method m);

typedef struct {
    swim_steady_method method;
    double residual;        /* convergence threshold on max |P(z) - z| */
    int max_iterations;     /* of the chosen method before the fallback */
    int max_cycles;         /* all cycles, fallback included */
    swim_sim_settings sim;  /* integrator tolerances; samples are not used */
} swim_steady_settings;

void swim_steady_settings_default(swim_steady_settings *s);

/* The solver's keys of [map]: method, residual, integrator, rtol, atol,
 * max_cycles. */
extern const swim_key_table swim_steady_keys;
/* The scenario's part of [map]: the solver's settings. */
extern const swim_section_part swim_steady_part;
swim_status swim_steady_settings_validate(const swim_steady_settings *s, const char **bad_key,
                                          char *why, size_t why_size);

/* Everything one steady cycle does (SI units, radians). */
typedef struct {
    double omega1, omega2;
    double period;          /* s */
    double dtheta;          /* change of the cycle-mean heading per cycle */
    double dforward;        /* displacement along the cycle-mean heading */
    double dlateral;        /* displacement to its right (body +x) */
    double speed;           /* |displacement| / period */
    double offset;          /* cycle-mean heading minus theta at the start */
    double rocking;         /* (max - min) / 2 of theta over the cycle */
    double peak_rate;       /* A max(omega1, omega2), rad/s */
    double effort;          /* integral of phi_dot^2 over the cycle, rad^2/s */
    double residual;        /* max |P(z) - z| at the returned z */
    int cycles;             /* cycles simulated for this point */
    int converged;
    double z[SWIM_Z_MAX];   /* the steady reduced state */
} swim_steady_cycle;

/* Solver memory carried from one gait to its neighbour. */
typedef struct {
    int n;
    double jacobian[SWIM_Z_MAX][SWIM_Z_MAX]; /* estimate of P'(z) */
} swim_steady_memory;

int swim_steady_dim(const swim_robot *robot);
void swim_steady_memory_init(swim_steady_memory *m, int n);

/* z at rest (the start of a run): h = 0, no velocity, flaps closed. */
void swim_steady_rest(int n, double *z);

/* The simulator the solver swims with: the robot at the settings' sim
 * tolerances (no samples). One serves every gait and every cycle: each
 * strobe resets it (swim_sim_reset), so nothing is allocated per cycle.
 * Free it with swim_sim_free. */
swim_status swim_steady_sim_init(swim_sim *sim, const swim_robot *robot, double amplitude,
                                 const swim_steady_settings *set);

/* One cycle of the stroboscopic map on sim; cyc (may be NULL) gets the cycle. */
swim_status swim_steady_strobe(swim_sim *sim, double omega1, double omega2, const double *z,
                               double *z_next, swim_cycle *cyc);

/* Finds the steady state from the guess z0. memory may be NULL (no carried
 * Jacobian) and is updated for the next gait. A point that does not
 * converge within max_cycles is returned with converged = 0 and its last
 * residual; SWIM_OK then still (it is a result, not a failure). sim is
 * swim_steady_sim_init's, for the robot and amplitude wanted. */
swim_status swim_steady_solve(swim_sim *sim, const swim_steady_settings *set, double omega1,
                              double omega2, const double *z0, swim_steady_memory *memory,
                              swim_steady_cycle *out);

/* A bound on the robot's speed through the water, m/s: its steady speed at
 * the fastest gait the servo allows (the top symmetric gait, which is the
 * fastest on every map identified here), with a 5 % margin for the
 * transients after a change of gait and the cycles in between nodes. */
swim_status swim_steady_speed_bound(const swim_robot *robot, const swim_servo *servo,
                                    const swim_steady_settings *set, double *speed);

#endif
