/* Right-hand sides of the swimmer's equations of motion (model.md).
 *
 * The state integrates the specific angular momentum h = theta_dot + I phi_dot
 * instead of theta_dot: (I_in + I_out) theta_ddot + I_in phi_ddot is the
 * flap moment alone, so phi_ddot (with its impulses where the gait switches
 * frequency) never appears, and h is continuous across every breakpoint.
 *
 * With flap mode s = +1 (left flap open, theta_dot > 0) or -1 (right flap,
 * theta_dot < 0), q = s theta_dot^2 and activations a_R, a_L in [0, 1]:
 *
 *   dV/dt = (alpha_L/m) R(theta) q [ sin(b+p) (a_R + a_L), cos(b+p) (a_L - a_R) ]
 *           - (alpha_D/m) |V - Vc| (V - Vc)
 *   dh/dt = -(alpha_L (R cos psi + r_f) / (I_in + I_out)) q (a_R + a_L)
 *
 * Instant flaps: a = 1 for the flap that s opens, 0 for the other, which is
 * exactly model.md's equations. With flap_open_time > 0 each activation
 * follows da/dt = (target - a) / lag (see swim_params.h). Within a mode the
 * right-hand side is smooth in the state: the event theta_dot = 0 switches s.
 */
#ifndef SWIM_DYNAMICS_H
#define SWIM_DYNAMICS_H

#include "swim_gait.h"
#include "swim_params.h"

enum {
    SWIM_S_X, SWIM_S_Y,     /* world position */
    SWIM_S_THETA,           /* outer body orientation */
    SWIM_S_H,               /* theta_dot + I phi_dot */
    SWIM_S_VX, SWIM_S_VY,   /* world velocity */
    SWIM_S_QTHETA,          /* integral of theta since the cycle start */
    SWIM_S_FLAP_R,          /* flap activations (lagged flaps only) */
    SWIM_S_FLAP_L,
    SWIM_S_COUNT
};
#define SWIM_S_DIM_INSTANT 7
#define SWIM_S_DIM_LAGGED 9

/* What the right-hand side needs besides the state: the lobe of phi in
 * force, the flap mode, the water current. Both forms share it; in the
 * non-dimensional form times, lengths and velocities are scaled. */
typedef struct {
    swim_lobe lobe;
    double mode;            /* s: +1 or -1 */
    double current_x, current_y;
    int lagged;             /* flap activations are states */
    double inertia_ratio;
    double force, drag, moment;      /* per-unit-mass / per-inertia factors */
    double sin_bp, cos_bp;
    double flap_lag;
} swim_rhs_ctx;

/* Fills the factors for each form. Velocities of the current are in m/s;
 * the non-dimensional context stores them scaled. */
void swim_rhs_ctx_dimensional(swim_rhs_ctx *ctx, const swim_coeffs *c,
                              double current_x, double current_y);
void swim_rhs_ctx_nondimensional(swim_rhs_ctx *ctx, const swim_coeffs_nd *c,
                                 double current_x, double current_y);

/* theta_dot from the state and the lobe in force (either form). */
double swim_theta_dot(const swim_rhs_ctx *ctx, double t, const double *y);

/* swim_ode_rhs-compatible right-hand side; ctx is a swim_rhs_ctx. */
int swim_rhs(double t, const double *y, double *dydt, void *ctx);

#endif
