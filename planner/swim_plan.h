/* Scriptable motion primitives, the other way to give a course:
 *
 *   forward N        hold the current reference heading for N cycles
 *   turn H           turn to the absolute heading H (deg) and settle on it:
 *                    done when the measured cycle-mean heading is within
 *                    `tolerance` of H, or after `timeout` cycles (so it
 *                    cannot hang)
 *   out_and_back N   forward N, turn by 180 deg, forward N (Fig. 7)
 *
 * Each step gives the reference heading for the next cycle and a line
 * along it for the cross-track term: through the robot's position at the
 * step's start for a forward step (a straight line to keep), through its
 * position now for a turn (no line to keep). Geometry only. */
#ifndef SWIM_PLAN_H
#define SWIM_PLAN_H

#include "swim_route.h"

#define SWIM_PLAN_MAX 64

typedef enum { SWIM_STEP_FORWARD = 0, SWIM_STEP_TURN } swim_step_kind;

typedef struct {
    swim_step_kind kind;
    int cycles;             /* forward */
    double heading;         /* turn: absolute (rad); relative when `relative` */
    int relative;
} swim_step;

typedef struct {
    swim_step step[SWIM_PLAN_MAX];
    int n;
    double tolerance;       /* rad, for a turn to be done */
    int timeout;            /* cycles a turn may take */
    /* progress */
    int current, cycles_in_step;
    double reference;
    swim_point line_from;
} swim_plan;

/* The primitives a [plan] step names, each with its argument: a whole
 * number of cycles or a heading in degrees. */
typedef enum { SWIM_PLAN_FORWARD = 0, SWIM_PLAN_TURN, SWIM_PLAN_OUT_AND_BACK } swim_primitive;
typedef struct {
    const char *name;       /* as a step gives it */
    swim_primitive primitive;
    int whole;              /* the argument is a whole number */
    double min, max;        /* its range */
    int steps;              /* the steps it makes */
    const char *argument;   /* what the argument is, for messages */
} swim_primitive_def;
extern const swim_names swim_plan_primitives;

/* Appends a primitive's steps (out_and_back makes three); SWIM_ERR_INVALID
 * when the argument is outside its range or the plan has no room. */
swim_status swim_plan_add(swim_plan *p, swim_primitive what, double argument);
void swim_plan_init(swim_plan *p);
/* [plan]: tolerance_deg, timeout (the steps are parsed by swim_plan_add). */
extern const swim_key_table swim_plan_keys;
/* The scenario's part of [plan]: its keys and the step lines. */
extern const swim_section_part swim_plan_part;
/* Starts at the start pose. */
void swim_plan_start(swim_plan *p, swim_point start, double heading);
/* At a cycle start: 1 when the plan is done, else the reference and the
 * line (point and unit direction). heading: the cycle-mean heading just
 * measured (NAN before the first cycle). */
int swim_plan_next(swim_plan *p, swim_point at, double heading, double *reference,
                   swim_point *line_from, double *ux, double *uy);
int swim_plan_steps_done(const swim_plan *p);
/* Cycles of forward swimming in the whole plan. */
int swim_plan_forward_cycles(const swim_plan *p);

#endif
