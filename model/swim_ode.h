/* Explicit Runge-Kutta integration with the caller owning breakpoints, on
 * fixed-size arrays, for systems of at most SWIM_ODE_MAX_DIM states.
 *
 * The method is a type, as GSL's gsl_odeiv2_step_type: a table of its
 * name, order and operations, with its own state private to its file.
 *
 *   swim_ode_rk8pd   Prince-Dormand 8(7), GSL odeiv2's stepper (the default:
 *                    make bench measures it 1.3-3x faster than DOPRI5 at
 *                    errors of 1e-6 and below). GSL gives no dense output,
 *                    so the method bootstraps one of degree 7 (four more
 *                    evaluations, only for steps asked for it), and
 *                    truncating takes the step again to end it at an event.
 *   swim_ode_dopri5  Dormand-Prince 5(4) with FSAL and Shampine's 4th-order
 *                    dense output, written here (faster at errors of 1e-4
 *                    and above).
 *
 * Error control: a step is accepted when the weighted RMS norm of the
 * embedded error estimate is at most 1,
 *
 *     sqrt( 1/n sum_i ( e_i / (atol + rtol max(|y0_i|, |y1_i|)) )^2 ) <= 1,
 *
 * so rtol is the relative local error per step and atol the absolute floor
 * (in the units of each state). The global error grows with the number of
 * steps; tests measure it, they do not assume it.
 *
 * Every method uses this norm and advances the higher-order solution.
 * Step-size control is Hairer's PI controller (beta = 0.04 for DOPRI5, 0
 * for RK8PD); the first step comes from Hairer's starting-step estimate.
 * The caller owns breakpoints: swim_ode_step never steps past t_stop and
 * lands on it exactly. */
#ifndef SWIM_ODE_H
#define SWIM_ODE_H

#include <stddef.h>

#include "swim_names.h"
#include "swim_status.h"

#define SWIM_ODE_MAX_DIM 10

/* Returns 0 on success, nonzero to abort the integration. */
typedef int (*swim_ode_rhs)(double t, const double *y, double *dydt, void *ctx);

typedef struct {
    long steps;          /* accepted steps */
    long rejected;       /* rejected steps */
    long rhs_evals;      /* right-hand-side evaluations */
} swim_ode_counts;

/* A method; its table is private (model/internal/swim_ode_method.h). */
typedef struct swim_ode_type swim_ode_type;

extern const swim_ode_type *const swim_ode_rk8pd;
extern const swim_ode_type *const swim_ode_dopri5;

/* Every method, NULL-terminated: the names a scenario may give, also as a
 * name table. */
extern const swim_ode_type *const swim_ode_types[];
extern const swim_names swim_ode_names;

const swim_ode_type *swim_ode_type_find(const char *name);   /* NULL if unknown */
const char *swim_ode_type_name(const swim_ode_type *t);
int swim_ode_type_order(const swim_ode_type *t);

typedef struct {
    const swim_ode_type *type;
    void *state;         /* the method's own, allocated by swim_ode_init */
    int n;
    swim_ode_rhs rhs;
    void *ctx;
    double rtol, atol;
    double h_max;        /* 0: unlimited */

    double t, h;         /* current time, next trial step */
    double y[SWIM_ODE_MAX_DIM];
    double f[SWIM_ODE_MAX_DIM];     /* f(t, y): first stage of the next step */
    int f_valid;
    double err_old;

    /* The last accepted step is [t_prev, t_prev + h_prev]: the dense output
     * covers it. It was taken from t_from to t_reach; a cut (truncate) ends
     * it anywhere in (t_from, t_reach]. */
    double t_prev, h_prev;
    double t_from, t_reach;

    swim_ode_counts counts;
} swim_ode;

/* SWIM_ERR_INVALID for a bad dimension or no method, SWIM_ERR_NOMEM when
 * the method's state cannot be allocated. An initialised integrator holds
 * memory until swim_ode_free (safe to call twice, and after a failed init). */
swim_status swim_ode_init(swim_ode *ode, const swim_ode_type *type, int n, swim_ode_rhs rhs,
                          void *ctx, double rtol, double atol);
void swim_ode_free(swim_ode *ode);

/* Forgets the steps taken (step size, counts, dense output) but keeps the
 * method's memory: the next use behaves as after swim_ode_init. */
void swim_ode_reset(swim_ode *ode);

/* Restarts at (t, y): the right-hand side may have changed (an event or a
 * breakpoint), so f is recomputed. The last step size is kept as a guess. */
swim_status swim_ode_restart(swim_ode *ode, double t, const double *y);

/* One accepted step towards t_stop (> t). On return ode->t, ode->y hold the
 * new point (ode->t == t_stop exactly when the step reached it) and the dense
 * output covers [t_prev, t]. */
swim_status swim_ode_step(swim_ode *ode, double t_stop);

/* Dense output at t in [t_prev, t]. swim_ode_dense1 is one component at no
 * cost (for RK8PD a cubic Hermite interpolant: good enough to locate an
 * event, whose state then comes from swim_ode_truncate). swim_ode_dense is
 * the whole state at the method's accuracy; for RK8PD its first call in a
 * step costs four right-hand-side evaluations. */
double swim_ode_dense1(const swim_ode *ode, int i, double t);
swim_status swim_ode_dense(swim_ode *ode, double t, double *out);

/* Makes the last step end at t_end in (t_from, t_reach]: ode->t = t_end
 * and ode->y the state there at the method's accuracy (DOPRI5 from the
 * dense output, RK8PD by stepping again from t_from), with the dense output
 * over [t_prev, t_end]. It may be called again with another t_end in that
 * range (to refine an event). Call swim_ode_restart before the next step:
 * the right-hand side is left to change. */
swim_status swim_ode_truncate(swim_ode *ode, double t_end);

/* The last accepted step (the dense output's): its start and size; and the range
 * a cut may end it in: (*from, *reach]. */
void swim_ode_last_step(const swim_ode *ode, double *start, double *size);
void swim_ode_cut_range(const swim_ode *ode, double *from, double *reach);

/* Moves the state at ode->t to t_new (either side) with one explicit
 * midpoint step, local error O(dt^3): for polishing an event time by a dt
 * far below the step (two evaluations where a step again costs 13). Call
 * swim_ode_restart before the next step. */
swim_status swim_ode_nudge(swim_ode *ode, double t_new);

#endif
