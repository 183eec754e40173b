/* The host's end of a board's link: frames, HELLO and restarts, reports,
 * the STOP's acknowledgement, what was lost, and the link's health. */
#include "swim_host_link.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "swim_identity.h"
#include "swim_table_data.h"

void swim_host_link_settings_default(swim_host_link_settings *s)
{
    memset(s, 0, sizeof *s);
    s->hello_wait = 30.0;
    s->link_silence = 3.0;
    s->frame_silence = 30.0;
    s->ask_after = 0.5;
}

void swim_host_link_init(swim_host_link *l, const swim_host_link_settings *s,
                         const swim_host_link_hooks *h, double t0)
{
    memset(l, 0, sizeof *l);
    l->set = *s;
    l->hooks = *h;
    swim_link_decoder_init(&l->rx);
    l->last_byte = l->last_new = l->last_heard = l->last_progress = t0;
    l->last_ask = t0;
}

static void fail(swim_host_link *l, swim_stop_reason reason, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static void fail(swim_host_link *l, swim_stop_reason reason, const char *fmt, ...)
{
    char text[400];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    l->hooks.fail(l->hooks.user, reason, text);
}

static void warn(swim_host_link *l, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void warn(swim_host_link *l, const char *fmt, ...)
{
    char text[300];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    l->hooks.warn(l->hooks.user, text);
}

static void event(swim_host_link *l, swim_plant_event_kind kind)
{
    if (l->hooks.event)
        l->hooks.event(l->hooks.user, kind);
}

void swim_host_link_send(swim_host_link *l, uint8_t type, const uint8_t *payload, uint8_t len)
{
    swim_link_frame f = {type, l->seq++, len, {0}};
    if (len)
        memcpy(f.payload, payload, len);
    uint8_t bytes[SWIM_LINK_MAX_FRAME];
    uint8_t n = swim_link_encode(&f, bytes);
    l->hooks.write(l->hooks.user, bytes, n);
    l->frames_sent++;
}

void swim_host_link_send_reference(swim_host_link *l, double heading_ref)
{
    uint8_t p[2];
    swim_link_put16(p, (uint16_t)swim_table_angle_q15(heading_ref));
    swim_host_link_send(l, SWIM_LINK_REF, p, 2);
}

void swim_host_link_send_gait(swim_host_link *l, double omega1, double omega2)
{
    uint8_t p[4];
    swim_link_put16(p, (uint16_t)swim_table_omega_q15(omega1));
    swim_link_put16(p + 2, (uint16_t)swim_table_omega_q15(omega2));
    swim_host_link_send(l, SWIM_LINK_GAIT, p, 4);
}

void swim_host_link_send_gait_now(swim_host_link *l, double omega1, double omega2)
{
    uint8_t p[5];
    swim_link_put16(p, (uint16_t)swim_table_omega_q15(omega1));
    swim_link_put16(p + 2, (uint16_t)swim_table_omega_q15(omega2));
    p[4] = SWIM_LINK_GAIT_NOW;
    swim_host_link_send(l, SWIM_LINK_GAIT, p, 5);
}

const char *swim_host_link_cause(uint8_t cause)
{
    return cause & SWIM_LINK_RESET_WATCHDOG   ? "the watchdog"
           : cause & SWIM_LINK_RESET_BROWNOUT ? "a brown-out"
           : cause & SWIM_LINK_RESET_EXTERNAL ? "its reset pin"
           : cause & SWIM_LINK_RESET_POWER    ? "power-on"
                                              : "an unknown cause";
}

/* Its identity against the one asked for, in the parts asked. */
static void check_identity(swim_host_link *l, uint64_t said)
{
    const swim_host_link_settings *s = &l->set;
    int robot = swim_identity_robot_part(said) == swim_identity_robot_part(s->identity);
    int table = swim_identity_table_part(said) == swim_identity_table_part(s->identity);
    if ((s->check_robot && !robot) || (s->check_table && !table)) {
        char was[64], want[64];
        swim_identity_text(said, was, sizeof was);
        if (s->check_table)
            swim_identity_text(s->identity, want, sizeof want);
        else
            snprintf(want, sizeof want, "robot %08x",
                     (unsigned)swim_identity_robot_part(s->identity));
        l->refused = 1;
        fail(l, SWIM_STOP_FAILED, "the board says it was made for %s; the scenario's is %s", was,
             want);
    }
}

/* A HELLO of another version, or of another length: a program this host
 * cannot speak to (a refusal). 1 when refused. */
static int refuse_version(swim_host_link *l, const swim_link_frame *f)
{
    if (f->len >= 1 && f->payload[0] != SWIM_LINK_VERSION) {
        l->refused = 1;
        fail(l, SWIM_STOP_FAILED, "the board speaks link v%u, the host v%u: flash it with a "
             "program this swimctl builds (make firmware)", f->payload[0], SWIM_LINK_VERSION);
        return 1;
    }
    if (f->len < SWIM_LINK_HELLO_LEN) {
        l->refused = 1;
        fail(l, SWIM_STOP_FAILED, "the board's HELLO has %u bytes where link v%u's has %u: a "
             "program for another version of the link (flash one make firmware builds)",
             f->len, SWIM_LINK_VERSION, SWIM_LINK_HELLO_LEN);
        return 1;
    }
    return 0;
}

/* A HELLO: the board's calibration and identity; after the first, unasked,
 * a restart: its counts carried over, its seqs forgotten, the owner told.
 * The frames sent before a boot are not the board's to count. */
static void on_hello(swim_host_link *l, double t, const swim_link_frame *f)
{
    swim_link_hello h;
    if (refuse_version(l, f) || !swim_link_unpack_hello(f, &h))
        return;
    check_identity(l, swim_identity_from_bytes(h.identity));
    l->hello = h;
    if (l->hooks.hello)
        l->hooks.hello(l->hooks.user, &h);
    int boot = !(h.flags & SWIM_LINK_HELLO_ANSWER);
    if (l->hellos++ && boot) {
        l->restarts++;
        warn(l, "the board restarted at t = %.2f s (%s); the run goes on", t,
             swim_host_link_cause(h.reset_cause));
        if (l->have_report) { /* its counts begin again */
            l->board_accepted += l->report.accepted;
            l->board_rejected += l->report.rejected;
            l->board_repeats += l->report.repeats;
            l->board_overruns += l->report.overruns;
            l->sent_counted += l->sent_at_report - l->sent_at_boot;
            l->have_report = 0;
        }
        swim_link_forget(&l->rx);
        l->have_board_seq = 0;
        if (l->hooks.restarted)
            l->hooks.restarted(l->hooks.user);
    }
    if (boot)
        l->sent_at_boot = l->frames_sent;
}

/* The board's seq, for the frames to the host it lost on the way. */
static void count_lost(swim_host_link *l, uint8_t seq)
{
    if (l->have_board_seq) {
        unsigned gap = (uint8_t)(seq - l->board_seq - 1);
        l->frames_lost += gap < 128 ? gap : 0;
        for (unsigned i = 0; i < gap && i < 128; i++)
            event(l, SWIM_EVENT_FRAME_LOST);
    }
    l->have_board_seq = 1;
    l->board_seq = seq;
}

/* A CYCLE: the owner's, and the board's late count (mod 256 on the
 * link) added up since the host began. */
static void on_cycle(swim_host_link *l, double t, const swim_link_cycle *c)
{
    l->late += l->have_report ? (uint8_t)(c->late - l->report.late) : c->late;
    l->report = *c;
    l->have_report = 1;
    l->sent_at_report = l->frames_sent;
    l->last_progress = t;
    if (l->hooks.cycle)
        l->hooks.cycle(l->hooks.user, c);
}

void swim_host_link_receive(swim_host_link *l, double t, uint8_t byte)
{
    l->last_byte = t;
    swim_link_push(&l->rx, byte);
    swim_link_frame f;
    while (swim_link_pop(&l->rx, &f)) {
        l->last_heard = t;
        /* a HELLO the host asked for says the board is there, not that
         * it does anything */
        if (!(f.type == SWIM_LINK_HELLO && f.len > 3 && (f.payload[3] & SWIM_LINK_HELLO_ANSWER)))
            l->last_new = t;
        l->frames_received++;
        if (f.type == SWIM_LINK_HELLO) /* a restart begins its seq again */
            on_hello(l, t, &f);
        count_lost(l, f.seq);
        swim_link_cycle c;
        swim_link_status st;
        if (f.type == SWIM_LINK_CYCLE && swim_link_unpack_cycle(&f, &c)) {
            on_cycle(l, t, &c);
        } else if (f.type == SWIM_LINK_STATUS && swim_link_unpack_status(&f, &st)) {
            l->status = st;
            l->have_status = 1;
            if (l->hooks.status)
                l->hooks.status(l->hooks.user, &st);
        } else if (f.type == SWIM_LINK_ACK && f.len >= 2 && f.payload[0] == SWIM_LINK_STOP &&
                   !l->stop_acked) {
            l->stop_acked = 1;
            l->stop_acked_at = t;
        }
    }
    for (; l->rejected_seen < l->rx.rejected; l->rejected_seen++) {
        l->last_progress = t; /* it may have been a CYCLE */
        event(l, SWIM_EVENT_FRAME_REJECTED);
    }
}

void swim_host_link_watch(swim_host_link *l, double t, int asking)
{
    const swim_host_link_settings *s = &l->set;
    if (!l->hellos && t > s->hello_wait) {
        fail(l, SWIM_STOP_LINK_LOST, "the board said no HELLO in %.3g s (a program that does not "
             "speak swimctl's link?)", s->hello_wait);
    } else if (t - l->last_byte > s->link_silence) {
        fail(l, SWIM_STOP_LINK_LOST, "no byte from the board for %.3g s at t = %.2f s (the link "
             "is cut, or the board lost the host and stopped)", t - l->last_byte, t);
    } else if (t - l->last_new > s->frame_silence) {
        fail(l, SWIM_STOP_LINK_LOST, "no new frame from the board for %.3g s at t = %.2f s: %ld "
             "rejected, %u repeats%s", t - l->last_new, t, l->rejected_seen,
             (unsigned)l->rx.repeats,
             l->rx.repeats ? " (it sends the same seq again and again)" : "");
    } else if (asking && (!l->hellos || t - l->last_heard > s->ask_after) &&
               t - l->last_ask > s->ask_after) {
        l->last_ask = t;
        swim_host_link_send(l, SWIM_LINK_HELLO, NULL, 0);
    }
}

void swim_host_link_cycle_lost(swim_host_link *l)
{
    l->cycles_lost++;
    event(l, SWIM_EVENT_FRAME_LOST);
}

long swim_host_link_board_accepted(const swim_host_link *l)
{
    return l->board_accepted + (l->have_report ? l->report.accepted : 0);
}

long swim_host_link_board_late(const swim_host_link *l)
{
    return l->late;
}

const char *swim_host_link_idle_why(uint8_t why)
{
    return why == SWIM_LINK_IDLE_STOP      ? "a STOP"
           : why == SWIM_LINK_IDLE_TIMEOUT ? "its link timeout: no frame from the host in control"
                                           : "nothing told since it started";
}

void swim_host_link_loss(const swim_host_link *l, double *to_host, double *to_board)
{
    *to_host = *to_board = 0;
    /* a frame damaged on the way is a gap in the board's seq, as a lost one */
    long seen = l->frames_received + l->frames_lost;
    if (seen > 0)
        *to_host = (double)l->frames_lost / (double)seen;
    /* against what was sent by the board's last report (what came after,
     * the last cycle's gait and the STOP, its counts cannot have seen) */
    long accepted = swim_host_link_board_accepted(l);
    long counted = l->sent_counted + (l->have_report ? l->sent_at_report - l->sent_at_boot : 0);
    if (counted > 0)
        *to_board = fmax(0, 1 - (double)accepted / (double)counted);
}

void swim_host_link_report(const swim_host_link *l, swim_report *r)
{
    double to_host, to_board;
    swim_host_link_loss(l, &to_host, &to_board);
    int now = l->have_report;
    long rejected = l->board_rejected + (now ? l->report.rejected : 0);
    swim_report_number(r, "frames_sent", (double)l->frames_sent);
    swim_report_number(r, "frames_received", (double)l->frames_received);
    swim_report_number(r, "frames_rejected", (double)l->rx.rejected);
    swim_report_number(r, "board_frames_rejected", (double)rejected);
    swim_report_begin(r, "link_health");
    swim_report_begin(r, "to_host");
    swim_report_number(r, "received", (double)l->frames_received);
    swim_report_number(r, "rejected", (double)l->rx.rejected);
    swim_report_number(r, "repeats", (double)l->rx.repeats);
    swim_report_number(r, "lost", (double)l->frames_lost);
    swim_report_number(r, "cycles_lost", (double)l->cycles_lost);
    swim_report_number(r, "loss", to_host);
    swim_report_end(r);
    swim_report_begin(r, "to_board");
    swim_report_number(r, "sent", (double)l->frames_sent);
    swim_report_number(r, "accepted", (double)swim_host_link_board_accepted(l));
    swim_report_number(r, "rejected", (double)rejected);
    swim_report_number(r, "repeats", (double)(l->board_repeats + (now ? l->report.repeats : 0)));
    swim_report_number(r, "overruns", (double)(l->board_overruns + (now ? l->report.overruns : 0)));
    swim_report_number(r, "late_gaits", (double)swim_host_link_board_late(l));
    swim_report_number(r, "loss", to_board);
    swim_report_end(r);
    swim_report_end(r);
}

void swim_host_link_verdict(swim_host_link *l)
{
    double to_host, to_board;
    swim_host_link_loss(l, &to_host, &to_board);
    long found = l->frames_received + (long)l->rx.rejected;
    double rejected = found ? (double)l->rx.rejected / (double)found : 0;
    if (to_host > 0.05 || to_board > 0.05)
        warn(l, "the link lost %.0f %% of the frames to the host and %.0f %% of those to the "
             "board (link_health in summary.json): check its cable or radio", 100 * to_host,
             100 * to_board);
    if (rejected > 0.05)
        warn(l, "the host rejected %u of the frames it found (%.0f %%): the board sends what is "
             "not a frame, or the line is noisy (link_health in summary.json)",
             (unsigned)l->rx.rejected, 100 * rejected);
}
