/* The host's session with a board: control, restarts, the watch, STOP. */
#include "swim_board_session.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

void swim_board_session_settings_default(swim_board_session_settings *s)
{
    memset(s, 0, sizeof *s);
    swim_host_link_settings_default(&s->link);
    s->reference_interval = 0.1;
    s->keep_every = 0.5;
    s->stop_wait = 1.0;
    s->stop_every = 0.1;
    s->longest_cycle = 2 * M_PI; /* two lobes at 1 rad/s, the map's slowest */
    s->cycle_margin = 1.0;
    s->status_grace = 0.5;
    s->baud = 57600;
}

static void host_defaults(void *obj)
{
    ((swim_host_settings *)obj)->reference_hz = 10;
}

static const swim_key host_keys[] = {
    SWIM_KEY_R("reference_hz", offsetof(swim_host_settings, reference_hz), 1.0, 0.1, 50, 0, "Hz",
               "kind = firmware, or [drive] mode = reference: how often the host sends the "
               "reference"),
};
static const swim_key_table host_key_table = SWIM_KEY_TABLE(host_keys);

const swim_section_part swim_host_part = {"controller", &host_key_table, NULL, 0, host_defaults,
                                          NULL};

static void tell(swim_board_session *s, swim_plant_event_kind kind, const char *text)
{
    const swim_board_session_hooks *h = &s->hooks;
    if (h->event) {
        swim_plant_event e = {kind, h->now ? h->now(h->user) : 0, 0, 0, text};
        h->event(h->user, &e);
    }
}

static void keep_warning(swim_board_session *s, const char *text)
{
    swim_outcome_warn(s->out, text);
    tell(s, SWIM_EVENT_WARNING, text);
}

void swim_board_session_warn(swim_board_session *s, const char *fmt, ...)
{
    char text[300];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    keep_warning(s, text);
}

/* ---- the link's hooks ------------------------------------------------------ */

static void to_board(void *user, const uint8_t *bytes, size_t n)
{
    swim_board_session *s = user;
    s->hooks.write(s->hooks.user, bytes, n);
}

static void on_hello(void *user, const swim_link_hello *h)
{
    swim_board_session *s = user;
    swim_servo_record_hello(&s->record, h);
    if (s->hooks.hello)
        s->hooks.hello(s->hooks.user, h);
}

/* A board that restarted is idle and counts from 0: told its course again. */
static void on_restart(void *user)
{
    swim_board_session *s = user;
    if (s->hooks.restarted)
        s->hooks.restarted(s->hooks.user);
    if (!s->swimming || s->stopping)
        return;
    double now = s->hooks.now ? s->hooks.now(s->hooks.user) : s->last_control;
    s->control_at = s->cycle_since = now;
    if (s->set.reference)
        swim_board_session_send_reference(s, now, s->ref_sent);
    else if (s->gaits_sent)
        swim_host_link_send_gait(&s->link, s->next1, s->next2);
}

static void on_cycle(void *user, const swim_link_cycle *c)
{
    swim_board_session *s = user;
    if (s->swimming) {
        unsigned long frame = swim_link_cycle_len(c) + 6u;
        double first = s->n_bytes >= frame ? s->byte_t[(s->n_bytes - frame) % 64] : s->rx_t;
        swim_servo_record_cycle(&s->record, c, first, s->rx_t);
    }
    if (s->hooks.cycle)
        s->hooks.cycle(s->hooks.user, c);
}

static void on_fail(void *user, swim_stop_reason reason, const char *text)
{
    swim_board_session *s = user;
    if (!s->out->failure[0])
        s->out->refused = s->link.refused;
    swim_outcome_fail(s->out, reason, "%s", text);
}

static void on_warn(void *user, const char *text)
{
    keep_warning(user, text);
}

static void on_event(void *user, swim_plant_event_kind kind)
{
    tell(user, kind, NULL);
}

void swim_board_session_init(swim_board_session *s, const swim_board_session_settings *set,
                             const swim_board_session_hooks *hooks, swim_plant_outcome *out,
                             double t0)
{
    memset(s, 0, sizeof *s);
    s->set = *set;
    s->hooks = *hooks;
    s->out = out;
    s->last_control = s->cycle_since = t0;
    swim_host_link_hooks h = {to_board, on_hello, on_restart, on_cycle, on_fail,
                              on_warn,  on_event, NULL,       s};
    swim_host_link_init(&s->link, &set->link, &h, t0);
    swim_servo_record_init(&s->record, set->baud);
}

void swim_board_session_free(swim_board_session *s)
{
    swim_servo_record_free(&s->record);
}

void swim_board_session_receive(swim_board_session *s, double t, uint8_t byte)
{
    s->rx_t = t;
    s->byte_t[s->n_bytes++ % 64] = t;
    swim_host_link_receive(&s->link, t, byte);
}

/* ---- control --------------------------------------------------------------- */

void swim_board_session_take_control(swim_board_session *s, double now)
{
    s->swimming = 1;
    s->control_at = s->cycle_since = s->last_control = now;
    /* a board waiting for the host says nothing, and that is no dead link:
     * its silence counts from here (a fleet's first robots wait while the
     * others connect) */
    swim_host_link *l = &s->link;
    l->last_byte = fmax(l->last_byte, now);
    l->last_new = fmax(l->last_new, now);
}

