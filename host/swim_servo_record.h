/* The record of what a board told its servo: its HELLO and every CYCLE as
 * it arrived, replayed into the pulse train the board sent, bit for bit,
 * by the runtime's own generator (firmware/swim_fw.c), and put on the
 * owner's clock. The board in the loop and the live robot keep one each
 * (in their session); swim fit swims the full model through the servo
 * model on it (model/swim_servo_model.h). firmware/README.md says why the
 * link carries the cycles rather than the pulses. */
#ifndef SWIM_SERVO_RECORD_H
#define SWIM_SERVO_RECORD_H

#include "swim_link.h"
#include "swim_servo_model.h"
#include "swim_status.h"

typedef struct {
    swim_link_cycle report;
    double first, arrived;      /* s, the owner's clock: when its frame began to arrive, and
                                 * when it had */
} swim_servo_report;

typedef struct swim_servo_record {
    swim_link_hello hello;
    int have_hello;
    double baud;                /* the link's: a frame's bytes take time */
    swim_servo_report *cycle;
    long n, cap;
    int oom;
} swim_servo_record;

void swim_servo_record_init(swim_servo_record *r, double baud);
void swim_servo_record_free(swim_servo_record *r);
void swim_servo_record_hello(swim_servo_record *r, const swim_link_hello *h);
/* A CYCLE whose frame's first byte arrived at first, its last at t. */
void swim_servo_record_cycle(swim_servo_record *r, const swim_link_cycle *c, double first,
                             double t);

/* Why a cycle of a replay is not the board's exactly. */
enum {
    SWIM_REPLAY_LOST = 1,       /* its report was lost: its gait is the next one's */
    SWIM_REPLAY_MISSED = 2,     /* pulses came a period late: their times are a guess */
};

typedef struct {
    swim_servo_pulse *pulse;    /* t from the first cycle's start (the record's clock) */
    long n;
    long cycles;                /* replayed, from the first */
    double t_end;               /* s: the last one's end, on the record's clock */
    double start_at;            /* s, the owner's clock: the first cycle's start */
    double rate;                /* the owner's seconds per board second */
    double max_width;           /* s: the longest pulse the servo takes (SWIM_SERVO_MAX_WIDTH) */
    double *cycle_end;          /* each replayed cycle's end, the record's clock */
    unsigned char *inexact;     /* each cycle's SWIM_REPLAY_* (0: exact) */
    long switched;              /* cycles that began with the gait before theirs */
    long lost;                  /* cycles whose report was lost */
    long missed;                /* pulses that came a period late */
    int restarted;              /* the board restarted: the replay ends there */
    const char *why;            /* why there is none, when the replay failed */
} swim_servo_replay;

/* The pulses of the record's cycles, from the first reported one (the
 * board's first from idle) to the last before a restart.
 * SWIM_ERR_INVALID (out->why says which) when there is no HELLO or no
 * cycle, a tick rate this runtime was not built for, or reports whose
 * replay does not last as long as they took to come (a board that says
 * what its runtime does not do); SWIM_ERR_NOMEM. */
swim_status swim_servo_record_replay(const swim_servo_record *r, swim_servo_replay *out);
void swim_servo_replay_free(swim_servo_replay *p);

#endif
