/* The closed loop against the full model, one gait cycle at a time:
 *
 *   reference <- the course, at the measured position
 *   gait      <- the controller, from the measured cycle-mean heading
 *   plant     <- one cycle of the full model with that gait
 *   measure   <- the cycle's mean heading (+ bias + Gaussian noise) and
 *                the position at its end
 *
 * The course is a callback (the planner lives elsewhere); the plant may
 * differ from the robot the map was made from. Heading error is the
 * wrapped difference between the reference and the TRUE cycle-mean
 * heading of the cycle swum. */
#ifndef SWIM_LOOP_H
#define SWIM_LOOP_H

#include "swim_mpc.h"
#include "swim_pid.h"

typedef enum {
    SWIM_CTRL_OPEN = 0,     /* the scenario's gait (or the cruise gait), no feedback */
    SWIM_CTRL_PID,
    SWIM_CTRL_MPC,
    SWIM_CTRL_TABLE,        /* the exported firmware table */
} swim_ctrl_kind;

int swim_ctrl_kind_parse(const char *name, swim_ctrl_kind *k);
const char *swim_ctrl_kind_name(swim_ctrl_kind k);

/* A controller decided by some other code (the firmware table): gets the
 * wrapped heading error of the measured cycle, returns the gait. */
typedef struct {
    void *user;
    void (*decide)(void *user, double heading_error, double *omega1, double *omega2);
} swim_ctrl_external;

typedef struct {
    /* At the start of a cycle at (x, y), after a cycle whose measured mean
     * heading was `heading` (NAN before the first): 1 when the course is
     * finished; otherwise the reference heading, the line for cross-track
     * errors and the index of the waypoint (or step) aimed at. */
    int (*next)(void *user, double x, double y, double heading, double *heading_ref,
                swim_mpc_line *leg, int *target);
    void *user;
} swim_course;

typedef struct {
    int k;
    double t;               /* s, at the cycle's end */
    double x, y;            /* m, at the cycle's end */
    double heading_meas, heading_ref, heading_err, heading_true;
    double cross;           /* cross-track error at the end, m */
    double omega1, omega2;
    int target;             /* waypoint index aimed at */
    double solve_us;
    const char *status;     /* ok, fallback, open, pid, table, hold */
} swim_loop_cycle;

typedef struct {
    swim_ctrl_kind kind;
    const swim_map *map;            /* pid, mpc (and the fallback) */
    const swim_turn_table *table;
    swim_mpc_settings mpc;
    swim_pid_gains pid;
    const swim_gait *open_gait;     /* open: the schedule; NULL: cruise */
    swim_ctrl_external external;    /* table */

    swim_robot plant;
    double amplitude;
    swim_sim_settings sim;          /* tolerances, samples, current */
    swim_pose start;
    double heading_noise, heading_bias;
    unsigned long seed;
    double max_time;
    int hold_cycles;                /* cycles swum on after the course is done */

    swim_observer observer;         /* trajectory samples (may be empty) */
    void (*on_cycle)(void *user, const swim_loop_cycle *c);
    void *user;
} swim_loop_settings;

typedef struct {
    int cycles, completed;
    double time;
    long fallbacks;
    double heading_rms, heading_max, heading_rms_settled; /* rad; settled: from cycle 5 */
    double cross_rms;
    double solve_us_median, solve_us_max;
    swim_status status;             /* SWIM_OK, or why the plant failed */
} swim_loop_result;

swim_status swim_loop_run(const swim_loop_settings *s, const swim_course *course,
                          swim_loop_result *out);

#endif
