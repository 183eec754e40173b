/* The closed loop against the full model, one gait cycle at a time:
 *
 *   reference <- the course, at the measured position
 *   gait      <- the controller (swim_controller), from what it observed
 *   plant     <- one cycle of the full model with that gait
 *   measure   <- the cycle's mean heading (+ bias + Gaussian noise) and
 *                the position at its end, given to the controller
 *
 * The course is a callback (the planner lives elsewhere); the plant may
 * differ from the robot the map was made from. Heading error is the
 * wrapped difference between the reference and the TRUE cycle-mean
 * heading of the cycle swum. */
#ifndef SWIM_LOOP_H
#define SWIM_LOOP_H

#include "swim_controller.h"
#include "swim_rng.h"

/* [run] and the sensor of [disturbance]. */
typedef struct {
    double max_time;                /* s */
    int hold_cycles;                /* cycles swum on after the course is done */
    double progress_window;         /* s without progress towards the waypoint aimed at
                                     * before the run stops (0: never) */
    double progress_min;            /* m: what counts as progress */
    double heading_noise, heading_bias; /* rad */
    long seed;                      /* of the noise */
} swim_loop_settings;

void swim_loop_settings_default(swim_loop_settings *s);
/* [run]: max_time, hold_cycles, progress_window, progress_min;
 * [disturbance]: heading_noise_deg, heading_bias_deg, seed. */
extern const swim_key_table swim_run_keys;
extern const swim_key_table swim_sensor_keys;
swim_status swim_loop_settings_validate(const swim_loop_settings *s, const char **bad_key,
                                        char *why, size_t why_size);

typedef struct {
    /* At the start of a cycle at (x, y), after a cycle whose measured mean
     * heading was `heading` (NAN before the first): 1 when the course is
     * finished; otherwise the goal of the cycle and the index of the
     * waypoint (or step) aimed at. */
    int (*next)(void *user, double x, double y, double heading, swim_goal *goal, int *target);
    void *user;
    /* Optional: what next would answer now, without moving the course on
     * (no leg passed, no integral added): for a loop that streams the
     * reference between cycle boundaries it does not see. */
    int (*peek)(const void *user, double x, double y, double heading, swim_goal *goal,
                int *target);
} swim_course;

/* How a run ended. */
typedef enum {
    SWIM_STOP_COMPLETED = 0,
    SWIM_STOP_MAX_TIME,             /* [run] max_time */
    SWIM_STOP_NO_PROGRESS,          /* no progress towards the waypoint for progress_window */
    SWIM_STOP_FAILED,               /* the model failed */
} swim_stop_reason;

/* The reasons by name, in the enum's order. */
extern const swim_names swim_stop_reasons;
const char *swim_stop_reason_name(swim_stop_reason r);

typedef struct {
    int k;
    double t;               /* s, at the cycle's end */
    double x, y;            /* m, at the cycle's end */
    double heading_meas, heading_ref, heading_err, heading_true;
    double cross;           /* cross-track error at the end, m */
    double omega1, omega2;
    int target;             /* waypoint index aimed at */
    double solve_us;
    const char *status;     /* the controller's, or hold */
    int estimating;         /* the controller estimates: estimate holds it */
    swim_estimate estimate; /* after this cycle */
} swim_loop_cycle;

/* Everything about a run but the controller and the course. */
typedef struct {
    swim_robot plant;
    double amplitude;
    swim_sim_settings sim;          /* tolerances, samples, current */
    swim_pose start;
    swim_loop_settings set;
    swim_observer observer;         /* trajectory samples (may be empty) */
    int (*on_cycle)(void *user, const swim_loop_cycle *c); /* nonzero: stop (SWIM_ERR_STOPPED) */
    void *user;
} swim_loop_config;

typedef struct {
    int cycles, completed;
    swim_stop_reason stop;
    double time;
    long fallbacks;
    swim_ctrl_stats stats;          /* the controller's, at the end */
    double heading_rms, heading_max, heading_rms_settled; /* rad; settled: from cycle 5 */
    double cross_rms;
    double solve_us_median, solve_us_max;
    swim_status status;             /* SWIM_OK, or why the plant failed */
    int target;                     /* the waypoint (or step) aimed at when it stopped */
    double distance;                /* how far from it, m (NAN: no waypoint) */
    double stalled_s;               /* for no_progress: the time without progress */
} swim_loop_result;

/* Resets the controller to the start pose and swims the course. */
swim_status swim_loop_run(const swim_loop_config *cfg, swim_controller *ctrl,
                          const swim_course *course, swim_loop_result *out);

/* ---- what any closed loop sums up (the cycle loop, the board in the loop) */

typedef struct {
    double sum_h, sum_h_settled, sum_c;
    int settled;
    double *solve;
    int n_solve, cap;
} swim_loop_tally;

swim_status swim_loop_tally_solve(swim_loop_tally *t, double us);
/* A cycle of the course (not of the hold after it) counts in the figures. */
void swim_loop_tally_cycle(swim_loop_tally *t, const swim_loop_cycle *rec, swim_loop_result *out);
/* The RMS figures and solve-time percentiles into out; frees t's memory. */
void swim_loop_tally_finish(swim_loop_tally *t, swim_loop_result *out);

/* Progress towards the waypoint aimed at: the closest it has come, and
 * when it last came progress_min closer. Start with {-1, INFINITY, 0}. */
typedef struct {
    int target;
    double best, since;
} swim_loop_progress;

/* 1 when the run has made no progress for [run] progress_window. */
int swim_loop_stalled(swim_loop_progress *p, const swim_loop_settings *s, const swim_goal *g,
                      int target, double t, swim_loop_result *out);


#endif
