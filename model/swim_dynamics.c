/* The equations of motion: the right-hand side in both forms. */
#include "swim_dynamics.h"

#include <math.h>

void swim_rhs_ctx_dimensional(swim_rhs_ctx *x, const swim_coeffs *c,
                              double current_x, double current_y)
{
    x->mode = -1.0;
    x->current_x = current_x;
    x->current_y = current_y;
    x->lagged = c->flap_lag > 0;
    x->inertia_ratio = c->inertia_ratio;
    x->force = c->force_per_mass;
    x->drag = c->drag_per_mass;
    x->moment = c->moment_per_inertia;
    x->sin_bp = c->sin_bp;
    x->cos_bp = c->cos_bp;
    x->flap_lag = c->flap_lag;
}

void swim_rhs_ctx_nondimensional(swim_rhs_ctx *x, const swim_coeffs_nd *c,
                                 double current_x, double current_y)
{
    double v_unit = c->length * c->omega_ref;
    x->mode = -1.0;
    x->current_x = current_x / v_unit;
    x->current_y = current_y / v_unit;
    x->lagged = c->flap_lag > 0;
    x->inertia_ratio = c->inertia_ratio;
    x->force = c->c1;
    x->drag = c->drag;
    x->moment = c->c2;
    x->sin_bp = c->sin_bp;
    x->cos_bp = c->cos_bp;
    x->flap_lag = c->flap_lag;
}

double swim_theta_dot(const swim_rhs_ctx *x, double t, const double *y)
{
    /* phi_dot only: one cosine, no sine (this is on every evaluation) */
    const swim_lobe *l = &x->lobe;
    double phi_dot = l->ramp ? l->rate : l->sign * l->amplitude * l->omega * cos(swim_lobe_phase(l, t));
    return y[SWIM_S_H] - x->inertia_ratio * phi_dot;
}

int swim_rhs(double t, const double *y, double *dydt, void *ctx)
{
    const swim_rhs_ctx *x = ctx;
    double theta_dot = swim_theta_dot(x, t, y);
    double a = 1.0;
    if (x->lagged) {
        a = y[SWIM_S_FLAP];
        dydt[SWIM_S_FLAP] = (1.0 - a) / x->flap_lag;
    }
    double push = x->force * a * theta_dot * theta_dot;
    double fb_x = push * x->mode * x->sin_bp, fb_y = push * x->cos_bp;
    double c = cos(y[SWIM_S_THETA]), s = sin(y[SWIM_S_THETA]);
    double cx = x->current_x, cy = x->current_y;
    if (x->flow)
        swim_flow_add(x->flow, t, y[SWIM_S_X], y[SWIM_S_Y], &cx, &cy);
    double ux = y[SWIM_S_VX] - cx, uy = y[SWIM_S_VY] - cy;
    double drag = x->drag * sqrt(ux * ux + uy * uy);

    dydt[SWIM_S_X] = y[SWIM_S_VX];
    dydt[SWIM_S_Y] = y[SWIM_S_VY];
    dydt[SWIM_S_THETA] = theta_dot;
    dydt[SWIM_S_H] = -x->moment * a * x->mode * theta_dot * theta_dot;
    dydt[SWIM_S_VX] = c * fb_x - s * fb_y - drag * ux;
    dydt[SWIM_S_VY] = s * fb_x + c * fb_y - drag * uy;
    dydt[SWIM_S_QTHETA] = y[SWIM_S_THETA];
    return 0;
}
