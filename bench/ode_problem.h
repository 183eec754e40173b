/* The integrator benchmark's problem: the full model, paper preset, an
 * asymmetric gait (omega1 = 7, omega2 = 4 rad/s), 50 cycles from rest.
 * Every method meets the same hybrid structure: each half-lobe is its own
 * interval (phi_dot jumps at its ends), and the flap switch theta_dot = 0
 * is an event after which the mode flips and the integration restarts. */
#ifndef BENCH_ODE_PROBLEM_H
#define BENCH_ODE_PROBLEM_H

#include "swim_dynamics.h"
#include "swim_ode.h"

#define BENCH_W1 7.0
#define BENCH_W2 4.0
#define BENCH_CYCLES 50
#define BENCH_N SWIM_S_DIM_INSTANT

typedef struct {
    swim_rhs_ctx rhs;
    long rhs_evals, steps, events;
} bench_problem;

void bench_problem_init(bench_problem *p);
/* Half `half` (0, 1) of the cycle that starts at t0; the next cycle starts
 * at the end of half 1, exactly as the project's driver lays them out. */
swim_lobe bench_lobe(int half, double t0);
/* Sets the lobe and the mode read off the state (as the driver does). */
void bench_enter_lobe(bench_problem *p, const swim_lobe *l, double t, const double *y);
/* s theta_dot: > 0 while the mode holds. */
double bench_switch(const bench_problem *p, double t, const double *y);
/* The right-hand side, counted. */
int bench_rhs(double t, const double *y, double *f, void *p);

/* The error of a final state against the reference: max over components
 * of |diff| / scale (0.1 m, 0.1 m, 1 rad, 1 rad/s, 0.05 m/s, 0.05 m/s). */
double bench_error(const double *y, const double *ref);

typedef struct {
    const char *method;
    double rtol;
    double error, seconds;
    long rhs_evals, steps, events;
    int ok;
} bench_result;

/* The integrators compared: each fills y (the final state) and the counts;
 * returns 0 on success. */
int bench_ours(const swim_ode_type *method, double rtol, double *y, bench_problem *p);
int bench_gsl(const char *method, double rtol, double *y, bench_problem *p);
int bench_cvode(int bdf, double rtol, double *y, bench_problem *p);

#endif
