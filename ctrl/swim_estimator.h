/* Online estimation of how the water and the robot differ from the map
 * (offset-free control).
 *
 * The map knows a robot in still water. Every cycle the belief (swim_belief) compares
 * what was measured of the cycle just swum (its cycle-mean heading, the
 * position at its end) with what the map predicted for the gait swum, and
 * an extended Kalman filter estimates six slowly varying parameters:
 *
 *   current_x, current_y   the water current, m/s
 *   turn_scale, turn_offset the plant's change of cycle-mean heading per
 *                          cycle: turn_scale * the map's + turn_offset (rad)
 *   speed_scale            the plant's displacement in the water: speed_scale
 *                          * the map's
 *   heading_bias           the heading sensor's bias, rad
 *
 * with the measurement model (per cycle k, gait swum u_k, period T_k)
 *
 *   psi_k - psi_(k-1) = turn_scale * delta_k + turn_offset
 *   p_k - p_(k-1)     = speed_scale * R(psi_k - heading_bias) [f_k, l_k] + T_k c
 *
 * where delta_k is the map's change of cycle-mean heading (with its
 * transient table), (f_k, l_k) its displacement along and across the
 * cycle-mean heading, and c the current. A uniform current adds exactly
 * c T_k: in the frame moving with the water the model is the still-water
 * one. The parameters are random walks whose variance grows by their prior
 * variance over memory_cycles a cycle, so old cycles are forgotten.
 * Measurement noise: the heading sensor (twice, as an increment), and on
 * positions a floor plus a term proportional to the change of gait,
 * because the map does not model the body's velocity transient after a
 * change (docs/simulation.md, "Transients"). Innovations beyond 4 sigma are
 * down-weighted (Huber), so a stray cycle cannot throw the estimate off.
 *
 * A current that changes (a pump switched, a jet entered) is a run of
 * innovations too large for the random walk, all the same way: their sum
 * over the last cycles (a generalised likelihood ratio) detects it; the
 * filter goes back to the cycle before it began, opens the current's
 * uncertainty to its prior and takes those cycles again, so that they
 * teach the water and not the robot's scales, while a steady current
 * keeps its long memory. A cycle whose pose the tracker lost updates the
 * heading parameters only, and the next one seen, whose displacement is
 * from where the lost ones were predicted to end, carries their error.
 *
 * Heading bias and a current across the heading look alike on a straight
 * line at one gait; turns and gait changes tell them apart, and until
 * they do the filter shares the difference according to the priors (which
 * predicts the straight line right either way). */
#ifndef SWIM_ESTIMATOR_H
#define SWIM_ESTIMATOR_H

#include "swim_keys.h"
#include "swim_section.h"
#include "swim_map.h"
#include "swim_rest_cycle.h"

typedef struct {
    int enabled;
    double heading_sigma;           /* rad, of one measured cycle-mean heading */
    double position_sigma;          /* m, of a predicted displacement */
    double transient_sigma;         /* m of displacement error per rad/s of gait change */
    double current_sigma;           /* m/s: prior uncertainty (the estimate starts at 0) */
    double gradient_sigma;          /* 1/s: the current's gradient's (0: uniform water) */
    double turn_scale_sigma, turn_offset_sigma, speed_scale_sigma, heading_bias_sigma;
    double memory_cycles;           /* the random walks' time scale */
    double current_memory_cycles;   /* the current's own, when > 0 (water that gusts
                                     * or turns in time: about 30) */
    /* the change detector: the last cycles' position innovations summed,
     * against their covariances summed (a chi-square of 2 degrees of
     * freedom); beyond the threshold the current's uncertainty is opened
     * to its prior again from the cycle where the change began */
    int change_detect;
    double change_threshold;
    /* the tracker's and the heading sensor's noise taken as the
     * innovations show it when over twice what the two sigmas say */
    int tune_noise;
    /* the oracle, in simulation only: the estimate is the plant's truth
     * each cycle (its current, its sensor's bias, scales 1: the map is
     * identified for the plant's robot), the gap to perfect knowledge */
    int truth;
    /* in simulation only: told when the plant's current steps, the filter
     * opens the current's uncertainty at that cycle, as a detector that
     * never waits would (what a change detector could at best gain) */
    int told_changes;
} swim_estimator_settings;

void swim_estimator_settings_default(swim_estimator_settings *s);
/* [estimator]: enabled, heading_sigma_deg, position_sigma, transient_sigma,
 * current_sigma, turn_scale_sigma, turn_offset_sigma_deg, speed_scale_sigma,
 * heading_bias_sigma_deg, memory_cycles, current_memory_cycles, change_detect,
 * change_threshold. */
extern const swim_key_table swim_estimator_keys;
/* Its section part, [estimator] (a kind's settings part). */
extern const swim_section_part swim_estimator_part;
swim_status swim_estimator_settings_validate(const swim_estimator_settings *s,
                                             const char **bad_key, char *why, size_t why_size);

/* cycles the change detector looks back */
enum { SWIM_EST_WINDOW = 4 };

