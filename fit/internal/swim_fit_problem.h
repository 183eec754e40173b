/* What the fit's parts share: the problem in the logistic coordinates u
 * (value = lo + (hi - lo) / (1 + exp(-u)), so every trial point lies inside
 * its bound and a small value keeps its relative resolution), the residual
 * vector and its Jacobian. Private to fit/. */
#ifndef SWIM_FIT_PROBLEM_H
#define SWIM_FIT_PROBLEM_H

#include <gsl/gsl_matrix.h>
#include <gsl/gsl_vector.h>

#include "swim_fit.h"

/* The residual of a trial point the model could not swim: large enough
 * that the trust region rejects the step, finite so that norms stay so. */
#define SWIM_FIT_FAILED_RESIDUAL 1e6

typedef struct {
    const swim_robot *base;     /* the start robot: the fixed keys */
    double amplitude;
    const swim_fit_settings *set;
    const swim_fit_experiment *exp;
    int n_exp;
    size_t *offset;             /* first residual of each experiment: 3 per sample */
    double **times;             /* each track's instants, contiguous (swim_sim_sample_at) */
    size_t n_res;
    double limit_fraction;      /* continuation: samples after this share of a track are masked */
    long evaluations, simulations, failed;
} swim_fit_problem;

swim_status swim_fit_problem_init(swim_fit_problem *p, const swim_robot *base, double amplitude,
                                  const swim_fit_settings *set, const swim_fit_experiment *exp,
                                  int n_exp);
void swim_fit_problem_free(swim_fit_problem *p);

double swim_fit_value(const swim_fit_problem *p, int j, double u);
double swim_fit_coordinate(const swim_fit_problem *p, int j, double value);
/* d value / d u at u */
double swim_fit_slope(const swim_fit_problem *p, int j, double u);
/* The robot at the point u (the fixed keys from the start robot). */
void swim_fit_robot_at(const swim_fit_problem *p, const double *u, swim_robot *r);
/* The extras at the point u (the fixed ones from the settings). */
void swim_fit_extras_at(const swim_fit_problem *p, const double *u, swim_fit_extras *x);
/* Experiment e's time offset at the point u. */
double swim_fit_offset_at(const swim_fit_problem *p, const double *u, int e);

/* The weighted residuals at u, every experiment in parallel. A point the
 * model cannot swim gets SWIM_FIT_FAILED_RESIDUAL everywhere; *failed
 * (may be NULL) says so. */
void swim_fit_residuals(swim_fit_problem *p, const double *u, double *res, int *failed);

/* Central differences in u, every (experiment, key) in parallel. */
void swim_fit_jacobian(swim_fit_problem *p, const double *u, gsl_matrix *J);

/* Standard errors, correlations and the rank check from J (in u) at the
 * optimum u, with the weighted residuals res; fills those fields of r. */
swim_status swim_fit_statistics(const swim_fit_problem *p, const double *u, const gsl_matrix *J,
                                const double *res, swim_fit_result *r);

/* The track's phi column, NAN where a row has none (to free; NULL: no
 * memory). */
double *swim_fit_tracked_phi(const swim_fit_experiment *x);

/* After a misfit: a warning naming the held key (a robot key, max_rate,
 * the current, the clock) whose freeing would remove the largest share of
 * the chi-square to first order, with every candidate's share. */
void swim_fit_explain_misfit(swim_fit_problem *p, const double *u, const gsl_matrix *J,
                             const double *res, swim_fit_result *r);

#endif
