/* The closed loop, one gait cycle at a time, on any plant (swim_plant.h):
 *
 *   goal      <- the course, at the measured position
 *   decision  <- the controller (swim_controller), from what it observed;
 *                or, on a plant that decides (the board), the plant's own
 *                program on the course's reference, which the plant may
 *                stream as the robot moves (the course's peek); on a plant
 *                with a lead (a live robot), the gait of the cycle after
 *                the one committed to, which the plant is given with it
 *   plant     <- advances to the next cycle boundary
 *   measure   <- the cycle's mean heading and the position at its end, as
 *                the plant measured them (a simulated plant's sensors are
 *                a plant around it, swim_plant_sensed.h: nothing the loop
 *                does is simulated), given to the controller
 *
 * and every cycle the progress check, the stop reason, the tallies and the
 * row for the outputs. The course is a callback (the planner lives
 * elsewhere). Heading error is the wrapped difference between the
 * reference and the TRUE cycle-mean heading of the cycle swum. */
#ifndef SWIM_LOOP_H
#define SWIM_LOOP_H

#include "swim_controller.h"
#include "swim_plant.h"

/* [run] */
typedef struct {
    double max_time;                /* s */
    int hold_cycles;                /* cycles swum on after the course is done */
    double progress_window;         /* s without progress towards the waypoint aimed at
                                     * before the run stops (0: never) */
    double progress_min;            /* m: what counts as progress */
} swim_loop_settings;

void swim_loop_settings_default(swim_loop_settings *s);
/* [run]: max_time, hold_cycles, progress_window, progress_min, checked by
 * their ranges; the scenario's part of [run]. */
extern const swim_key_table swim_run_keys;
extern const swim_section_part swim_run_part;

typedef struct {
    /* At the start of a cycle at (x, y), after a cycle whose measured mean
     * heading was `heading` (NAN before the first): 1 when the course is
     * finished; otherwise the goal of the cycle and the index of the
     * waypoint (or step) aimed at. */
    int (*next)(void *user, double x, double y, double heading, swim_goal *goal, int *target);
    void *user;
    /* Optional: what next would answer now, without moving the course on
     * (no leg passed, no integral added): for a plant that streams the
     * reference between cycle boundaries the loop does not see. */
    int (*peek)(const void *user, double x, double y, double heading, swim_goal *goal,
                int *target);
    /* Optional: the waypoints the robot has reached at (x, y) passed, and
     * nothing else moved on: a streaming plant's course keeps what the
     * robot did between the cycle boundaries the loop sees. */
    void (*pass)(void *user, double x, double y);
} swim_course;

typedef struct {
    int k;
    int weight;             /* the plant's cycles it stands for (a report lost counts) */
    double t;               /* s, at the cycle's end */
    double x, y;            /* m, at the cycle's end (the truth) */
    double x_meas, y_meas;  /* m: what the tracker gave (NAN: the pose was lost) */
    double current_x, current_y; /* m/s: the true current at the robot (NAN: unknown) */
    double heading_meas, heading_ref, heading_err, heading_true;
    double cross;           /* cross-track error at the end, m */
    double omega1, omega2;
    int target;             /* waypoint index aimed at */
    double solve_us;
    const char *status;     /* the controller's (or the plant's), or hold */
    int estimating;         /* the controller estimates: estimate holds it */
    swim_estimate estimate; /* after this cycle */
} swim_loop_cycle;

/* Everything about a run but the plant, the controller and the course. */
typedef struct {
    swim_pose start;
    swim_loop_settings set;
    int (*on_cycle)(void *user, const swim_loop_cycle *c); /* nonzero: stop (SWIM_ERR_STOPPED) */
    void *user;
} swim_loop_config;

typedef struct {
    int cycles, completed;
    swim_stop_reason stop;
    double time;
    double heading_rms, heading_max, heading_rms_settled; /* rad; settled: from cycle 5 */
    double cross_rms;
    double course_rms, crab_mean;   /* rad: the course over ground, cycle to cycle, from the
                                     * reference; the heading less it (NAN: no course) */
    swim_status status;             /* SWIM_OK, or why the plant failed */
    char failure[300];              /* the plant's account of a failure ("" when none) */
    int target;                     /* the waypoint (or step) aimed at when it stopped */
    double distance;                /* how far from it, m (NAN: no waypoint) */
    double stalled_s;               /* for no_progress: the time without progress */
} swim_loop_result;

/* Starts the plant and (ctrl not NULL) the controller at the start pose
 * and swims the course. ctrl is NULL exactly when the plant decides. */
swim_status swim_loop_run(const swim_loop_config *cfg, swim_plant *plant, swim_controller *ctrl,
                          const swim_course *course, swim_loop_result *out);

/* The same a cycle at a time, for several robots swum together (a fleet):
 * begin starts the plant and the controller (NULL: out of memory); step
 * swims one cycle and returns 0 once the run is over (completed, max_time,
 * no progress, a failure); time is the plant's, at the next cycle's
 * start; end stops the plant, fills *out, frees the run and returns what
 * swim_loop_run would. */
typedef struct swim_loop swim_loop;
swim_loop *swim_loop_begin(const swim_loop_config *cfg, swim_plant *plant, swim_controller *ctrl,
                           const swim_course *course, swim_loop_result *out);
int swim_loop_step(swim_loop *run);
/* The run over before its next cycle, for the reason given (a fleet that
 * stops every robot when one stops); what was swum is kept. */
void swim_loop_halt(swim_loop *run, swim_stop_reason why);
double swim_loop_time(const swim_loop *run);
swim_status swim_loop_end(swim_loop *run);

/* ---- what the loop sums up ---------------------------------------------- */

typedef struct {
    double sum_h, sum_h_settled, sum_c;
    int settled;
    double sum_course, sum_crab, course_w, last_x, last_y;
    int have_last;
} swim_loop_tally;

/* A cycle of the course (not of the hold after it) counts in the figures. */
void swim_loop_tally_cycle(swim_loop_tally *t, const swim_loop_cycle *rec, swim_loop_result *out);
/* The RMS figures into out. */
void swim_loop_tally_finish(const swim_loop_tally *t, swim_loop_result *out);

/* Progress towards the waypoint aimed at: the least it has had to go to
 * reach it (swim_goal_to_go), and when that last fell by progress_min.
 * Start with {-1, INFINITY, 0}. */
typedef struct {
    int target;
    double best, since;
} swim_loop_progress;

/* 1 when the run has made no progress for [run] progress_window. */
int swim_loop_stalled(swim_loop_progress *p, const swim_loop_settings *s, const swim_goal *g,
                      int target, double x, double y, double t, swim_loop_result *out);

#endif
