/* A controller of the closed loop, as NLopt's handle and GSL's step types
 * are made: a type (its name, its settings and its operations, one table
 * per kind) and the kind's own state behind a pointer. The loop knows only
 * this interface.
 *
 *   settings  each kind owns its settings: their size, their defaults,
 *             and the key tables that fill them, each with its section
 *             and its _validate (the scenario reader binds them)
 *   reset     at rest at the start pose, before the first cycle
 *   observe   what was measured of the cycle just swum: its cycle-mean
 *             heading (with the sensor's noise and bias) and the position
 *             at its end
 *   decide    the gait of the next cycle, for the course's goal
 *             (base/swim_goal.h: the reference heading, the leg the
 *             cross-track error is measured from, the waypoint and the
 *             legs ahead)
 *   decide_after  (optional) the gait of the cycle after the next, the
 *             next being committed to already: for a live robot, whose
 *             next cycle has begun when the last one's measurement
 *             arrives. A kind without it decides from what it last
 *             observed, a cycle late
 *   estimate  for a kind that estimates the water and the plant: its
 *             estimate now
 *   report    what the kind says of itself in the run's summary (NLopt's
 *             results, fallbacks); a kind that solves an optimisation each
 *             cycle also gets its solve times reported
 *
 * The kinds are the table swim_controller_types: open, pid, mpc, table.
 * A new kind is one new file (its swim_controller_type) and one row there;
 * docs/architecture.md walks through one. */
#ifndef SWIM_CONTROLLER_H
#define SWIM_CONTROLLER_H

#include <stdalign.h>
#include <stddef.h>

#include "swim_estimator.h"
#include "swim_geom.h"
#include "swim_goal.h"
#include "swim_mpc.h"
#include "swim_pid.h"
#include "swim_report.h"
#include "swim_table_data.h"

typedef struct {
    double heading;         /* measured cycle-mean heading, rad */
    double x, y;            /* position at the cycle's end, m */
    /* in simulation, the truth ([estimator] truth takes it; NAN: unknown):
     * the current at the cycle's end, m/s, and the heading sensor's bias, rad */
    double true_current_x, true_current_y, true_bias;
    double pose_age;        /* s: how old x, y are at the cycle's end (a tracker's latency) */
    double pose_noise;      /* m: the tracker's noise measured at rest (0 or NAN: not known) */
} swim_ctrl_measurement;

typedef struct {
    double omega1, omega2;  /* rad/s */
    const char *status;     /* cycles.csv: ok, fallback, open, pid, table */
    double solve_us;        /* how long the decision took (swim_controller_decide) */
} swim_ctrl_decision;

/* What every kind is made from; each reads what it needs (and refuses to
 * start without it). Pointers are borrowed: they must outlive the
 * controller. */
typedef struct {
    const swim_map *map;                /* pid, mpc */
    const swim_turn_table *turns;       /* open (its cruise gait), pid, mpc */
    const swim_gait *schedule;          /* open: segments in order, the last repeated; NULL: cruise */
    const swim_table_values *table;     /* table */
} swim_ctrl_config;

/* One section part of a kind's settings (swim_section.h: its section, its
 * keys, its checks), bound to the struct it fills at offset in the kind's
 * settings. */
typedef struct {
    const swim_section_part *part;
    size_t offset;
} swim_settings_part;

#define SWIM_CTRL_MAX_PARTS 2

typedef struct swim_controller_type {
    const char *name;
    size_t settings_size;                       /* 0: the kind has no settings */
    void (*settings_default)(void *settings);   /* NULL when settings_size is 0 */
    swim_settings_part parts[SWIM_CTRL_MAX_PARTS];
    int n_parts;
    int solves;             /* it optimises each cycle: its solve times are reported */
    /* Makes the state from the shared parts and the kind's settings (as
     * settings_default fills them, or a scenario's); on failure why says
     * what is missing or wrong. */
    swim_status (*alloc)(const swim_ctrl_config *cfg, const void *settings, void **state,
                         char *why, size_t why_size);
    void (*reset)(void *state, swim_pose start);
    void (*observe)(void *state, const swim_ctrl_measurement *m);
    swim_status (*decide)(void *state, const swim_goal *goal, swim_ctrl_decision *out);
    swim_status (*decide_after)(void *state, const swim_goal *goal, double pending1,
                                double pending2, swim_ctrl_decision *out); /* may be NULL */
    int (*estimate)(const void *state, swim_estimate *out);    /* NULL: it does not estimate */
    /* (optional) what other robots measured of the current here (m/s, and
     * its standard deviation per axis): a kind that estimates the water
     * takes it where its own estimate is far less sure (a fleet); 1 when
     * it took it */
    int (*share_water)(void *state, double current_x, double current_y, double sigma);
    void (*report)(const void *state, swim_report *r);         /* NULL: nothing to say */
    void (*free)(void *state);
} swim_controller_type;

