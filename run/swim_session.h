/* One closed loop from a scenario to its outputs: what swim run (the full
 * model or the board in the loop), swim drive (a live robot) and each of a
 * campaign's variants (no outputs, its figures) have in common.
 *
 *   open    the checks a plant asks for before it is touched (a live
 *           robot's fence, outputs and program), the table, the map, its
 *           inverse, the sink, then the runner: the controller and the
 *           plant, made by its row of the plant makers (swim_runner.h)
 *   swim    the outputs opened, the course from the start (a live robot:
 *           where the tracker has it), its time figures, the loop, and at
 *           its end the summary and the plot, every output committed
 *           together or none
 *
 * Nothing here prints: what the run has to say goes through the options'
 * voice, and how it ended comes back as a swim_session_end with one line
 * (swim_session_why), which the command turns into its message and exit
 * code. */
#ifndef SWIM_SESSION_H
#define SWIM_SESSION_H

#include <signal.h>

#include "swim_live_robot.h"
#include "swim_runner.h"
#include "swim_voice.h"

typedef enum {
    SWIM_SESSION_OK,            /* opened: ready to swim; swum: the course completed */
    SWIM_SESSION_INCOMPLETE,    /* swum, not completed (max_time, no_progress, a stop) */
    SWIM_SESSION_FAILED,        /* the model, board or robot failed: the outputs hold what
                                 * was swum */
    SWIM_SESSION_ERROR,         /* nothing was written: out of memory, a write failed, the
                                 * map could not be made */
    SWIM_SESSION_REFUSED        /* bad input or a refusal: nothing moved, nothing written */
} swim_session_end;

/* What a campaign makes once for all its variants: the session borrows
 * them instead of making its own. */
typedef struct {
    const swim_map *map;
    const swim_turn_table *turns;
    const swim_table_values *table;     /* may be NULL (no kind = table) */
} swim_session_parts;

typedef struct {
    const char *cmd;            /* "run", "drive": the plot's title */
    const char *plant;          /* the plant maker's row; NULL: the run kind's ("model",
                                 * "board"); "robot": a live robot */
    const char *dir;            /* the outputs' folder; NULL: none */
    const char *map_path;       /* NULL: the cached map */
    const swim_session_parts *given; /* NULL: made here */
    int dry_run;                /* a live robot: connect only (swim_session_swim refuses) */
    int quiet;                  /* a live robot: no line a cycle, no note on its experiment */
    const volatile sig_atomic_t *interrupted; /* a live robot's stop (may be NULL) */
    swim_voice voice;
    /* a fleet's robot: the course the fleet gives it (NULL: the scenario's
     * waypoints or plan; a scenario with a fleet is refused without one) */
    const swim_course *course;
    /* a caller's own view of every cycle, after the outputs' (may be NULL) */
    int (*on_cycle)(void *user, const swim_loop_cycle *c);
    void *user;
} swim_session_options;

typedef struct swim_session swim_session;

/* The session's parts made and checked; *out is the session (free it with
 * swim_session_free, also after an end other than SWIM_SESSION_OK,
 * when it is not NULL). */
swim_session_end swim_session_open(swim_scenario *sc, const swim_session_options *o,
                                   swim_session **out);

/* The swim and its outputs. */
swim_session_end swim_session_swim(swim_session *s);

/* The same a cycle at a time, for robots swum together: begin lays the
 * course and starts the loop (an end other than SWIM_SESSION_OK: nothing
 * to step, the session is over); step swims one cycle, 0 once the run is
 * over; time is the plant's at the next cycle's start; finish is the rest
 * of swim_session_swim (the outputs). */
swim_session_end swim_session_begin(swim_session *s);
int swim_session_step(swim_session *s);
/* The swim over before its next cycle (swim_loop_halt). */
void swim_session_halt(swim_session *s, swim_stop_reason why);
double swim_session_time(const swim_session *s);
swim_session_end swim_session_finish_swim(swim_session *s);
/* The parts it made or was given, for the next session to borrow (they
 * live as long as this session). */
void swim_session_parts_of(const swim_session *s, swim_session_parts *out);
/* The controller (NULL when the plant decides), for a fleet's sharing. */
swim_controller *swim_session_controller(swim_session *s);

/* The line that says why it ended as it did ("" after a completion). */
const char *swim_session_why(const swim_session *s);
/* The loop's result and the course's figures, once swum. */
typedef struct {
    swim_loop_result loop;
    double nominal_time, lower_bound_time;  /* s */
    int waypoints_reached;
} swim_session_result;
const swim_session_result *swim_session_result_of(const swim_session *s);

/* A live robot's: its plant, what connecting found (NULL for others). */
swim_plant *swim_session_plant(swim_session *s);
const swim_live_found *swim_session_found(const swim_session *s);

void swim_session_free(swim_session *s);

#endif