void swim_board_session_send_reference(swim_board_session *s, double now, double heading_ref)
{
    swim_host_link_send_reference(&s->link, heading_ref);
    s->ref_sent = heading_ref;
    s->ref_time = s->last_control = now;
}

void swim_board_session_send_gait(swim_board_session *s, double now, double omega1,
                                  double omega2, int when_now)
{
    if (when_now)
        swim_host_link_send_gait_now(&s->link, omega1, omega2);
    else
        swim_host_link_send_gait(&s->link, omega1, omega2);
    s->next1 = omega1;
    s->next2 = omega2;
    s->periods[s->gaits_sent++ % 2] = swim_gait_period(omega1, omega2);
    s->last_control = now;
}

void swim_board_session_stream(swim_board_session *s, double now, const swim_plant_guide *guide,
                               double x, double y)
{
    if (!s->swimming || s->stopping)
        return;
    double ref;
    if (s->set.reference && now - s->ref_time >= s->set.reference_interval - 1e-6) {
        if (guide && !isnan(x) && guide->reference(guide->user, x, y, &ref))
            swim_board_session_send_reference(s, now, ref);
        else
            swim_board_session_send_reference(s, now, s->ref_sent);
    }
    if (now - s->last_control >= s->set.keep_every - 1e-9) {
        swim_host_link_send(&s->link, SWIM_LINK_KEEP, NULL, 0);
        s->last_control = now;
    }
}

double swim_board_session_due(const swim_board_session *s)
{
    if (s->stopping)
        return s->link.stop_acked ? INFINITY : fmin(s->stop_next, s->stop_end);
    if (!s->swimming)
        return INFINITY;
    double due = s->last_control + s->set.keep_every;
    if (s->set.reference)
        due = fmin(due, s->ref_time + s->set.reference_interval);
    return due;
}

/* ---- the watch ------------------------------------------------------------- */

/* The longest cycle the board may be swimming: its table's slowest, or the
 * longer of the last two gaits it was given (it swims the last again when
 * the next is late). */
static double longest_cycle(const swim_board_session *s)
{
    if (s->set.reference || !s->gaits_sent)
        return s->set.longest_cycle;
    return s->gaits_sent > 1 ? fmax(s->periods[0], s->periods[1]) : s->periods[0];
}

static void watch_cycles(swim_board_session *s, double now)
{
    const swim_host_link *l = &s->link;
    double since = fmax(s->cycle_since, l->last_progress), limit = longest_cycle(s);
    if (now - since > limit + s->set.cycle_margin)
        swim_outcome_fail(s->out, SWIM_STOP_LINK_LOST, "no cycle reported by the board for %.3g "
                          "s at t = %.2f s while it swims (its longest cycle is %.3g s): it "
                          "stopped swimming, or the link lost its reports: %ld rejected, %u "
                          "repeats%s", now - since, now, limit, l->rejected_seen,
                          (unsigned)l->rx.repeats,
                          l->rx.repeats ? " (it sends the same seq again and again)" : "");
    else if (l->have_status && l->status.why != SWIM_LINK_IDLE_BOOT &&
             l->status.mode == SWIM_LINK_MODE_IDLE && now - s->control_at > s->set.status_grace)
        swim_outcome_fail(s->out, SWIM_STOP_LINK_LOST, "the board says it stopped by itself "
                          "(%s) at t = %.2f s", swim_host_link_idle_why(l->status.why), now);
}

void swim_board_session_watch(swim_board_session *s, double now, int asking)
{
    if (s->swimming && !s->stopping)
        watch_cycles(s, now);
    if (s->out->st == SWIM_OK)
        swim_host_link_watch(&s->link, now, asking);
}

/* ---- the end --------------------------------------------------------------- */

void swim_board_session_stop_begin(swim_board_session *s, double now)
{
    s->stopping = 1;
    s->stop_next = now;
    s->stop_end = now + s->set.stop_wait;
}

void swim_board_session_stop_tick(swim_board_session *s, double now)
{
    if (!s->stopping || s->link.stop_acked || now < s->stop_next || now >= s->stop_end)
        return;
    swim_host_link_send(&s->link, SWIM_LINK_STOP, NULL, 0);
    s->stop_next = now + s->set.stop_every;
}

int swim_board_session_stop_over(const swim_board_session *s, double now)
{
    return s->link.stop_acked || now >= s->stop_end;
}

void swim_board_session_stop_finish(swim_board_session *s)
{
    if (!s->link.stop_acked && s->link.hellos)
        swim_board_session_warn(s, "the board did not acknowledge STOP in %g s: check that the "
                                "robot has stopped (it stops by itself %u ms after the host's "
                                "last frame)", s->set.stop_wait,
                                (unsigned)s->link.hello.link_timeout_ms);
    swim_host_link_verdict(&s->link);
}

void swim_board_session_report(const swim_board_session *s, double t0, swim_report *r)
{
    swim_host_link_report(&s->link, r);
    swim_report_number(r, "board_restarts", s->link.restarts);
    swim_report_number(r, "stop_acknowledged", s->link.stop_acked);
    if (s->link.stop_acked)
        swim_report_number(r, "stop_acknowledged_s", s->link.stop_acked_at - t0);
}