extern const swim_controller_type swim_ctrl_open, swim_ctrl_pid, swim_ctrl_mpc, swim_ctrl_table;

/* kind = mpc's settings: the MPC's ([controller]) and its estimator's
 * ([estimator]). kind = pid's are its swim_pid_gains ([controller]). */
typedef struct {
    swim_mpc_settings mpc;
    swim_estimator_settings estimator;
} swim_ctrl_mpc_settings;

#define SWIM_CTRL_KINDS 4
/* Every kind, NULL-terminated, and the same as a name table. */
extern const swim_controller_type *const swim_controller_types[SWIM_CTRL_KINDS + 1];
extern const swim_names swim_controller_names;
const swim_controller_type *swim_controller_type_find(const char *name);

/* Every kind's settings, each in a slot of its own: what a scenario gives
 * every kind (a scenario's keys may be swum with any kind). */
#define SWIM_CTRL_SETTINGS_MAX 512
typedef struct {
    alignas(max_align_t) unsigned char slot[SWIM_CTRL_KINDS][SWIM_CTRL_SETTINGS_MAX];
} swim_ctrl_settings;

/* Every kind's defaults. */
void swim_ctrl_settings_default(swim_ctrl_settings *s);
/* The kind's slot (its settings struct). */
void *swim_ctrl_settings_of(swim_ctrl_settings *s, const swim_controller_type *type);
const void *swim_ctrl_settings_get(const swim_ctrl_settings *s, const swim_controller_type *type);
/* 1 when a controller of the type, with these settings, learns the
 * current and compensates it itself (the MPC with its estimator on): the
 * guidance then holds its integral (swim_route_hold_integral). */
int swim_ctrl_compensates_current(const swim_ctrl_settings *s, const swim_controller_type *type);
/* Every part of the kind's settings against its check; on failure the
 * part's section and the key. */
swim_status swim_ctrl_settings_validate(const swim_controller_type *type, const void *settings,
                                        const char **section, const char **bad_key, char *why,
                                        size_t why_size);

typedef struct swim_controller swim_controller;

/* A controller of the type, reset at the origin; settings NULL: the
 * kind's defaults. *out is NULL on failure. */
swim_status swim_controller_new(const swim_controller_type *type, const swim_ctrl_config *cfg,
                                const void *settings, swim_controller **out, char *why,
                                size_t why_size);
void swim_controller_free(swim_controller *c);

void swim_controller_reset(swim_controller *c, swim_pose start);
void swim_controller_observe(swim_controller *c, const swim_ctrl_measurement *m);
/* The decision, timed (out->solve_us); a kind that solves keeps the times. */
swim_status swim_controller_decide(swim_controller *c, const swim_goal *goal,
                                   swim_ctrl_decision *out);
/* The gait of the cycle after a pending one (decide_after; a kind without
 * it: decide), timed as decide. */
swim_status swim_controller_decide_after(swim_controller *c, const swim_goal *goal,
                                         double pending1, double pending2,
                                         swim_ctrl_decision *out);
/* 1 and *out when the kind estimates; else 0. */
int swim_controller_estimate(const swim_controller *c, swim_estimate *out);
/* The fleet's current here, for a kind with share_water (others ignore
 * it); 1 when the kind took it. */
int swim_controller_share_water(swim_controller *c, double current_x, double current_y,
                                double sigma);
/* The kind's figures (and, for a kind that solves, solve_us_median and
 * solve_us_max) appended to r. */
void swim_controller_report(const swim_controller *c, swim_report *r);
/* The kind's own state, when the controller is of that type (else NULL):
 * for code that knows the kind (its tests, its tools). */
void *swim_controller_state(const swim_controller *c, const swim_controller_type *type);

#endif
