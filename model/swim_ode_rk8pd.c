/* Prince-Dormand 8(7) from GSL odeiv2, under this module's error norm and
 * step control, with the dense output GSL lacks (below: degree 7, error
 * O(h^7), four more evaluations paid only by steps asked for it). */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include "swim_gsl.h"
#include <math.h>
#include <stdlib.h>
#include <threads.h>

#include "swim_ode_method.h"

/* GSL's stepper; y and f at both ends of the last step (cont[0..3]); once
 * have_poly is set, poly holds the bootstrapped interpolant less y(t_prev),
 * in powers of (t - t_prev) / h_prev; after a cut, the step's start (base). */
typedef struct {
    gsl_odeiv2_step *engine;
    double cont[4][SWIM_ODE_MAX_DIM];
    double poly[8][SWIM_ODE_MAX_DIM];
    int have_poly;
    int truncated;          /* the last step was taken again, from base */
    double base[2][SWIM_ODE_MAX_DIM];   /* its start: y, f */
} rk8pd_state;

static const double safety = 0.9, fac_min = 1.0 / 3, fac_max = 6.0;

/* GSL's stepper raises an error only when it cannot allocate (stepping
 * returns statuses): the allocation runs with GSL's handler off. */
static swim_status rk8pd_alloc(swim_ode *ode)
{
    rk8pd_state *rs = calloc(1, sizeof *rs);
    if (!rs)
        return SWIM_ERR_NOMEM;
    swim_gsl_enter();
    rs->engine = gsl_odeiv2_step_alloc(gsl_odeiv2_step_rk8pd, (size_t)ode->n);
    swim_gsl_leave();
    if (!rs->engine) {
        free(rs);
        return SWIM_ERR_NOMEM;
    }
    ode->state = rs;
    return SWIM_OK;
}

static void rk8pd_free(swim_ode *ode)
{
    rk8pd_state *rs = ode->state;
    gsl_odeiv2_step_free(rs->engine);
    free(rs);
}


/* Unchecked: a stage that is not finite makes the error estimate NaN,
 * which the step reports (a check per evaluation cost 8 % of the time). */
static int gsl_rhs(double t, const double y[], double f[], void *p)
{
    swim_ode *ode = p;
    ode->counts.rhs_evals++;
    return ode->rhs(t, y, f, ode->ctx) == 0 ? GSL_SUCCESS : GSL_EBADFUNC;
}

/* e^(1/8) by three square roots: the same value, a fifth of pow's time. */
static double eighth_root(double e)
{
    return sqrt(sqrt(sqrt(e)));
}

static swim_status rk8pd_step(swim_ode *ode, double t_stop)
{
    rk8pd_state *rs = ode->state;
    const int n = ode->n;
    double span;
    swim_status st = swim_ode_step_prologue(ode, t_stop, &span);
    if (st != SWIM_OK)
        return st;
    gsl_odeiv2_system sys = {gsl_rhs, NULL, (size_t)n, ode};
    double y_new[SWIM_ODE_MAX_DIM], f_new[SWIM_ODE_MAX_DIM], err[SWIM_ODE_MAX_DIM];

    for (;;) {
        int last;
        double h, t = ode->t;
        if ((st = swim_ode_trial_step(ode, span, &h, &last)) != SWIM_OK)
            return st;
        for (int i = 0; i < n; i++)
            y_new[i] = ode->y[i];
        int rc = gsl_odeiv2_step_apply(rs->engine, t, h, y_new, err, ode->f, f_new, &sys);
        if (rc == GSL_EBADFUNC)
            return SWIM_ERR_NONFINITE;
        if (rc != GSL_SUCCESS)
            return SWIM_ERR_INVALID;
        double e = swim_ode_norm(ode, err, ode->y, y_new);
        if (isnan(e) || !swim_ode_all_finite(y_new, n) || !swim_ode_all_finite(f_new, n))
            return SWIM_ERR_NONFINITE;
        if (!isfinite(e))
            e = 1e10;
        if (e <= 1.0) {
            double fac = e > 0 ? fmin(1.0 / fac_min, fmax(1.0 / fac_max, eighth_root(e) / safety))
                               : 1.0 / fac_max;
            for (int i = 0; i < n; i++) {
                rs->cont[0][i] = ode->y[i];
                rs->cont[1][i] = ode->f[i];
                rs->cont[2][i] = y_new[i];
                rs->cont[3][i] = f_new[i];
                ode->y[i] = y_new[i];
                ode->f[i] = f_new[i];
            }
            rs->have_poly = 0;
            rs->truncated = 0;
            swim_ode_accept(ode, t, h, last ? t_stop : t + h, h / fac, last);
            return SWIM_OK;
        }
        ode->h = h / fmin(1.0 / fac_min, eighth_root(e) / safety);
        ode->counts.rejected++;
    }
}

