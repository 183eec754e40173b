/* A session's state, shared by its files: the parts and the swim
 * (swim_session.c), the end with its summary, plot and line
 * (swim_session_end.c). */
#ifndef SWIM_SESSION_STATE_H
#define SWIM_SESSION_STATE_H

#include "swim_course.h"
#include "swim_drive_log.h"
#include "swim_run_sink.h"
#include "swim_session.h"

/* The outputs every closed loop writes, and a board's three more (a live
 * robot's, the board in the loop's): swim fit's experiment. */
enum { SWIM_OUT_TRAJ, SWIM_OUT_CYCLES, SWIM_OUT_SUMMARY, SWIM_OUT_PLOT, SWIM_OUT_TRACK,
       SWIM_OUT_EXPERIMENT, SWIM_OUT_SERVO, SWIM_OUT_MAX };

/* The course: the waypoints, or a plan of primitives, from [initial]. */
typedef struct {
    swim_route route;
    int planned;
    swim_course course;
} swim_session_course;

struct swim_session {
    swim_scenario *sc;
    swim_session_options o;
    const swim_plant_maker *maker;
    int live;                           /* the plant is a live robot */
    int recorded;                       /* it has a board, whose record is an experiment */
    /* the parts, made here or given */
    swim_table_values *own_table;
    swim_map own_map;
    int have_map;
    swim_turn_table own_turns;
    const swim_map *map;
    const swim_turn_table *turns;
    const swim_table_values *table;
    swim_ctrl_config cc;
    swim_run_sink sink;
    int have_sink;
    swim_drive_log log;
    swim_runner run;
    /* the swim */
    swim_outfile out[SWIM_OUT_MAX];
    int n_out;
    swim_session_course course;
    swim_session_result result;
    double wall0;
    int swum;
    swim_loop *loop;                    /* begun, not yet finished */
    swim_loop_config loop_cfg;
    swim_error why;
};

/* The summary and the plot into the open outputs, all committed together
 * (wall_s: the run's wall time); the line that says how it went. */
swim_session_end swim_session_finish(swim_session *s, double wall_s);

#endif
