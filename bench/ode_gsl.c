/* GSL odeiv2 on the benchmark problem. GSL has no events: after each step
 * the switch function is checked at the step's ends; on a sign change the
 * switch time is found on the cubic Hermite interpolant of h (from y and f
 * at both ends), the step is taken again from its start up to that time,
 * the mode flips and the integration restarts (evolve reset). msbdf needs
 * a Jacobian: forward differences, counted as right-hand-side evaluations. */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <stdio.h>
#include <stdlib.h>
#include <math.h>
#include <string.h>

#include "ode_problem.h"

static int f_gsl(double t, const double y[], double f[], void *p)
{
    return bench_rhs(t, y, f, p) == 0 ? GSL_SUCCESS : GSL_EBADFUNC;
}

static int jac_gsl(double t, const double y[], double *dfdy, double dfdt[], void *p)
{
    double f0[BENCH_N], f1[BENCH_N], yy[BENCH_N];
    bench_rhs(t, y, f0, p);
    for (int j = 0; j < BENCH_N; j++) {
        memcpy(yy, y, sizeof yy);
        double d = 1e-7 * fmax(1.0, fabs(y[j]));
        yy[j] += d;
        bench_rhs(t, yy, f1, p);
        for (int i = 0; i < BENCH_N; i++)
            dfdy[i * BENCH_N + j] = (f1[i] - f0[i]) / d;
    }
    double dt = 1e-7 * fmax(1.0, fabs(t));
    bench_rhs(t + dt, y, f1, p);
    for (int i = 0; i < BENCH_N; i++)
        dfdt[i] = (f1[i] - f0[i]) / dt;
    return GSL_SUCCESS;
}

/* The switch time in (t0, t1) from the Hermite interpolant of h. */
static double locate(const bench_problem *p, double t0, const double *y0, const double *f0,
                     double t1, const double *y1, const double *f1)
{
    double a = t0, b = t1, H = t1 - t0;
    double y[BENCH_N];
    memcpy(y, y0, sizeof y);
    for (int it = 0; it < 100; it++) {
        double m = 0.5 * (a + b), s = (m - t0) / H;
        double h00 = 2 * s * s * s - 3 * s * s + 1, h10 = s * s * s - 2 * s * s + s;
        double h01 = -2 * s * s * s + 3 * s * s, h11 = s * s * s - s * s;
        int k = SWIM_S_H;
        y[k] = h00 * y0[k] + h10 * H * f0[k] + h01 * y1[k] + h11 * H * f1[k];
        if (bench_switch(p, m, y) > 0)
            a = m;
        else
            b = m;
        if (b - a < 1e-15 * fmax(1, fabs(b)))
            break;
    }
    return b;
}

int bench_gsl(const char *method, double rtol, double *y_out, bench_problem *p)
{
    const gsl_odeiv2_step_type *T = strcmp(method, "rkf45") == 0 ? gsl_odeiv2_step_rkf45
                                  : strcmp(method, "rk8pd") == 0 ? gsl_odeiv2_step_rk8pd
                                                                 : gsl_odeiv2_step_msbdf;
    gsl_odeiv2_system sys = {f_gsl, jac_gsl, BENCH_N, p};
    /* a driver only to own step, control and evolve: msbdf insists on one */
    gsl_odeiv2_driver *drv = gsl_odeiv2_driver_alloc_standard_new(&sys, T, 1e-4, rtol * 1e-2,
                                                                  rtol, 1.0, 0.0);
    gsl_odeiv2_step *step = drv->s;
    gsl_odeiv2_control *ctl = drv->c;
    gsl_odeiv2_evolve *ev = drv->e;
    double y[BENCH_N] = {0}, t = 0, h = 1e-4, t0c = 0;
    int rc = 0;
    for (int c = 0; c < BENCH_CYCLES && !rc; c++) {
        for (int half = 0; half < 2 && !rc; half++) {
            swim_lobe l = bench_lobe(half, t0c);
            bench_enter_lobe(p, &l, t, y);
            gsl_odeiv2_evolve_reset(ev);
            gsl_odeiv2_step_reset(step);
            while (t < l.t_end && !rc) {
                double ta = t, ya[BENCH_N], fa[BENCH_N], fb[BENCH_N];
                memcpy(ya, y, sizeof ya);
                int gs = gsl_odeiv2_evolve_apply(ev, ctl, step, &sys, &t, l.t_end, &h, y);
                if (gs != GSL_SUCCESS) {
                    if (getenv("BENCH_DEBUG"))
                        fprintf(stderr, "gsl status %d at t %g\n", gs, t);
                    rc = -1;
                    break;
                }
                p->steps++;
                if (bench_switch(p, t, y) < 0) {
                    bench_rhs(ta, ya, fa, p);
                    bench_rhs(t, y, fb, p);
                    double ts = locate(p, ta, ya, fa, t, y, fb);
                    /* again from the step's start, up to the switch */
                    memcpy(y, ya, sizeof ya);
                    t = ta;
                    gsl_odeiv2_evolve_reset(ev);
                    double hh = ts - ta;
                    while (t < ts && !rc) {
                        if (gsl_odeiv2_evolve_apply(ev, ctl, step, &sys, &t, ts, &hh, y) != GSL_SUCCESS)
                            rc = -1;
                        p->steps++;
                    }
                    p->rhs.mode = -p->rhs.mode;
                    p->events++;
                    gsl_odeiv2_evolve_reset(ev);
                    gsl_odeiv2_step_reset(step);
                }
            }
            t = l.t_end; /* evolve_apply lands there; make it exact */
            if (half == 1)
                t0c = l.t_end;
        }
        y[SWIM_S_QTHETA] = 0; /* as the driver: the quadrature restarts each cycle */
    }
    memcpy(y_out, y, sizeof y);
    gsl_odeiv2_driver_free(drv);
    return rc;
}