/* Both interpolants are written as y0 + (y1 - y0) * w + ..., so that a
 * component that does not change stays exactly constant. */
static double rk8pd_dense1(const swim_ode *ode, int i, double t)
{
    const rk8pd_state *rs = ode->state;
    double h = ode->h_prev, s = (t - ode->t_prev) / h, s2 = s * s;
    double w = s2 * (3 - 2 * s), d0 = s * (1 - s) * (1 - s), d1 = s2 * (s - 1);
    return rs->cont[0][i] + w * (rs->cont[2][i] - rs->cont[0][i]) +
           h * (d0 * rs->cont[1][i] + d1 * rs->cont[3][i]);
}

/* The dense output is a Hermite polynomial of degree 7 in s = (t - t_prev) /
 * h through y, h y' and h^2 y'' at both ends and h y' at two interior
 * points. y'' comes from a forward difference of f along the solution into
 * the step (step 3e-7 h: truncation and round-off balance there, measured,
 * and the error is damped by h^2 / 60 in the result); y' at the interior
 * points from f on the interpolant fitted so far (Enright's bootstrap: each
 * such evaluation adds one order). No interior point at 1/2: with the
 * other conditions symmetric about it, a derivative condition there leaves
 * the polynomial undetermined. */
static const double boot_at[2] = {0.25, 0.75};
#define NCOND 8

/* inverse[k]: from the first 6 + k conditions to the monomial coefficients
 * of s^0 .. s^(5+k); inverted once, by Gauss-Jordan with pivoting. */
static double inverse[3][NCOND][NCOND];
static once_flag inverse_once = ONCE_FLAG_INIT;

/* Row c of the conditions on the coefficients of s^0 .. s^(m-1): values at
 * 0 and 1, first derivatives at 0 and 1, second derivatives at 0 and 1, then
 * first derivatives at the interior points. */
static void condition_row(int c, int m, double *row)
{
    double s = c >= 6 ? boot_at[c - 6] : (double)(c & 1);
    int order = c < 2 ? 0 : c < 4 ? 1 : c < 6 ? 2 : 1;
    for (int j = 0; j < m; j++) {
        double d = j < order ? 0.0 : pow(s, j - order);
        for (int q = 0; q < order; q++)
            d *= j - q;
        row[j] = d;
    }
}

static void invert_all(void)
{
    for (int k = 0; k <= 2; k++) {
        int m = 6 + k;
        double a[NCOND][2 * NCOND];
        for (int r = 0; r < m; r++) {
            condition_row(r, m, a[r]);
            for (int c = 0; c < m; c++)
                a[r][m + c] = r == c;
        }
        for (int c = 0; c < m; c++) {
            int p = c;
            for (int r = c + 1; r < m; r++)
                if (fabs(a[r][c]) > fabs(a[p][c]))
                    p = r;
            for (int j = 0; j < 2 * m; j++) {
                double t = a[c][j];
                a[c][j] = a[p][j];
                a[p][j] = t;
            }
            double d = a[c][c];
            for (int j = 0; j < 2 * m; j++)
                a[c][j] /= d;
            for (int r = 0; r < m; r++)
                if (r != c) {
                    double f = a[r][c];
                    for (int j = 0; j < 2 * m; j++)
                        a[r][j] -= f * a[c][j];
                }
        }
        for (int r = 0; r < m; r++)
            for (int c = 0; c < m; c++)
                inverse[k][r][c] = a[r][m + c];
    }
}

/* Coefficients (m = 6 + k of them) from the first m conditions. */
static void fit(int k, const double cond[][SWIM_ODE_MAX_DIM], int n,
                double coef[][SWIM_ODE_MAX_DIM])
{
    int m = 6 + k;
    for (int j = 0; j < m; j++)
        for (int i = 0; i < n; i++) {
            double v = 0.0;
            for (int c = 0; c < m; c++)
                v += inverse[k][j][c] * cond[c][i];
            coef[j][i] = v;
        }
}

