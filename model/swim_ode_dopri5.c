/* Dormand-Prince 5(4), FSAL, with Shampine's 4th-order dense output. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "swim_ode_method.h"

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

/* The continuous extension's coefficients over the last accepted step. */
typedef struct {
    double cont[5][SWIM_ODE_MAX_DIM];
} dopri5_state;

static const double safety = 0.9, fac_min = 0.2, fac_max = 10.0;
static const double beta = 0.04, expo = 0.2 - 0.04 * 0.75;

static swim_status dopri5_step(swim_ode *ode, double t_stop)
{
    dopri5_state *ds = ode->state;
    const int n = ode->n;
    double *y = ode->y, *k1 = ode->f;
    double k2[SWIM_ODE_MAX_DIM], k3[SWIM_ODE_MAX_DIM], k4[SWIM_ODE_MAX_DIM],
        k5[SWIM_ODE_MAX_DIM], k6[SWIM_ODE_MAX_DIM], k7[SWIM_ODE_MAX_DIM];
    double ys[SWIM_ODE_MAX_DIM], y_new[SWIM_ODE_MAX_DIM],
        err[SWIM_ODE_MAX_DIM];
    double span;
    swim_status st = swim_ode_step_prologue(ode, t_stop, &span);
    if (st != SWIM_OK)
        return st;

    for (;;) {
        int last;
        double h, t = ode->t;
        if ((st = swim_ode_trial_step(ode, span, &h, &last)) != SWIM_OK)
            return st;

        for (int i = 0; i < n; i++)
            ys[i] = y[i] + h * a21 * k1[i];
        if ((st = swim_ode_eval(ode, t + c2 * h, ys, k2)) != SWIM_OK)
            return st;
        for (int i = 0; i < n; i++)
            ys[i] = y[i] + h * (a31 * k1[i] + a32 * k2[i]);
        if ((st = swim_ode_eval(ode, t + c3 * h, ys, k3)) != SWIM_OK)
            return st;
        for (int i = 0; i < n; i++)
            ys[i] = y[i] + h * (a41 * k1[i] + a42 * k2[i] + a43 * k3[i]);
        if ((st = swim_ode_eval(ode, t + c4 * h, ys, k4)) != SWIM_OK)
            return st;
        for (int i = 0; i < n; i++)
            ys[i] = y[i] + h * (a51 * k1[i] + a52 * k2[i] + a53 * k3[i] +
                                a54 * k4[i]);
        if ((st = swim_ode_eval(ode, t + c5 * h, ys, k5)) != SWIM_OK)
            return st;
        for (int i = 0; i < n; i++)
            ys[i] = y[i] + h * (a61 * k1[i] + a62 * k2[i] + a63 * k3[i] +
                                a64 * k4[i] + a65 * k5[i]);
        double t_new = last ? t_stop : t + h;
        if ((st = swim_ode_eval(ode, t_new, ys, k6)) != SWIM_OK)
            return st;
        for (int i = 0; i < n; i++)
            y_new[i] = y[i] + h * (a71 * k1[i] + a73 * k3[i] + a74 * k4[i] +
                                   a75 * k5[i] + a76 * k6[i]);
        if ((st = swim_ode_eval(ode, t_new, y_new, k7)) != SWIM_OK)
            return st;
        for (int i = 0; i < n; i++)
            err[i] = h * (e1 * k1[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] +
                          e6 * k6[i] + e7 * k7[i]);
        double e = swim_ode_norm(ode, err, y, y_new);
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
                ds->cont[0][i] = y[i];
                ds->cont[1][i] = dy;
                ds->cont[2][i] = bspl;
                ds->cont[3][i] = dy - h * k7[i] - bspl;
                ds->cont[4][i] = h * (d1 * k1[i] + d3 * k3[i] + d4 * k4[i] +
                                       d5 * k5[i] + d6 * k6[i] + d7 * k7[i]);
                y[i] = y_new[i];
                k1[i] = k7[i];
            }
            swim_ode_accept(ode, t, h, t_new, h_next, last);
            return SWIM_OK;
        }
        double fac = pow(e, expo) / safety;
        ode->h = h / fmin(1.0 / fac_min, fac);
        ode->counts.rejected++;
    }
}

static double dopri5_dense1(const swim_ode *ode, int i, double t)
{
    const dopri5_state *ds = ode->state;
    double s = (t - ode->t_prev) / ode->h_prev, s1 = 1.0 - s;
    return ds->cont[0][i] +
           s * (ds->cont[1][i] +
                s1 * (ds->cont[2][i] +
                      s * (ds->cont[3][i] + s1 * ds->cont[4][i])));
}

static swim_status dopri5_dense(swim_ode *ode, double t, double *out)
{
    for (int i = 0; i < ode->n; i++)
        out[i] = dopri5_dense1(ode, i, t);
    return SWIM_OK;
}

/* The cut: the state read off the dense output, which stays valid over the
 * whole step. */
static swim_status dopri5_truncate(swim_ode *ode, double t_end)
{
    double y[SWIM_ODE_MAX_DIM];
    for (int i = 0; i < ode->n; i++)
        y[i] = dopri5_dense1(ode, i, t_end);
    for (int i = 0; i < ode->n; i++)
        ode->y[i] = y[i];
    ode->t = t_end;
    ode->f_valid = 0;
    return SWIM_OK;
}

static swim_status dopri5_alloc(swim_ode *ode)
{
    ode->state = calloc(1, sizeof(dopri5_state));
    return ode->state ? SWIM_OK : SWIM_ERR_NOMEM;
}

static void dopri5_free(swim_ode *ode)
{
    free(ode->state);
}

const swim_ode_type swim_ode_type_dopri5 = {
    "dopri5", 5, dopri5_alloc, dopri5_step, dopri5_dense1, dopri5_dense,
    dopri5_truncate, dopri5_free,
};
