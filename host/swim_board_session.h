/* The host's session with a board that swims: one for the board in the
 * loop (sitl/) and the live robot (drive/), so that every rule a real
 * robot's safety rests on holds in both and is tested once. On top of the
 * link (swim_host_link.h: frames, HELLO, identity, restarts, health):
 *
 *   control   swimming begins when the owner takes control; from then the
 *             host sends the board's course (GAIT in gait mode, REF every
 *             reference_interval in reference mode) and, when nothing of
 *             the host in control has gone for keep_every, a KEEP: only
 *             these hold off the board's link timeout;
 *   restart   a board that restarts is idle: it is told its course again;
 *   watch     while swimming, no CYCLE (nor a damaged frame that may have
 *             been one) for the longest cycle the board may swim and
 *             cycle_margin is link_lost, whatever else the board says; an
 *             idle board's STATUS (it stopped by its link timeout, or was
 *             told STOP) is link_lost at once, naming why;
 *   the end   STOP, each repeat a frame of its own (a new seq), every
 *             stop_every until acknowledged or stop_wait has passed.
 *
 * The session keeps no clock and runs nothing: its owner gives it the
 * board's bytes and the time, calls what is due, and runs its transport
 * (simavr, or a serial port) between. Faults and warnings go to the
 * owner's outcome (swim_plant_outcome.h). Times are the owner's clock, s. */
#ifndef SWIM_BOARD_SESSION_H
#define SWIM_BOARD_SESSION_H

#include "swim_host_link.h"
#include "swim_plant_outcome.h"
#include "swim_servo_record.h"

typedef struct {
    swim_host_link_settings link;   /* the identity asked for, the link's timeouts */
    int reference;                  /* reference mode: the board's table steers to REF (else
                                     * the host's GAITs) */
    double reference_interval;      /* s between two REFs: 0.1 */
    double keep_every;              /* s: a KEEP when nothing in control went for this long */
    double stop_wait, stop_every;   /* s STOP is repeated for, and between repeats: 1, 0.1 */
    double longest_cycle;           /* reference mode: s of the slowest cycle the board's table
                                     * may swim (gait mode: the gaits sent say) */
    double cycle_margin;            /* s beyond it before a missing CYCLE is link_lost: 1 */
    double status_grace;            /* s after control is taken in which an idle STATUS is
                                     * one sent before the board heard it: 0.5 */
    double baud;                    /* the link's (the record's frames take time): 57600 */
} swim_board_session_settings;

/* What a scenario says of the host's session: [controller] reference_hz
 * (the board in the loop and a live robot's reference mode). */
typedef struct {
    double reference_hz;            /* REFs a second: 10 */
} swim_host_settings;
extern const swim_section_part swim_host_part;

/* The link's defaults; gait mode, 0.1 s, 0.5 s, 1 s, 0.1 s, 2 pi s, 1 s, 0.5 s. */
void swim_board_session_settings_default(swim_board_session_settings *s);

typedef struct {
    void (*write)(void *user, const uint8_t *bytes, size_t n);  /* to the board */
    double (*now)(void *user);                  /* the time of a warning, for its event */
    void (*hello)(void *user, const swim_link_hello *h);        /* may be NULL */
    void (*restarted)(void *user);              /* before the course is sent again (may be NULL) */
    void (*cycle)(void *user, const swim_link_cycle *c);        /* may be NULL */
    void (*event)(void *user, const swim_plant_event *e);       /* warnings, frames lost and
                                                                 * rejected (may be NULL) */
    void *user;
} swim_board_session_hooks;

typedef struct {
    swim_board_session_settings set;
    swim_board_session_hooks hooks;
    swim_plant_outcome *out;        /* the owner's */
    swim_host_link link;
    int swimming, stopping;
    double control_at;              /* when control was taken (or given again after a restart) */
    double last_control;            /* the last frame of the host in control */
    double cycle_since;             /* the watch on cycles counts from here */
    double ref_sent, ref_time;      /* reference mode: the last REF */
    double next1, next2;            /* gait mode: the last gait sent for a boundary */
    double periods[2];              /* and the periods of the last two gaits sent */
    int gaits_sent;
    double stop_end, stop_next;
    double rx_t;                    /* the time of the byte being taken */
    double byte_t[64];              /* and of the ones before it (a frame's first, for the
                                     * record's clock) */
    unsigned long n_bytes;
    swim_servo_record record;       /* what the board told its servo */
} swim_board_session;

/* Its clock starts at t0 (a silent board is measured from there). */
void swim_board_session_init(swim_board_session *s, const swim_board_session_settings *set,
                             const swim_board_session_hooks *hooks, swim_plant_outcome *out,
                             double t0);
void swim_board_session_free(swim_board_session *s);
/* One byte the board sent, at t. */
void swim_board_session_receive(swim_board_session *s, double t, uint8_t byte);

/* The host takes control: swimming begins (the watch on cycles starts). */
void swim_board_session_take_control(swim_board_session *s, double now);
/* The board's course: a reference heading, or a gait (when_now: of the
 * cycle running, which the board takes in its grace; else the next
 * cycle's). */
void swim_board_session_send_reference(swim_board_session *s, double now, double heading_ref);
void swim_board_session_send_gait(swim_board_session *s, double now, double omega1,
                                  double omega2, int when_now);
/* What control needs now: in reference mode the REF of the robot at (x, y)
 * (the guide's; the last one again when the guide has nothing new, or x
 * is NAN), when one is due; a KEEP when nothing in control went for
 * keep_every. */
void swim_board_session_stream(swim_board_session *s, double now, const swim_plant_guide *guide,
                               double x, double y);
/* The watch at now: the link's (HELLO, silence; a HELLO asked for when
 * the board is quiet, unless asking is 0) and, while swimming, the cycles
 * and what an idle board said. Faults go to the outcome. */
void swim_board_session_watch(swim_board_session *s, double now, int asking);
/* The next time stream has something to do (INFINITY when nothing). */
double swim_board_session_due(const swim_board_session *s);

/* The end: STOP from now, repeated by stop_tick until acknowledged or
 * stop_wait has passed (stop_over); stop_finish warns when it was not
 * acknowledged and gives the link's verdict. */
void swim_board_session_stop_begin(swim_board_session *s, double now);
void swim_board_session_stop_tick(swim_board_session *s, double now);
int swim_board_session_stop_over(const swim_board_session *s, double now);
void swim_board_session_stop_finish(swim_board_session *s);

/* A warning of the owner's (kept, and told as an event). */
void swim_board_session_warn(swim_board_session *s, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
/* The link's figures, restarts, the STOP's acknowledgement (t0: the time
 * the owner's report counts from) and the late gaits. */
void swim_board_session_report(const swim_board_session *s, double t0, swim_report *r);

#endif
