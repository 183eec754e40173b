/* A controller of the closed loop, as NLopt's handle and GSL's step types
 * are made: a type (its name and operations, one table per kind) and the
 * kind's own state behind a pointer. The loop knows only this interface.
 *
 *   reset    at rest at the start pose, before the first cycle
 *   observe  what was measured of the cycle just swum: its cycle-mean
 *            heading (with the sensor's noise and bias) and the position at
 *            its end
 *   decide   the gait of the next cycle, for the course's goal
 *            (base/swim_goal.h: the reference heading, the leg the
 *            cross-track error is measured from, the waypoint and the legs
 *            ahead)
 *   stats    what the kind counts (fallbacks, NLopt's results) and, for a
 *            kind that estimates, its estimate
 *
 * The kinds are the table swim_controller_types: open, pid, mpc, table.
 * A new kind is one new file (its swim_controller_type) and one row there;
 * docs/architecture.md walks through one. */
#ifndef SWIM_CONTROLLER_H
#define SWIM_CONTROLLER_H

#include "swim_estimator.h"
#include "swim_geom.h"
#include "swim_goal.h"
#include "swim_mpc.h"
#include "swim_pid.h"
#include "swim_table_data.h"

typedef struct {
    double heading;         /* measured cycle-mean heading, rad */
    double x, y;            /* position at the cycle's end, m */
} swim_ctrl_measurement;

typedef struct {
    double omega1, omega2;  /* rad/s */
    const char *status;     /* cycles.csv: ok, fallback, open, pid, table */
} swim_ctrl_decision;

typedef struct {
    long fallbacks;         /* decisions that fell back to a baseline */
    long rescued;           /* NLopt failed, its best point was used */
    long results[SWIM_MPC_RESULT_SLOTS]; /* how NLopt ended: results[r + SWIM_MPC_RESULT_BASE] */
    int estimating;         /* the kind estimates the water and the plant: */
    swim_estimate estimate; /* its estimate now */
} swim_ctrl_stats;

/* What the kinds are made from; each reads what it needs (and refuses to
 * start without it). Pointers are borrowed: they must outlive the
 * controller. */
typedef struct {
    const swim_map *map;                /* pid, mpc */
    const swim_turn_table *turns;       /* open (its cruise gait), pid, mpc */
    swim_mpc_settings mpc;
    swim_estimator_settings estimator;
    swim_pid_gains pid;
    const swim_gait *schedule;          /* open: segments in order, the last repeated; NULL: cruise */
    const swim_table_values *table;     /* table */
} swim_ctrl_config;

typedef struct swim_controller_type {
    const char *name;
    /* Makes the state; on failure why says what is missing or wrong. */
    swim_status (*alloc)(const swim_ctrl_config *cfg, void **state, char *why, size_t why_size);
    void (*reset)(void *state, swim_pose start);
    void (*observe)(void *state, const swim_ctrl_measurement *m);
    swim_status (*decide)(void *state, const swim_goal *goal, swim_ctrl_decision *out);
    void (*stats)(const void *state, swim_ctrl_stats *out);
    void (*free)(void *state);
} swim_controller_type;

extern const swim_controller_type swim_ctrl_open, swim_ctrl_pid, swim_ctrl_mpc, swim_ctrl_table,
    swim_ctrl_firmware;

/* Every kind, NULL-terminated, and the same as a name table. */
extern const swim_controller_type *const swim_controller_types[];
extern const swim_names swim_controller_names;
const swim_controller_type *swim_controller_type_find(const char *name);

typedef struct swim_controller swim_controller;

/* A controller of the type, reset at the origin; *out is NULL on failure. */
swim_status swim_controller_new(const swim_controller_type *type, const swim_ctrl_config *cfg,
                                swim_controller **out, char *why, size_t why_size);
void swim_controller_free(swim_controller *c);

const char *swim_controller_name(const swim_controller *c);
void swim_controller_reset(swim_controller *c, swim_pose start);
void swim_controller_observe(swim_controller *c, const swim_ctrl_measurement *m);
swim_status swim_controller_decide(swim_controller *c, const swim_goal *goal,
                                   swim_ctrl_decision *out);
void swim_controller_stats(const swim_controller *c, swim_ctrl_stats *out);
/* The kind's own state, when the controller is of that type (else NULL):
 * for code that knows the kind (its tests, its tools). */
void *swim_controller_state(const swim_controller *c, const swim_controller_type *type);

#endif
