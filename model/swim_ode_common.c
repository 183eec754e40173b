/* What every integration method shares: the error norm, the starting step,
 * landing on t_stop, restarts and the bookkeeping of an accepted step. */
#include <float.h>
#include <math.h>

#include "swim_ode_method.h"

int swim_ode_all_finite(const double *v, int n)
{
    /* x * 0 is 0 for finite x and NaN for an infinity or NaN: one branch
     * instead of one per component (this runs on every evaluation) */
    double sum = 0.0;
    for (int i = 0; i < n; i++)
        sum += v[i] * 0.0;
    return sum == 0.0;
}

swim_status swim_ode_eval(swim_ode *ode, double t, const double *y, double *f)
{
    ode->counts.rhs_evals++;
    if (ode->rhs(t, y, f, ode->ctx) != 0 || !swim_ode_all_finite(f, ode->n))
        return SWIM_ERR_NONFINITE;
    return SWIM_OK;
}

double swim_ode_norm(const swim_ode *ode, const double *v, const double *y0,
                     const double *y1)
{
    double sum = 0.0;
    for (int i = 0; i < ode->n; i++) {
        double sc = ode->atol + ode->rtol * fmax(fabs(y0[i]), fabs(y1[i]));
        double q = v[i] / sc;
        sum += q * q;
    }
    return sqrt(sum / ode->n);
}

/* Hairer's starting step: h such that an Euler step changes y by about
 * 1 % of its scale, corrected by an estimate of the second derivative. */
static swim_status initial_step(swim_ode *ode, double span, double *h_out)
{
    int n = ode->n;
    double order = ode->type->order;
    double y1[SWIM_ODE_MAX_DIM], f1[SWIM_ODE_MAX_DIM], diff[SWIM_ODE_MAX_DIM];
    double dnf = swim_ode_norm(ode, ode->f, ode->y, ode->y);
    double dny = swim_ode_norm(ode, ode->y, ode->y, ode->y);
    double h = (dnf <= 1e-10 || dny <= 1e-10) ? 1e-6 : 0.01 * dny / dnf;
    h = fmin(h, span);
    for (int i = 0; i < n; i++)
        y1[i] = ode->y[i] + h * ode->f[i];
    swim_status st = swim_ode_eval(ode, ode->t + h, y1, f1);
    if (st != SWIM_OK)
        return st;
    for (int i = 0; i < n; i++)
        diff[i] = f1[i] - ode->f[i];
    double der2 = swim_ode_norm(ode, diff, ode->y, ode->y) / h;
    double der = fmax(der2, dnf);
    double h1 = der <= 1e-15 ? fmax(1e-6, h * 1e-3) : pow(0.01 / der, 1.0 / order);
    *h_out = fmin(fmin(100 * h, h1), span);
    return SWIM_OK;
}

swim_status swim_ode_restart(swim_ode *ode, double t, const double *y)
{
    ode->t = t;
    for (int i = 0; i < ode->n; i++)
        ode->y[i] = y[i];
    if (!swim_ode_all_finite(ode->y, ode->n))
        return SWIM_ERR_NONFINITE;
    ode->f_valid = 0;
    swim_status st = swim_ode_eval(ode, t, ode->y, ode->f);
    if (st == SWIM_OK)
        ode->f_valid = 1;
    return st;
}

swim_status swim_ode_step_prologue(swim_ode *ode, double t_stop, double *span)
{
    swim_status st;
    *span = t_stop - ode->t;
    if (!(*span > 0))
        return SWIM_ERR_INVALID;
    if (!ode->f_valid && (st = swim_ode_restart(ode, ode->t, ode->y)) != SWIM_OK)
        return st;
    if (ode->h <= 0 && (st = initial_step(ode, *span, &ode->h)) != SWIM_OK)
        return st;
    return SWIM_OK;
}

swim_status swim_ode_trial_step(const swim_ode *ode, double span, double *h, int *last)
{
    *h = ode->h;
    if (ode->h_max > 0 && *h > ode->h_max)
        *h = ode->h_max;
    *last = 0;
    if (*h >= span * 0.99) {
        *h = span;
        *last = 1;
    }
    if (*h < 16 * DBL_EPSILON * fmax(fabs(ode->t), 1e-300) || *h <= 0)
        return SWIM_ERR_STEP_UNDERFLOW;
    return SWIM_OK;
}

void swim_ode_accept(swim_ode *ode, double t, double h, double t_new,
                     double h_next, int last)
{
    ode->t_prev = t;
    ode->h_prev = h;
    ode->t = t_new;
    ode->t_from = t;
    ode->t_reach = t_new;
    /* A truncated last step says nothing about the next one. */
    ode->h = last ? fmax(h_next, ode->h) : h_next;
    ode->counts.steps++;
}
