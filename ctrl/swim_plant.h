/* A plant of the closed loop: what the loop's decisions act on and what
 * it measures, one gait cycle at a time. As GSL's step types make the
 * stepper the part that varies, the plant is a type (its name and
 * operations) and its own state:
 *
 *   start    at rest at the start pose (before the first cycle)
 *   advance  to the next cycle boundary: under the gait it is given, or
 *            (a plant whose own program decides: decides = 1) under the
 *            course's reference, which it may stream as the robot moves;
 *            out: the cycle as swum and measured
 *   time     s, its clock now
 *   stop     the robot stops (the course ended or the run was stopped)
 *   report   its part of the run's summary
 *   failure  why advance failed, and the stop reason that says so
 *
 * The rows: the simulated robot (the full model, swim_plant_model_new in
 * ctrl/), the simulated board (the Uno program in simavr on the full
 * model, sitl/), the live robot (a serial link and a tracker, drive/).
 * Each is made by its own constructor, from a configuration of its own,
 * and used only through this table. docs/architecture.md walks through
 * adding one. */
#ifndef SWIM_PLANT_H
#define SWIM_PLANT_H

#include "swim_report.h"
#include "swim_sim.h"

/* How a run ended (the loop's stop reasons; a plant's failures have their
 * own). */
typedef enum {
    SWIM_STOP_COMPLETED = 0,
    SWIM_STOP_MAX_TIME,             /* [run] max_time */
    SWIM_STOP_NO_PROGRESS,          /* no progress towards the waypoint for progress_window */
    SWIM_STOP_FAILED,               /* the model, or a plant, failed */
    SWIM_STOP_LINK_LOST,            /* a board: nothing (new) from it, or it lost the host */
    SWIM_STOP_SERVO_MISMATCH,       /* a board: the servo does not do the gait it reports */
    SWIM_STOP_SERVO_OUT_OF_RANGE,   /* a board: a pulse outside its calibrated range */
    SWIM_STOP_SENSOR_FAULT,         /* a board: its heading does not see the robot move */
    SWIM_STOP_TRACKER_LOST,         /* a live robot: the tracker fell silent */
    SWIM_STOP_OUT_OF_BOUNDS,        /* a live robot: outside the tank's geofence */
    SWIM_STOP_INTERRUPTED,          /* a live robot: the user stopped it (a signal) */
    SWIM_STOP_TRACKER_IMPLAUSIBLE,  /* a live robot: poses it cannot have swum (units, a jump) */
    SWIM_STOP_FLEET,                /* a fleet's robot: the fleet stopped (a contact, or
                                     * another robot's stop) */
} swim_stop_reason;

/* The reasons by name, in the enum's order. */
extern const swim_names swim_stop_reasons;
const char *swim_stop_reason_name(swim_stop_reason r);

/* Where the course's reference stands for a robot at (x, y) now, for a
 * plant that streams it between cycle boundaries: 1 and *heading_ref, or
 * 0 when the course has nothing new to say (the last one holds). */
typedef struct {
    int (*reference)(void *user, double x, double y, double *heading_ref);
    void *user;
} swim_plant_guide;

/* What the loop asks of the next cycle. */
typedef struct {
    double omega1, omega2;      /* the gait (a plant that does not decide) */
    double next1, next2;        /* a plant with a lead: the gait of the cycle after */
    double heading_ref;         /* the course's reference at the cycle's start */
    double sensor_bias;         /* rad: the heading sensor's error over the cycle: its bias */
    double sensor_noise;        /* and this cycle's Gaussian draw (in simulation) */
    double pose_age;            /* s: the tracker's latency (in simulation): x_seen, y_seen
                                 * are the position this long before the cycle's end */
    const swim_plant_guide *guide;
} swim_plant_command;

/* The cycle as swum and measured. */
typedef struct {
    int cycles;                 /* the plant's cycles it stands for: 1, or more when the
                                 * plant lost the reports of some (they count, each) */
    double t;                   /* s, at its end */
    double x, y;                /* m, the position at its end */
    double x_seen, y_seen;      /* m, where the robot was pose_age before its end (NAN:
                                 * the plant cannot say; then x, y) */
    double x_meas, y_meas;      /* m, the position measured at its end: the tracker's (NAN:
                                 * its pose was lost), or x, y */
    double current_x, current_y;/* m/s, the true current at its end (NAN: not known) */
    double heading_meas;        /* rad: its measured cycle-mean heading */
    double heading_true;        /* rad: the true one (NAN when no one knows it) */
    double sensor_bias;         /* rad: the heading sensor's bias (in simulation; NAN: unknown) */
    double pose_age;            /* s: how old x_meas, y_meas are at its end (NAN: unknown, 0) */
    double pose_noise;          /* m: the tracker's noise on a position as measured while the
                                 * robot was at rest before the run (0 or NAN: not known) */
    double heading_ref;         /* the reference it was decided on */
    double omega1, omega2;      /* the gait swum */
    const char *status;         /* a plant that decides: its word for the cycle */
} swim_plant_cycle;