/* The parameters (SWIM_EST_NP of them); the current's gradient (1/s:
 * dux/dx, dux/dy, duy/dx, duy/dy) makes the current at the robot follow it
 * where the water varies in space (a shear, a vortex), as water and not as
 * the robot's scales. Then the state's last four: the tracker's error on
 * the last pose seen and on this one (m), which a displacement holds as
 * their difference, so that a pose's error counted in one displacement
 * is taken back in the next and not learnt as water. */
enum { SWIM_EST_CX = 0, SWIM_EST_CY, SWIM_EST_TURN_SCALE, SWIM_EST_TURN_OFFSET,
       SWIM_EST_SPEED_SCALE, SWIM_EST_HEADING_BIAS, SWIM_EST_GXX, SWIM_EST_GXY, SWIM_EST_GYX,
       SWIM_EST_GYY, SWIM_EST_NP, SWIM_EST_LAST_X = SWIM_EST_NP, SWIM_EST_LAST_Y,
       SWIM_EST_POSE_X, SWIM_EST_POSE_Y, SWIM_EST_N };

typedef struct {
    double current_x, current_y;    /* m/s */
    double turn_scale, turn_offset; /* -, rad per cycle */
    double speed_scale;
    double heading_bias;            /* rad */
    double gradient[4];             /* 1/s: dux/dx, dux/dy, duy/dx, duy/dy */
    double sigma[SWIM_EST_N];       /* their standard deviations */
    long updates;                   /* cycles that informed it */
    long changes;                   /* changes of the current the detector saw */
    long shared;                    /* a fleet's measures of the current it took */
    double displacement_sigma;      /* m: a displacement's noise as the filter measured it
                                     * (NAN until 10 cycles tell) */
    double heading_noise;           /* rad: a measured heading's noise, likewise */
    double rest_noise;              /* m: the tracker's noise on a position measured at rest
                                     * (NAN: not told) */
} swim_estimate;

/* The map taken as it is: no current, scales 1, offsets 0. */
void swim_estimate_neutral(swim_estimate *e);

/* What the map predicted of one cycle, and what was measured of it. */
typedef struct {
    double increment;       /* the map's change of cycle-mean heading from the cycle before */
    double forward, lateral;/* the map's displacement in the frame of the cycle-mean heading */
    double period;          /* s */
    double gait_change;     /* rad/s: |gait - gait of the cycle before| */
} swim_est_prediction;

typedef struct {
    double heading_change;  /* measured cycle-mean heading minus the one before, wrapped */
    double heading;         /* measured cycle-mean heading */
    double dx, dy;          /* measured displacement over the cycle */
    int has_position;       /* 0: the tracker lost the pose (dx, dy say nothing) */
} swim_est_measurement;

/* The filter alone: its state and the last estimate. */
typedef struct {
    swim_estimator_settings set;
    double x[SWIM_EST_N];
    double P[SWIM_EST_N][SWIM_EST_N];
    long updates;
    /* the measurements' noise, measured: the innovations' autocovariance
     * at lags 1 and 2 (covariance matching). A white noise n of the
     * tracker or the heading sensor gives r_k = n_k - n_(k-1): lag 1
     * -sigma_n^2, lag 2 none; an error of the map that alternates from
     * cycle to cycle gives lag 1 -a^2 and lag 2 +a^2; one that persists
     * (a current's step) positive ones: so -(lag 1 + lag 2) is the
     * white part */
    double last_r[2][3];            /* the last two innovations: heading (rad), x, y (m) */
    int have_last_r;                /* of them, in a row: 0 .. 2 */
    double lag1[2], lag2[2];        /* heading (rad^2), position (m^2, per axis): averaged */
    long diffs;                     /* lag-2 products taken */
    /* the change detector's window, newest first: each of the last cycles
     * as the filter took it, so that a change found can be taken back to
     * where it began */
    struct swim_est_past {
        double x[SWIM_EST_N], P[SWIM_EST_N][SWIM_EST_N]; /* before the cycle */
        double unseen_H[2][SWIM_EST_N], unseen_var;
        swim_est_prediction p;
        swim_est_measurement m;
        double r[2], S[3];  /* its position innovation (m) and covariance (xx, xy, yy) */
    } window[SWIM_EST_WINDOW];
    int window_n;
    /* the cycles whose pose the tracker lost since the last one seen: the
     * next displacement measured is from where they were predicted to
     * end, so it holds their error too (their rows of the Jacobian, m per
     * parameter, and their model's variance, m^2) */
    double unseen_H[2][SWIM_EST_N], unseen_var;
    int poses_seen;                 /* 1 once a displacement was taken */
    int noise_taken;                /* 1 once the innovations' measured noise was */
    double rest_noise;              /* m: the tracker's noise measured at rest (0: not told) */
    long changes;                   /* changes it detected */
    long shared;                    /* others' measures of the current it took */
    int current_only;               /* cycles left in which only the current is learnt */
} swim_estimator;

void swim_estimator_init(swim_estimator *e, const swim_estimator_settings *s);
/* A displacement's noise as the filter measured it (m; NAN until 10
 * cycles tell), and a measured heading's (rad): the white part of the
 * innovations (what a tracker or a sensor noisier than the scenario says
 * adds, and not a map's error that alternates or persists). */
