/* Calibration: the robot's parameters from tracked experiments.
 *
 * Weighted nonlinear least squares of the full model's trajectory, sampled
 * at the track's own instants (dense output), against the track: GSL's
 * trust-region Levenberg-Marquardt (gsl_multifit_nlinear) on parameters
 * mapped into their bounds by a logistic, with central finite differences
 * for the Jacobian (docs/calibration.md). Local minima: several starts,
 * each by continuation over the tracks' length. At the optimum: standard
 * errors from the Jacobian, the correlation matrix and a warning naming
 * the keys when the Jacobian is nearly rank-deficient. */
#ifndef SWIM_FIT_H
#define SWIM_FIT_H

#include "swim_gait.h"
#include "swim_params.h"
#include "swim_servo_model.h"
#include "swim_sim.h"

#define SWIM_FIT_MAX_FREE 14
#define SWIM_FIT_MAX_WARNINGS 24

/* One tracked sample (SI, rad); a missing cell has its flag 0. phi: the
 * inner body relative to the outer, where the tracker has both. */
typedef struct {
    double t, x, y, theta, phi;
    unsigned char has_x, has_y, has_theta, has_phi;
} swim_track_point;

typedef struct {
    swim_track_point *point;
    long n;
    long n_phi;                 /* samples with a phi */
} swim_track;

void swim_track_free(swim_track *t);

/* The median of |d theta / dt| over the track's spans of 0.1 s or more,
 * rad/s (NAN without two thetas that far apart): this robot turns and
 * rocks at a few rad/s, so hundreds are a theta in degrees read as rad. */
double swim_track_typical_turn_rate(const swim_track *t);
#define SWIM_TRACK_TURN_RATE_LIMIT 30.0

/* The median speed over the track's spans of a second or more, m/s (NAN
 * for a track shorter than that): a robot of this kind swims centimetres
 * a second, so metres a second are positions in mm or cm read as m. */
double swim_track_typical_speed(const swim_track *t);
#define SWIM_TRACK_SPEED_LIMIT 1.0

/* How far past the gait's end an instant may lie and still be its end: a
 * time printed with 10 digits is that close. */
static inline double swim_track_end_slack(double t_end)
{
    return 1e-9 * (1.0 + t_end);
}

/* One experiment: the gait swum from rest at the pose, in a current, and
 * what the tracker saw. How the model's phi is driven: by the tracker's
 * phi when the track has one, else by the board's recorded pulses through
 * the servo model when there are any, else by the gait's ideal lobes. */
typedef struct {
    const char *name;           /* for reports */
    swim_gait gait;
    swim_pose start;
    double current_x, current_y;
    swim_track track;
    const swim_servo_pulse *pulse;  /* the board's record (NULL: none) */
    long n_pulse;
    double max_width;           /* s: the longest pulse its servo takes */
    double duration;            /* s: the record's length (0: the gait's) */
    const long *inexact;        /* cycles (1-based) the record does not replay exactly */
    long n_inexact;
    long switched;              /* cycles begun with the gait before theirs */
    double latency;             /* s: the tracker's, as the record says (NAN: unknown) */
} swim_fit_experiment;

/* How long the experiment lasts: its record's, or its gait's. */
static inline double swim_fit_experiment_duration(const swim_fit_experiment *x)
{
    return x->duration > 0 ? x->duration : swim_gait_duration(&x->gait);
}

/* What the fit may free beside the robot's keys ([fit] free names them):
 * the servo's rate limit ([servo] max_rate, the servo model's), a phi
 * marker's misalignment (phi_offset, rad, added to a tracked phi) and the
 * water's current (current_x, current_y: every experiment's, in place of
 * the ones they declare). */
typedef struct {
    double max_rate, phi_offset, current_x, current_y;
} swim_fit_extras;
extern const swim_key_table swim_fit_extra_keys;

typedef struct {
    int n_free;
    /* a robot key, an extra (swim_fit_extra_keys), or NULL for a tracker's
     * time offset: the pose stamped t was taken at gait time t + offset (a
     * clock behind the servo's: > 0) */
    const swim_key *key[SWIM_FIT_MAX_FREE];
    int offset_of[SWIM_FIT_MAX_FREE];           /* a time offset's (or start's) experiment;
                                                 * -1: every one */
    int kind[SWIM_FIT_MAX_FREE];                /* a key-less one's SWIM_FIT_PARAM_* */
    char offset_name[SWIM_FIT_MAX_FREE][24];    /* time_offset, time_offset_2, ... */
    double time_offset;         /* s: every experiment's offset, or the free ones' start */
    double lo[SWIM_FIT_MAX_FREE], hi[SWIM_FIT_MAX_FREE]; /* user units */
    double position_sigma;      /* m */
    double heading_sigma;       /* rad */
    int starts;                 /* the given start and starts - 1 others */
    int stages;                 /* continuation: 1/stages, 2/stages, ... of each track */
    int max_iterations;         /* per stage */
    double fd_step;             /* finite-difference step, in the logistic coordinate */
    long seed;                  /* of the other starts */
    swim_sim_settings sim;      /* integrator (current and samples come from the experiments) */
    swim_fit_extras extras;     /* their start (or fixed) values: max_rate the servo's */
} swim_fit_settings;

