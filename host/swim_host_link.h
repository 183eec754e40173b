/* The host's end of a board's link v4 (firmware/swim_link.h), on any
 * transport: the board in the loop (sitl/) and a live robot's serial port
 * (drive/) each hold one, inside their session (swim_board_session.h). It
 * sends the host's frames, each with a seq of its own (a repeat too), and
 * makes sense of the bytes the board sends:
 *
 *   HELLO   the board's version, calibration and identity, checked
 *           against the one asked for (another version, a HELLO of
 *           another length or another identity is a refusal); after the
 *           first, a HELLO the host did not ask for is a restart: a
 *           warning naming its cause, the board's seqs forgotten, its
 *           counts carried over, and the owner told (it sends its course
 *           again); a HELLO it asked for is not progress;
 *   CYCLE   the board's report of a cycle, for the owner;
 *   STATUS  an idle board saying so, and why (a STOP, its link timeout);
 *   ACK     the STOP acknowledged.
 *
 * It counts what was lost on the way (gaps in the board's seq), rejected
 * or repeated; asks for a HELLO when the board has been quiet; names a
 * dead link (link_lost); and reports the link's health. Times are the
 * owner's clock, in s. */
#ifndef SWIM_HOST_LINK_H
#define SWIM_HOST_LINK_H

#include <stddef.h>
#include <stdint.h>

#include "swim_link.h"
#include "swim_plant.h"

/* What the session does through its owner. */
typedef struct {
    void (*write)(void *user, const uint8_t *bytes, size_t n);  /* to the board */
    void (*hello)(void *user, const swim_link_hello *h);        /* every HELLO (may be NULL) */
    void (*restarted)(void *user);                              /* may be NULL */
    void (*cycle)(void *user, const swim_link_cycle *c);        /* may be NULL */
    void (*fail)(void *user, swim_stop_reason reason, const char *text);
    void (*warn)(void *user, const char *text);
    void (*event)(void *user, swim_plant_event_kind kind);      /* lost, rejected (may be NULL) */
    void (*status)(void *user, const swim_link_status *s);      /* an idle board (may be NULL) */
    void *user;
} swim_host_link_hooks;

typedef struct {
    uint64_t identity;              /* what the board must say it was made for */
    int check_robot, check_table;   /* which parts of it */
    double hello_wait;              /* s for the first HELLO */
    double link_silence;            /* s without a byte: the link is lost */
    double frame_silence;           /* s without a new valid frame: the link is lost */
    double ask_after;               /* s without a valid frame before the host asks HELLO */
} swim_host_link_settings;

/* No identity asked; 30 s, 3 s, 30 s, 0.5 s. */
void swim_host_link_settings_default(swim_host_link_settings *s);

typedef struct {
    swim_host_link_settings set;
    swim_host_link_hooks hooks;
    swim_link_decoder rx;
    uint8_t seq;                    /* the host's next */
    int have_board_seq;
    uint8_t board_seq;              /* the board's last accepted, for its gaps */
    double last_byte, last_new, last_ask;
    double last_heard;              /* the last valid frame, a HELLO answer too (for asking) */
    double last_progress;           /* the last CYCLE, or a damaged frame that may have been one */
    long frames_sent, frames_received, frames_lost, cycles_lost, rejected_seen;
    long sent_at_report;            /* frames sent when the board's last CYCLE came: what its
                                     * counts can have seen */
    long sent_at_boot;              /* and when it last booted (before, it could not hear them) */
    long sent_counted;              /* what the boots before the last could have seen */
    swim_link_hello hello;          /* the last */
    int hellos, restarts;
    swim_link_cycle report;         /* the board's last CYCLE */
    int have_report;
    long board_accepted, board_rejected, board_repeats, board_overruns; /* before its last boot */
    int stop_acked;
    double stop_acked_at;
    int refused;                    /* the failure is the board's program: another version or
                                     * identity (a refusal, exit 2, not a fault) */
    swim_link_status status;        /* the last STATUS, when have_status */
    int have_status;
    long late;                      /* cycles the board swam without a gait of their own, since
                                     * the host began (its uint8 counts added up) */
} swim_host_link;

/* Its clock starts at t0 (a silent board is measured from there). */
void swim_host_link_init(swim_host_link *l, const swim_host_link_settings *s,
                         const swim_host_link_hooks *h, double t0);
/* One byte the board sent, at t. */
void swim_host_link_receive(swim_host_link *l, double t, uint8_t byte);
void swim_host_link_send(swim_host_link *l, uint8_t type, const uint8_t *payload, uint8_t len);
void swim_host_link_send_reference(swim_host_link *l, double heading_ref);
void swim_host_link_send_gait(swim_host_link *l, double omega1, double omega2);
/* The gait of the cycle running (GAIT's when NOW). */
void swim_host_link_send_gait_now(swim_host_link *l, double omega1, double omega2);
/* At t: no HELLO in hello_wait, no byte for link_silence or no new frame
 * for frame_silence fails (link_lost); while asking, a board quiet for
 * ask_after (or that has not said HELLO) is asked for one. */
void swim_host_link_watch(swim_host_link *l, double t, int asking);
/* A cycle whose report never came (the owner's count). */
void swim_host_link_cycle_lost(swim_host_link *l);
/* The shares of the frames lost each way. */
void swim_host_link_loss(const swim_host_link *l, double *to_host, double *to_board);
/* frames_*, board_frames_rejected and link_health into r. */
void swim_host_link_report(const swim_host_link *l, swim_report *r);
/* The warnings of a lossy link (more than 5 % lost) or a host that
 * rejected more than 5 % of what it found. */
void swim_host_link_verdict(swim_host_link *l);
/* The board's counts since the host began (its boots added up). */
long swim_host_link_board_accepted(const swim_host_link *l);
long swim_host_link_board_late(const swim_host_link *l);
/* Why an idle board says it is idle, in words. */
const char *swim_host_link_idle_why(uint8_t why);
/* Why a board started, in words ("the watchdog"). */
const char *swim_host_link_cause(uint8_t reset_cause);

#endif
