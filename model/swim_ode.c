#include "swim_ode.h"

#include <float.h>
#include <math.h>

/* Dormand & Prince (1980) coefficients; dense output of Shampine (1986) as
 * in Hairer, Norsett & Wanner, Solving ODEs I, code DOPRI5. */
static const double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
static const double a21 = 1.0 / 5;
static const double a31 = 3.0 / 40, a32 = 9.0 / 40;
static const double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
static const double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187,
                    a53 = 64448.0 / 6561, a54 = -212.0 / 729;
static const double a61 = 9017.0 / 3168, a62 = -355.0 / 33,
                    a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                    a65 = -5103.0 / 18656;
static const double a71 = 35.0 / 384, a73 = 500.0 / 1113, a74 = 125.0 / 192,
                    a75 = -2187.0 / 6784, a76 = 11.0 / 84;
static const double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920,
                    e5 = -17253.0 / 339200, e6 = 22.0 / 525, e7 = -1.0 / 40;
static const double d1 = -12715105075.0 / 11282082432.0,
                    d3 = 87487479700.0 / 32700410799.0,
                    d4 = -10690763975.0 / 1880347072.0,
                    d5 = 701980252875.0 / 199316789632.0,
                    d6 = -1453857185.0 / 822651844.0,
                    d7 = 69997945.0 / 29380423.0;

static const double safety = 0.9, fac_min = 0.2, fac_max = 10.0;
static const double beta = 0.04, expo = 0.2 - 0.04 * 0.75;

void swim_ode_init(swim_ode *ode, int n, swim_ode_rhs rhs, void *ctx,
                   double rtol, double atol)
{
    ode->n = n;
    ode->rhs = rhs;
    ode->ctx = ctx;
    ode->rtol = rtol;
    ode->atol = atol;
    ode->h_max = 0.0;
    ode->t = 0.0;
    ode->h = 0.0;
    ode->f_valid = 0;
    ode->err_old = 1e-4;
    ode->t_prev = 0.0;
    ode->h_prev = 0.0;
    ode->counts.steps = ode->counts.rejected = ode->counts.rhs_evals = 0;
}