typedef struct swim_plant_type {
    const char *name;
    int decides;            /* its own program decides each gait from the reference */
    swim_status (*start)(void *state, swim_pose start);
    swim_status (*advance)(void *state, const swim_plant_command *cmd, swim_plant_cycle *out);
    double (*time)(const void *state);
    void (*stop)(void *state);
    void (*report)(const void *state, swim_report *r);      /* may be NULL */
    const char *(*failure)(const void *state, swim_stop_reason *reason); /* NULL: none known */
    void (*free)(void *state);
    int lead;               /* 1: a gait must be given a cycle ahead (a live robot: its next
                             * cycle has begun when the last one's end is known), so the loop
                             * gives the committed gait and decides the one after */
    /* a plant around another (the simulated sensors): the one inside (may be NULL) */
    const struct swim_plant *(*inner)(const void *state);
    /* a board's: what it told its servo (host/swim_servo_record.h), and the
     * time on the record's clock of the loop's t = 0 (may be NULL) */
    const struct swim_servo_record *(*record)(const void *state, double *epoch);
} swim_plant_type;

typedef struct swim_plant swim_plant;

/* A plant of the type around a state its constructor made (and that
 * swim_plant_free frees); NULL when out of memory (the state is freed). */
swim_plant *swim_plant_make(const swim_plant_type *type, void *state);
/* A plant of the type with a zeroed state of state_size bytes, for its
 * constructor to fill (*state); SWIM_ERR_NOMEM. */
swim_status swim_plant_create(const swim_plant_type *type, size_t state_size, swim_plant **out,
                              void **state);
void swim_plant_free(swim_plant *p);

const swim_plant_type *swim_plant_type_of(const swim_plant *p);
swim_status swim_plant_start(swim_plant *p, swim_pose start);
swim_status swim_plant_advance(swim_plant *p, const swim_plant_command *cmd,
                               swim_plant_cycle *out);
double swim_plant_time(const swim_plant *p);
void swim_plant_stop(swim_plant *p);
void swim_plant_report(const swim_plant *p, swim_report *r);
/* Why the last advance failed, with its stop reason (failed unless the
 * plant says better); NULL when the plant knows no more than the status. */
const char *swim_plant_failure(const swim_plant *p, swim_stop_reason *reason);
/* The plant's own state, when it is of that type (else NULL). */
void *swim_plant_state(const swim_plant *p, const swim_plant_type *type);
/* The plant at the heart of p: p, or the one inside a plant around another. */
const swim_plant *swim_plant_base(const swim_plant *p);
/* A board's record of its servo, and the loop's t = 0 on its clock
 * (*epoch); NULL for a plant without a board. */
const struct swim_servo_record *swim_plant_record(const swim_plant *p, double *epoch);

/* What a plant tells of itself as it runs, for the messages and the plot:
 * a warning (a line for the user: the run goes on), a servo pulse and the
 * phi it commands, the busiest tick of a cycle, a frame rejected or lost. */
typedef enum {
    SWIM_EVENT_WARNING = 0,
    SWIM_EVENT_PULSE,           /* value: width, us; value2: phi commanded, rad */
    SWIM_EVENT_LOAD,            /* value: the busiest tick of the cycle, share of a tick */
    SWIM_EVENT_FRAME_REJECTED,
    SWIM_EVENT_FRAME_LOST,
} swim_plant_event_kind;

typedef struct {
    swim_plant_event_kind kind;
    double t;                   /* s */
    double value, value2;
    const char *text;           /* a warning's */
} swim_plant_event;

typedef struct {
    void (*on_event)(void *user, const swim_plant_event *e);    /* may be NULL */
    void *user;
} swim_plant_events;

/* ---- the simulated robot ------------------------------------------------ */

/* The full model as a plant: the robot it simulates (which may differ from
 * the map's), the servo amplitude, the integrator, the current, and the
 * trajectory samples it emits. */
typedef struct {
    swim_robot robot;
    double amplitude;
    swim_sim_settings sim;
    swim_observer observer;
    int ahead;                  /* decided a cycle ahead, as a live robot is (lead 1) */
} swim_model_config;

extern const swim_plant_type swim_plant_model, swim_plant_model_ahead;

/* SWIM_ERR_NOMEM, or the model's own refusal of its parameters. */
swim_status swim_plant_model_new(const swim_model_config *cfg, swim_plant **out);

#endif