/* 1 when free key j is one of swim_fit_extra_keys. */
int swim_fit_is_extra(const swim_fit_settings *s, int j);
/* 1 when the water's current is free (current_x or current_y). */
int swim_fit_frees_current(const swim_fit_settings *s);
/* Free key j's start value: the robot's, an extra's or the time offset's. */
double swim_fit_start_value(const swim_fit_settings *s, const swim_robot *robot, int j);

void swim_fit_settings_default(swim_fit_settings *s);

/* What a key-less free key is: a tracker's clock, or a correction to an
 * experiment's start pose (x, y in m; heading in deg), which poses at rest
 * before t = 0 and the swim itself determine. */
enum { SWIM_FIT_PARAM_TIME = 0, SWIM_FIT_PARAM_START_X, SWIM_FIT_PARAM_START_Y,
       SWIM_FIT_PARAM_START_HEADING };
/* a start correction's bound: +-5 cm, +-5 deg */
#define SWIM_FIT_START_BOUND_M 0.05
#define SWIM_FIT_START_BOUND_DEG 5.0

/* Makes free key j the start correction `kind` of experiment e, named
 * start_x_<e + 1>, start_y_..., start_heading_..., within its bound. */
void swim_fit_set_start(swim_fit_settings *s, int j, int e, int kind);

/* 1 when free key j acts on experiment e: a robot key or extra, or a
 * key-less one of every experiment or of e. */
static inline int swim_fit_acts_on(const swim_fit_settings *s, int j, int e)
{
    return s->key[j] || s->offset_of[j] < 0 || s->offset_of[j] == e;
}

/* Experiment e's start with the free keys at values (user units). */
swim_pose swim_fit_start_with(const swim_fit_settings *s, const double *values,
                              const swim_pose *given, int e);

/* Free key j's name: the robot key's, or its time offset's. */
static inline const char *swim_fit_name(const swim_fit_settings *s, int j)
{
    return s->key[j] ? s->key[j]->key : s->offset_name[j];
}

/* Makes free key j a time offset of experiment e (-1: of every one),
 * named time_offset or time_offset_<e + 1>, within (lo, hi) s. */
void swim_fit_set_offset(swim_fit_settings *s, int j, int e, double lo, double hi);

/* 1 when free key j is a time offset that experiment e's clock takes. */
static inline int swim_fit_offset_of(const swim_fit_settings *s, int j, int e)
{
    return !s->key[j] && s->kind[j] == SWIM_FIT_PARAM_TIME &&
           (s->offset_of[j] < 0 || s->offset_of[j] == e);
}

/* Experiment e's time offset with the free keys at values (user units):
 * the free offset it takes, or the fixed one. */
static inline double swim_fit_offset_with(const swim_fit_settings *s, const double *values,
                                          int e)
{
    double d = s->time_offset;
    for (int j = 0; j < s->n_free; j++)
        if (swim_fit_offset_of(s, j, e))
            d = values[j];
    return d;
}

/* The numeric keys of [fit] (position_sigma, heading_sigma_deg, starts,
 * stages, max_iterations, seed, fd_step) onto swim_fit_settings; free,
 * bound and experiment are read by io/. */
extern const swim_key_table swim_fit_keys;
swim_status swim_fit_settings_validate(const swim_fit_settings *s, const char **bad_key,
                                       char *why, size_t why_size);

/* SWIM_ERR_NONFINITE (msg says which) for sigmas below what a tracker
 * resolves: weights that overflow the chi-square. */
swim_status swim_fit_check_sigmas(const swim_fit_settings *s, char *msg, size_t msg_size);

/* Progress: the start and stage being solved, its iteration and cost (chi-square). */
typedef void (*swim_fit_progress)(void *user, int start, int starts, int stage, int stages,
                                  int iteration, double chi2);

/* How a key's covariance was found: estimated with the others, or held
 * where the fit left it (a key at its bound, a key the data do not see):
 * held keys have no stderr or correlation and do not enter the others'. */
enum { SWIM_FIT_ESTIMATED, SWIM_FIT_AT_BOUND, SWIM_FIT_UNSEEN };

/* One experiment's position or heading residuals at the optimum. */
typedef struct {
    long n;                     /* values */
    double chi2;                /* their share of the chi-square */
    double lag1;                /* lag-1 autocorrelation, NAN for fewer than 20 pairs */
} swim_fit_channel;

