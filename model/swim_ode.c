/* What both methods share: set-up, the error norm, the starting step, the
 * landing on t_stop, and the dispatch to the method. */
#include "swim_ode.h"

#include <float.h>
#include <math.h>
#include <string.h>

#include "swim_ode_method.h"

const char *swim_ode_method_name(swim_ode_method m)
{
    return m == SWIM_ODE_DOPRI5 ? "dopri5" : "rk8pd";
}

int swim_ode_method_parse(const char *name)
{
    if (strcmp(name, "rk8pd") == 0)
        return SWIM_ODE_RK8PD;
    if (strcmp(name, "dopri5") == 0)
        return SWIM_ODE_DOPRI5;
    return -1;
}

swim_status swim_ode_init(swim_ode *ode, swim_ode_method method, int n,
                          swim_ode_rhs rhs, void *ctx, double rtol, double atol)
{
    memset(ode, 0, sizeof *ode);
    ode->n = n;
    ode->method = method;
    ode->rhs = rhs;
    ode->ctx = ctx;
    ode->rtol = rtol;
    ode->atol = atol;
    ode->err_old = 1e-4;
    if (n < 1 || n > SWIM_ODE_MAX_DIM ||
        (method != SWIM_ODE_RK8PD && method != SWIM_ODE_DOPRI5))
        return SWIM_ERR_INVALID;
    return method == SWIM_ODE_RK8PD ? swim_rk8pd_alloc(ode) : SWIM_OK;
}

void swim_ode_free(swim_ode *ode)
{
    if (ode->method == SWIM_ODE_RK8PD)
        swim_rk8pd_free(ode);
}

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
    double order = ode->method == SWIM_ODE_RK8PD ? 8.0 : 5.0;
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
    ode->t_reach = t_new;
    ode->truncated = 0;
    /* A truncated last step says nothing about the next one. */
    ode->h = last ? fmax(h_next, ode->h) : h_next;
    ode->counts.steps++;
}

swim_status swim_ode_step(swim_ode *ode, double t_stop)
{
    return ode->method == SWIM_ODE_RK8PD ? swim_rk8pd_step(ode, t_stop)
                                         : swim_dopri5_step(ode, t_stop);
}

double swim_ode_dense1(const swim_ode *ode, int i, double t)
{
    return ode->method == SWIM_ODE_RK8PD ? swim_rk8pd_dense1(ode, i, t)
                                         : swim_dopri5_dense1(ode, i, t);
}

swim_status swim_ode_dense(swim_ode *ode, double t, double *out)
{
    if (ode->method == SWIM_ODE_RK8PD)
        return swim_rk8pd_dense(ode, t, out);
    for (int i = 0; i < ode->n; i++)
        out[i] = swim_dopri5_dense1(ode, i, t);
    return SWIM_OK;
}

swim_status swim_ode_nudge(swim_ode *ode, double t_new)
{
    const int n = ode->n;
    double dt = t_new - ode->t, f[SWIM_ODE_MAX_DIM], ym[SWIM_ODE_MAX_DIM];
    swim_status st = swim_ode_eval(ode, ode->t, ode->y, f);
    if (st != SWIM_OK)
        return st;
    for (int i = 0; i < n; i++)
        ym[i] = ode->y[i] + 0.5 * dt * f[i];
    if ((st = swim_ode_eval(ode, ode->t + 0.5 * dt, ym, f)) != SWIM_OK)
        return st;
    for (int i = 0; i < n; i++)
        ode->y[i] += dt * f[i];
    ode->t = t_new;
    ode->f_valid = 0;
    return SWIM_OK;
}

swim_status swim_ode_truncate(swim_ode *ode, double t_end)
{
    double t_start = ode->truncated ? ode->t_base : ode->t_prev;
    if (!(t_end > t_start && t_end <= ode->t_reach))
        return SWIM_ERR_INVALID;
    if (ode->method == SWIM_ODE_RK8PD)
        return swim_rk8pd_truncate(ode, t_end);
    double y[SWIM_ODE_MAX_DIM];
    for (int i = 0; i < ode->n; i++)
        y[i] = swim_dopri5_dense1(ode, i, t_end);
    for (int i = 0; i < ode->n; i++)
        ode->y[i] = y[i];
    ode->t = t_end;
    ode->f_valid = 0;
    return SWIM_OK;
}