static double horner(const double coef[][SWIM_ODE_MAX_DIM], int m, int i, double s)
{
    double v = coef[m - 1][i];
    for (int j = m - 2; j >= 0; j--)
        v = v * s + coef[j][i];
    return v;
}

static swim_status fit_dense_output(swim_ode *ode)
{
    rk8pd_state *rs = ode->state;
    const int n = ode->n;
    const double h = ode->h_prev, d = 3e-7 * h;
    double cond[NCOND][SWIM_ODE_MAX_DIM], coef[NCOND][SWIM_ODE_MAX_DIM];
    double y[SWIM_ODE_MAX_DIM] = {0}, f[SWIM_ODE_MAX_DIM];
    swim_status st;
    call_once(&inverse_once, invert_all);
    /* fitted to y - y(t_prev), so that a component that does not change
     * has all-zero coefficients and stays exactly constant */
    for (int i = 0; i < n; i++) {
        cond[0][i] = 0.0;
        cond[1][i] = rs->cont[2][i] - rs->cont[0][i];
        cond[2][i] = h * rs->cont[1][i];
        cond[3][i] = h * rs->cont[3][i];
        y[i] = rs->cont[0][i] + d * rs->cont[1][i];
    }
    if ((st = swim_ode_eval(ode, ode->t_prev + d, y, f)) != SWIM_OK)
        return st;
    for (int i = 0; i < n; i++) {
        cond[4][i] = h * h * (f[i] - rs->cont[1][i]) / d;
        y[i] = rs->cont[2][i] - d * rs->cont[3][i];
    }
    if ((st = swim_ode_eval(ode, ode->t_prev + h - d, y, f)) != SWIM_OK)
        return st;
    for (int i = 0; i < n; i++)
        cond[5][i] = h * h * (rs->cont[3][i] - f[i]) / d;
    for (int k = 0; k < 2; k++) {
        fit(k, cond, n, coef);
        for (int i = 0; i < n; i++)
            y[i] = rs->cont[0][i] + horner(coef, 6 + k, i, boot_at[k]);
        if ((st = swim_ode_eval(ode, ode->t_prev + boot_at[k] * h, y, f)) != SWIM_OK)
            return st;
        for (int i = 0; i < n; i++)
            cond[6 + k][i] = h * f[i];
    }
    fit(2, cond, n, rs->poly);
    rs->have_poly = 1;
    return SWIM_OK;
}

static swim_status rk8pd_dense(swim_ode *ode, double t, double *out)
{
    rk8pd_state *rs = ode->state;
    swim_status st;
    if (!rs->have_poly && (st = fit_dense_output(ode)) != SWIM_OK)
        return st;
    double s = (t - ode->t_prev) / ode->h_prev;
    for (int i = 0; i < ode->n; i++)
        out[i] = rs->cont[0][i] + horner((const double(*)[SWIM_ODE_MAX_DIM])rs->poly,
                                          NCOND, i, s);
    return SWIM_OK;
}

static swim_status rk8pd_truncate(swim_ode *ode, double t_end)
{
    rk8pd_state *rs = ode->state;
    double h_keep = ode->h, t_from = ode->t_from, t_reach = ode->t_reach;
    if (!rs->truncated) {
        for (int i = 0; i < ode->n; i++) {
            rs->base[0][i] = rs->cont[0][i];
            rs->base[1][i] = rs->cont[1][i];
        }
    }
    ode->t = t_from;
    for (int i = 0; i < ode->n; i++) {
        ode->y[i] = rs->base[0][i];
        ode->f[i] = rs->base[1][i];
    }
    ode->f_valid = 1;
    ode->h = t_end - t_from;
    while (ode->t < t_end) {
        swim_status st = rk8pd_step(ode, t_end);
        if (st != SWIM_OK)
            return st;
    }
    ode->h = h_keep;
    ode->t_from = t_from;
    ode->t_reach = t_reach;
    rs->truncated = 1;
    ode->f_valid = 0;
    return SWIM_OK;
}

const swim_ode_type swim_ode_type_rk8pd = {
    "rk8pd", 8, rk8pd_alloc, rk8pd_step, rk8pd_dense1, rk8pd_dense,
    rk8pd_truncate, rk8pd_free,
};