typedef struct {
    double value[SWIM_FIT_MAX_FREE];    /* user units */
    double initial[SWIM_FIT_MAX_FREE];
    double stderr_[SWIM_FIT_MAX_FREE];  /* NAN when not determined; scaled by the misfit,
                                         * sqrt(chi2_reduced), as nlinfit and curve_fit do */
    double stderr_unscaled[SWIM_FIT_MAX_FREE]; /* the same from the sigmas alone */
    int misfit;                         /* the model does not explain the data (p < 0.001) */
    double correlation[SWIM_FIT_MAX_FREE][SWIM_FIT_MAX_FREE];
    int held[SWIM_FIT_MAX_FREE];        /* SWIM_FIT_ESTIMATED, _AT_BOUND, _UNSEEN */
    /* J^T J in user units of the estimated keys (0 in a held key's row and
     * column): the information the data hold, before the chi-square scale */
    double information[SWIM_FIT_MAX_FREE][SWIM_FIT_MAX_FREE];
    double singular_ratio;      /* smallest / largest singular value of the scaled Jacobian */
    double chi2, chi2_reduced;
    long dof;                   /* values less estimated keys */
    double p_value;             /* P(chi-square >= chi2) for dof degrees of freedom */
    long n_obs;                 /* present cells: x, y, theta */
    double rms_position_m, rms_heading_deg; /* over every experiment; NAN without data */
    double *exp_rms_position_m, *exp_rms_heading_deg; /* per experiment (allocated) */
    swim_fit_channel *exp_position, *exp_heading;      /* per experiment (allocated) */
    long evaluations;           /* residual vectors computed */
    long simulations;           /* experiment runs, the Jacobian's included */
    long failed_simulations;    /* trial points the model could not swim (counted as a bad step) */
    int iterations;
    int converged;
    int best_start;
    char warning[SWIM_FIT_MAX_WARNINGS][512];
    int n_warnings;
    long n_inexact;                     /* cycles the records do not replay exactly */
    swim_robot robot;           /* the start robot with the estimates in */
} swim_fit_result;

void swim_fit_result_free(swim_fit_result *r);

/* Fits the free keys of robot (the start values; the others stay fixed)
 * to the experiments. SWIM_ERR_INVALID when a start value is not strictly
 * inside its bound or there are no more observations than free keys
 * (msg says which) or the model cannot swim the start robot; SWIM_ERR_NOMEM;
 * SWIM_ERR_NONFINITE when the fit did not happen (sigmas below what a
 * tracker resolves, a chi-square that is not finite, no start accepted:
 * msg says which). */
swim_status swim_fit_run(const swim_robot *robot, double amplitude, const swim_fit_settings *set,
                         const swim_fit_experiment *exp, int n_exp,
                         swim_fit_progress progress, void *user, swim_fit_result *res,
                         char *msg, size_t msg_size);

/* A candidate experiment of swim fit --suggest: a gait swum from rest at
 * the origin in still water, tracked as the data were. */
typedef struct {
    double omega1, omega2;      /* rad/s */
    int cycles;
    double duration_s;
    double det_ratio;           /* det of the covariance with it over without it */
    double stderr_shrink;       /* det_ratio^(1 / (2 keys)): the errors' geometric mean shrink */
    double stderr_[SWIM_FIT_MAX_FREE]; /* each key's stderr with it (NAN: held) */
} swim_fit_candidate;

/* How many candidates swim_fit_suggest writes at most. */
int swim_fit_suggest_count(void);

/* Ranks the menu of candidates (three gait frequencies of the servo's
 * range on each half-cycle, so symmetric and turning gaits both ways, at
 * 6, 12 and 24 cycles) by det_ratio, smallest (most shrinking) first, for
 * the fit r of the experiments; out holds swim_fit_suggest_count().
 * SWIM_ERR_INVALID (msg says why) when the fit estimated no key or its
 * information is singular. */
swim_status swim_fit_suggest(const swim_robot *fitted, const swim_servo *servo,
                             const swim_fit_settings *set, const swim_fit_experiment *exp,
                             int n_exp, const swim_fit_result *r, swim_fit_candidate *out,
                             int *n_out, char *msg, size_t msg_size);

/* The model's samples at the track's instants for a robot, the track
 * stamped offset s from the gait's clock (out: exp->track.n). */
swim_status swim_fit_predict(const swim_robot *robot, double amplitude,
                             const swim_sim_settings *sim, const swim_fit_experiment *exp,
                             double offset, swim_sample *out);
/* The same with the extras (the servo's rate, phi's offset, a current). */
swim_status swim_fit_predict_with(const swim_robot *robot, double amplitude,
                                  const swim_sim_settings *sim, const swim_fit_extras *ex,
                                  const swim_fit_experiment *exp, const swim_pose *start,
                                  double offset, swim_sample *out);
/* The extras at the result: the settings' with the fitted ones in. */
void swim_fit_result_extras(const swim_fit_settings *s, const swim_fit_result *r,
                            swim_fit_extras *out);

/* Experiment e's time offset in a result (the fixed one when none is free). */
static inline double swim_fit_result_offset(const swim_fit_settings *s, const swim_fit_result *r,
                                            int e)
{
    return swim_fit_offset_with(s, r->value, e);
}

#endif