double swim_estimator_displacement_sigma(const swim_estimator *e);
double swim_estimator_heading_noise(const swim_estimator *e);
void swim_estimator_get(const swim_estimator *e, swim_estimate *out);

/* What the filter predicts of a cycle's displacement with its estimates. */
void swim_estimator_predict_displacement(const swim_estimator *e, const swim_est_prediction *p,
                                         double heading, double *dx, double *dy);

void swim_estimator_update(swim_estimator *e, const swim_est_prediction *p,
                           const swim_est_measurement *m);
/* Another's measure of the current (m/s, standard deviation per axis):
 * taken, its correlations with the rest dropped, when the filter's own
 * standard deviation is over twice sigma; 1 when taken. */
int swim_estimator_share_current(swim_estimator *e, double current_x, double current_y,
                                 double sigma);
/* The current changed (told, not detected): its uncertainty back to the
 * prior and, for a few cycles, only the water learnt. */
void swim_estimator_current_changed(swim_estimator *e);
/* The tracker's noise on a position (m) as measured with the robot at
 * rest before the run: with tune_noise, a displacement's (sqrt 2 times
 * it) is taken from the first cycle on when over twice position_sigma,
 * as the innovations' measure is after ten cycles. */
void swim_estimator_tracker_noise(swim_estimator *e, double sigma);
/* A displacement's noise the filter uses now (m, before the change of
 * gait's part): position_sigma, or the tracker's as measured. */
double swim_estimator_position_sigma(const swim_estimator *e);
/* The robot moved by (dx, dy) m: the current at it is now the one there,
 * as the gradient says (the update does it for the displacement it takes). */
void swim_estimator_moved(swim_estimator *e, double dx, double dy);

/* A measurement z (a heading, rad, then a displacement, m) whose model
 * the caller evaluates: h(x) and its Jacobian H at the parameters x. An
 * iterated EKF: each of the iterations linearises at the estimate so
 * far, for a model far from linear in x (the first cycles from rest:
 * swim_rest_cycle.h). R is the measurement's noise covariance (a row that
 * says nothing: a large variance); the parameters held (1 in held, or
 * NULL for none) are not learnt, their uncertainty only counted (a
 * Schmidt "consider" filter); a failure of the model leaves the filter as
 * it was. */
typedef swim_status (*swim_est_model)(void *ctx, const double *x, double h[3],
                                      double H[3][SWIM_EST_N]);
swim_status swim_estimator_update_iterated(swim_estimator *e, const double z[3],
                                           const double R[3][3], const int *held,
                                           swim_est_model model, void *ctx, int iterations);

/* ---- the belief: the map's view of the robot, corrected every cycle ---- */

/* What a controller on the map knows at a cycle start (in the frame of the
 * measured heading): the map's start state, the estimates, and what the
 * estimator needs of the cycle before. */
typedef struct {
    const swim_map *map;
    swim_estimator filter;
    swim_estimate est;      /* the estimate in use (neutral when disabled) */
    swim_map_start start;   /* estimate at the next cycle start */
    double prev1, prev2;    /* the gait of the cycle being swum */
    double gait_change;     /* its distance from the gait before, rad/s */
    int cycles;             /* cycles observed since the reset */
    double base;            /* the map's dtheta - offset of the last cycle observed */
    double heading, x, y;   /* the last measured mean heading and position */
    int knows;              /* truth below is the plant's, for the next observe */
    int told;               /* the plant's current stepped: the next observe opens it */
    double told_x, told_y;  /* m/s: the true current last told (NAN: none yet) */
    int from_rest;          /* cycles from rest measured through the full model */
    double rest_heading;    /* the heading at rest */
    double rest1[SWIM_REST_CYCLES], rest2[SWIM_REST_CYCLES]; /* the gaits of the first cycles */
    swim_estimate truth;
} swim_belief;

void swim_belief_init(swim_belief *t, const swim_map *map, const swim_estimator_settings *s);
/* At rest at a pose, before the first cycle (estimates back to neutral). */
void swim_belief_reset(swim_belief *t, double x, double y, double heading);
/* The gait about to be swum from the current start. */
void swim_belief_swim(swim_belief *t, double omega1, double omega2);
/* What was measured of it: updates the estimate (from the second cycle on)
 * and the next start. */
void swim_belief_observe(swim_belief *t, double heading_mean, double x, double y);
/* The same with x, y age s old at the cycle's end: the estimate uses the
 * displacement between two poses of one age, and the next start is the
 * pose brought forward over the last age s of the cycle, as the
 * estimates predict it. */
void swim_belief_observe_aged(swim_belief *t, double heading_mean, double x, double y,
                              double age);
/* The oracle: the plant's truth at the cycle's end (current in m/s, the
 * sensor's bias in rad), which the next observe takes as its estimate. */
void swim_belief_know(swim_belief *t, double current_x, double current_y, double heading_bias);
/* told_changes: the plant's current at the cycle's end; when it differs
 * from the one told before, the next observe opens the current. */
void swim_belief_tell_current(swim_belief *t, double current_x, double current_y);

#endif
