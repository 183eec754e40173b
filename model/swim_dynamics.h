/* Right-hand sides of the swimmer's equations of motion (model.md).
 *
 * The state integrates the specific angular momentum h = theta_dot + I phi_dot
 * instead of theta_dot: (I_in + I_out) theta_ddot + I_in phi_ddot is the
 * flap moment alone, so phi_ddot (with its impulses where the gait switches
 * frequency) never appears, and h is continuous across every breakpoint.
 *
 * With flap mode s = +1 (left flap open, theta_dot > 0) or -1 (right flap,
 * theta_dot < 0) and the open flap's activation a in [0, 1]:
 *
 *   dV/dt = (alpha_L/m) a theta_dot^2 R(theta) [ s sin(b+p), cos(b+p) ]
 *           - (alpha_D/m) |V - Vc| (V - Vc)
 *   dh/dt = -(alpha_L (R cos psi + r_f) / (I_in + I_out)) a s theta_dot^2
 *
 * Instant flaps: a = 1, exactly model.md's equations. With
 * flap_open_time > 0 the flap that a switch opens starts closed (a = 0)
 * and opens as a first-order lag, da/dt = (1 - a) / lag, while the flap
 * that closes is shut at once by the flow that now pushes it against the
 * body. (A law that also closed it slowly would keep the total activation
 * at 1 and so leave the moment, and the turning, unchanged.) Within a mode
 * the right-hand side is smooth: the event theta_dot = 0 switches s and
 * resets a.
 */
#ifndef SWIM_DYNAMICS_H
#define SWIM_DYNAMICS_H

#include "swim_gait.h"
#include "swim_params.h"
#include "swim_water.h"

enum {
    SWIM_S_X, SWIM_S_Y,     /* world position */
    SWIM_S_THETA,           /* outer body orientation */
    SWIM_S_H,               /* theta_dot + I phi_dot */
    SWIM_S_VX, SWIM_S_VY,   /* world velocity */
    SWIM_S_QTHETA,          /* integral of theta since the cycle start */
    SWIM_S_FLAP,            /* open flap's activation (lagged flaps only) */
    SWIM_S_COUNT
};
#define SWIM_S_DIM_INSTANT 7
#define SWIM_S_DIM_LAGGED 8

/* What the right-hand side needs besides the state: the lobe of phi in
 * force, the flap mode, the water current. Both forms share it; in the
 * non-dimensional form times, lengths and velocities are scaled. */
typedef struct {
    swim_lobe lobe;
    double mode;            /* s: +1 or -1 */
    double current_x, current_y; /* the uniform part (its value now, when it steps) */
    const swim_flow *flow;
    int lagged;             /* the flap activation is a state */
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