static int all_finite(const double *v, int n)
{
    for (int i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

static swim_status eval(swim_ode *ode, double t, const double *y, double *f)
{
    ode->counts.rhs_evals++;
    if (ode->rhs(t, y, f, ode->ctx) != 0 || !all_finite(f, ode->n))
        return SWIM_ERR_NONFINITE;
    return SWIM_OK;
}

static double weighted_rms(const swim_ode *ode, const double *v,
                           const double *y0, const double *y1)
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
    double y1[SWIM_ODE_MAX_DIM], f1[SWIM_ODE_MAX_DIM], diff[SWIM_ODE_MAX_DIM];
    double dnf = weighted_rms(ode, ode->f, ode->y, ode->y);
    double dny = weighted_rms(ode, ode->y, ode->y, ode->y);
    double h = (dnf <= 1e-10 || dny <= 1e-10) ? 1e-6 : 0.01 * dny / dnf;
    h = fmin(h, span);
    for (int i = 0; i < n; i++)
        y1[i] = ode->y[i] + h * ode->f[i];
    swim_status st = eval(ode, ode->t + h, y1, f1);
    if (st != SWIM_OK)
        return st;
    for (int i = 0; i < n; i++)
        diff[i] = f1[i] - ode->f[i];
    double der2 = weighted_rms(ode, diff, ode->y, ode->y) / h;
    double der = fmax(der2, dnf);
    double h1 = der <= 1e-15 ? fmax(1e-6, h * 1e-3) : pow(0.01 / der, 0.2);
    *h_out = fmin(fmin(100 * h, h1), span);
    return SWIM_OK;
}

swim_status swim_ode_restart(swim_ode *ode, double t, const double *y)
{
    ode->t = t;
    for (int i = 0; i < ode->n; i++)
        ode->y[i] = y[i];
    if (!all_finite(ode->y, ode->n))
        return SWIM_ERR_NONFINITE;
    ode->f_valid = 0;
    swim_status st = eval(ode, t, ode->y, ode->f);
    if (st == SWIM_OK)
        ode->f_valid = 1;
    return st;
}

swim_status swim_ode_step(swim_ode *ode, double t_stop)
{
    const int n = ode->n;
    double *y = ode->y, *k1 = ode->f;
    double k2[SWIM_ODE_MAX_DIM], k3[SWIM_ODE_MAX_DIM], k4[SWIM_ODE_MAX_DIM],
        k5[SWIM_ODE_MAX_DIM], k6[SWIM_ODE_MAX_DIM], k7[SWIM_ODE_MAX_DIM];
    double ys[SWIM_ODE_MAX_DIM], y_new[SWIM_ODE_MAX_DIM],
        err[SWIM_ODE_MAX_DIM];
    swim_status st;
    double span = t_stop - ode->t;

    if (!(span > 0))
        return SWIM_ERR_INVALID;
    if (!ode->f_valid && (st = swim_ode_restart(ode, ode->t, y)) != SWIM_OK)
        return st;
    if (ode->h <= 0 && (st = initial_step(ode, span, &ode->h)) != SWIM_OK)
        return st;

    for (;;) {
        double h = ode->h;
        if (ode->h_max > 0 && h > ode->h_max)
            h = ode->h_max;
        /* Land on t_stop exactly; stretch by up to 1 % rather than leave a
         * sliver step behind. */
        int last = 0;
        if (h >= span * 0.99) {
            h = span;
            last = 1;
        }
        double t = ode->t;
        if (h < 16 * DBL_EPSILON * fmax(fabs(t), 1e-300) || h <= 0)
            return SWIM_ERR_STEP_UNDERFLOW;

        for (int i = 0; i < n; i++)
            ys[i] = y[i] + h * a21 * k1[i];
        if ((st = eval(ode, t + c2 * h, ys, k2)) != SWIM_OK)
            return st;
        for (int i = 0; i < n; i++)
            ys[i] = y[i] + h * (a31 * k1[i] + a32 * k2[i]);
        if ((st = eval(ode, t + c3 * h, ys, k3)) != SWIM_OK)
            return st;
        for (int i = 0; i < n; i++)
            ys[i] = y[i] + h * (a41 * k1[i] + a42 * k2[i] + a43 * k3[i]);
        if ((st = eval(ode, t + c4 * h, ys, k4)) != SWIM_OK)
            return st;
        for (int i = 0; i < n; i++)
            ys[i] = y[i] + h * (a51 * k1[i] + a52 * k2[i] + a53 * k3[i] +
                                a54 * k4[i]);
        if ((st = eval(ode, t + c5 * h, ys, k5)) != SWIM_OK)
            return st;
        for (int i = 0; i < n; i++)
            ys[i] = y[i] + h * (a61 * k1[i] + a62 * k2[i] + a63 * k3[i] +
                                a64 * k4[i] + a65 * k5[i]);
        double t_new = last ? t_stop : t + h;
        if ((st = eval(ode, t_new, ys, k6)) != SWIM_OK)
            return st;
        for (int i = 0; i < n; i++)
            y_new[i] = y[i] + h * (a71 * k1[i] + a73 * k3[i] + a74 * k4[i] +
                                   a75 * k5[i] + a76 * k6[i]);
        if ((st = eval(ode, t_new, y_new, k7)) != SWIM_OK)
            return st;
        for (int i = 0; i < n; i++)
            err[i] = h * (e1 * k1[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] +
                          e6 * k6[i] + e7 * k7[i]);
        double e = weighted_rms(ode, err, y, y_new);
        if (!isfinite(e))
            e = 1e10;

        if (e <= 1.0) {
            double fac = pow(e, expo) * pow(ode->err_old, -beta) / safety;
            fac = fmax(1.0 / fac_max, fmin(1.0 / fac_min, fac));
            double h_next = h / fac;
            ode->err_old = fmax(e, 1e-4);
            for (int i = 0; i < n; i++) {
                double dy = y_new[i] - y[i];
                double bspl = h * k1[i] - dy;
                ode->cont[0][i] = y[i];
                ode->cont[1][i] = dy;
                ode->cont[2][i] = bspl;
                ode->cont[3][i] = dy - h * k7[i] - bspl;
                ode->cont[4][i] = h * (d1 * k1[i] + d3 * k3[i] + d4 * k4[i] +
                                       d5 * k5[i] + d6 * k6[i] + d7 * k7[i]);
                y[i] = y_new[i];
                k1[i] = k7[i];
            }
            ode->t_prev = t;
            ode->h_prev = h;
            ode->t = t_new;
            /* A truncated last step says nothing about the next one. */
            ode->h = last ? fmax(h_next, ode->h) : h_next;
            ode->counts.steps++;
            return SWIM_OK;
        }
        double fac = pow(e, expo) / safety;
        ode->h = h / fmin(1.0 / fac_min, fac);
        ode->counts.rejected++;
    }
}

double swim_ode_dense1(const swim_ode *ode, int i, double t)
{
    double s = (t - ode->t_prev) / ode->h_prev, s1 = 1.0 - s;
    return ode->cont[0][i] +
           s * (ode->cont[1][i] +
                s1 * (ode->cont[2][i] +
                      s * (ode->cont[3][i] + s1 * ode->cont[4][i])));
}

void swim_ode_dense(const swim_ode *ode, double t, double *out)
{
    for (int i = 0; i < ode->n; i++)
        out[i] = swim_ode_dense1(ode, i, t);
}
