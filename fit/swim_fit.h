/* Calibration: the robot's parameters from tracked experiments.
 *
 * Weighted nonlinear least squares of the full model's trajectory, sampled
 * at the track's own instants (dense output), against the track: GSL's
 * trust-region Levenberg-Marquardt (gsl_multifit_nlinear) on parameters
 * mapped into their bounds by a logistic, with central finite differences
 * for the Jacobian (README "Calibration"). Local minima: several starts,
 * each by continuation over the tracks' length. At the optimum: standard
 * errors from the Jacobian, the correlation matrix and a warning naming
 * the keys when the Jacobian is nearly rank-deficient. */
#ifndef SWIM_FIT_H
#define SWIM_FIT_H

#include "swim_gait.h"
#include "swim_params.h"
#include "swim_sim.h"

#define SWIM_FIT_MAX_FREE 14
#define SWIM_FIT_MAX_WARNINGS 8

/* One tracked sample (SI, rad); a missing cell has its flag 0. */
typedef struct {
    double t, x, y, theta;
    unsigned char has_x, has_y, has_theta;
} swim_track_point;

typedef struct {
    swim_track_point *point;
    long n;
} swim_track;

void swim_track_free(swim_track *t);

/* How far past the gait's end an instant may lie and still be its end: a
 * time printed with 10 digits is that close. */
static inline double swim_track_end_slack(double t_end)
{
    return 1e-9 * (1.0 + t_end);
}

/* One experiment: the gait swum from rest at the pose, in a current, and
 * what the tracker saw. */
typedef struct {
    const char *name;           /* for reports */
    swim_gait gait;
    swim_pose start;
    double current_x, current_y;
    swim_track track;
} swim_fit_experiment;

typedef struct {
    int n_free;
    const swim_key *key[SWIM_FIT_MAX_FREE];     /* robot keys */
    double lo[SWIM_FIT_MAX_FREE], hi[SWIM_FIT_MAX_FREE]; /* user units */
    double position_sigma;      /* m */
    double heading_sigma;       /* rad */
    int starts;                 /* the given start and starts - 1 others */
    int stages;                 /* continuation: 1/stages, 2/stages, ... of each track */
    int max_iterations;         /* per stage */
    double fd_step;             /* finite-difference step, in the logistic coordinate */
    long seed;                  /* of the other starts */
    swim_sim_settings sim;      /* integrator (current and samples come from the experiments) */
} swim_fit_settings;

void swim_fit_settings_default(swim_fit_settings *s);

/* The numeric keys of [fit] (position_sigma, heading_sigma_deg, starts,
 * stages, max_iterations, seed, fd_step) onto swim_fit_settings; free,
 * bound and experiment are read by io/. */
extern const swim_key_table swim_fit_keys;
swim_status swim_fit_settings_validate(const swim_fit_settings *s, const char **bad_key,
                                       char *why, size_t why_size);

/* Progress: the start and stage being solved, its iteration and cost (chi-square). */
typedef void (*swim_fit_progress)(void *user, int start, int starts, int stage, int stages,
                                  int iteration, double chi2);

typedef struct {
    double value[SWIM_FIT_MAX_FREE];    /* user units */
    double initial[SWIM_FIT_MAX_FREE];
    double stderr_[SWIM_FIT_MAX_FREE];  /* NAN when not determined */
    double correlation[SWIM_FIT_MAX_FREE][SWIM_FIT_MAX_FREE];
    double singular_ratio;      /* smallest / largest singular value of the scaled Jacobian */
    double chi2, chi2_reduced;
    long n_obs;                 /* present cells: x, y, theta */
    double rms_position_m, rms_heading_deg; /* over every experiment; NAN without data */
    double *exp_rms_position_m, *exp_rms_heading_deg; /* per experiment (allocated) */
    long evaluations;           /* residual vectors computed */
    long simulations;           /* experiment runs, the Jacobian's included */
    long failed_simulations;    /* trial points the model could not swim (counted as a bad step) */
    int iterations;
    int converged;
    int best_start;
    char warning[SWIM_FIT_MAX_WARNINGS][512];
    int n_warnings;
    swim_robot robot;           /* the start robot with the estimates in */
} swim_fit_result;

void swim_fit_result_free(swim_fit_result *r);

/* Fits the free keys of robot (the start values; the others stay fixed)
 * to the experiments. SWIM_ERR_INVALID when a start value is not strictly
 * inside its bound or there are no more observations than free keys
 * (msg says which); SWIM_ERR_NOMEM; SWIM_ERR_MODEL when the model cannot
 * swim the start robot. */
swim_status swim_fit_run(const swim_robot *robot, double amplitude, const swim_fit_settings *set,
                         const swim_fit_experiment *exp, int n_exp,
                         swim_fit_progress progress, void *user, swim_fit_result *res,
                         char *msg, size_t msg_size);

/* The model's samples at the track's instants for a robot (out: exp->track.n). */
swim_status swim_fit_predict(const swim_robot *robot, double amplitude,
                             const swim_sim_settings *sim, const swim_fit_experiment *exp,
                             swim_sample *out);

#endif
