/* The host's end of the board's link: frames sent and received through
 * the link's damage and faults, the board's HELLO (identity, calibration,
 * restarts), its cycles (lost ones counted), the STOP's acknowledgement,
 * and the link's health. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "swim_board.h"
#include "swim_geom.h"
#include "swim_identity.h"
#include "swim_table_data.h"

int swim_board_through_link(swim_board *b, uint8_t byte, int to_board)
{
    const swim_faults *f = &b->cfg.faults;
    double t = swim_board_now(b);
    int cut = f->link_cut == SWIM_CUT_BOTH || (f->link_cut == SWIM_CUT_TO_BOARD) == to_board;
    if (cut && swim_faults_during(t, f->link_cut_at, f->link_cut_for))
        return -1;
    int burst = swim_faults_during(t, f->link_burst_at, f->link_burst_for);
    if (burst || (b->cfg.link_corruption > 0 &&
                  swim_rng_uniform(&b->damage) < b->cfg.link_corruption))
        return (uint8_t)(byte ^ (1u << (swim_rng_next(&b->damage) % 8)));
    return byte;
}

void swim_board_send(swim_board *b, uint8_t type, const uint8_t *payload, uint8_t len)
{
    swim_link_frame f = {type, b->seq++, len, {0}};
    if (len)
        memcpy(f.payload, payload, len);
    uint8_t bytes[SWIM_LINK_MAX_FRAME];
    uint8_t n = swim_link_encode(&f, bytes);
    for (uint8_t i = 0; i < n; i++) {
        int byte = swim_board_through_link(b, bytes[i], 1);
        if (byte >= 0)
            avr_raise_irq(b->uart_in, (uint32_t)byte);
    }
    b->frames_sent++;
}

void swim_board_send_reference(swim_board *b, double ref)
{
    uint8_t p[2];
    swim_link_put16(p, (uint16_t)swim_table_angle_q15(ref));
    swim_board_send(b, SWIM_LINK_REF, p, 2);
    b->ref_sent = ref;
    b->ref_time = swim_board_now(b);
}

void swim_board_refresh_reference(swim_board *b)
{
    double st[SWIM_S_COUNT], ref;
    swim_sim_state_si(&b->sim, st);
    const swim_plant_guide *g = b->guide;
    if (g && g->reference(g->user, st[SWIM_S_X], st[SWIM_S_Y], &ref))
        swim_board_send_reference(b, ref);
    else
        swim_board_send_reference(b, b->ref_sent);
}

static const char *cause_name(uint8_t cause)
{
    return cause & SWIM_LINK_RESET_WATCHDOG   ? "the watchdog"
           : cause & SWIM_LINK_RESET_BROWNOUT ? "a brown-out"
           : cause & SWIM_LINK_RESET_EXTERNAL ? "its reset pin"
           : cause & SWIM_LINK_RESET_POWER    ? "power-on"
                                              : "an unknown cause";
}

/* Its identity against the one asked for, in the parts asked. */
static void check_identity(swim_board *b, uint64_t said)
{
    const swim_sitl_config *c = &b->cfg;
    int robot = swim_identity_robot_part(said) == swim_identity_robot_part(c->identity);
    int table = swim_identity_table_part(said) == swim_identity_table_part(c->identity);
    if ((c->check_robot && !robot) || (c->check_table && !table)) {
        char was[64], want[64];
        swim_identity_text(said, was, sizeof was);
        swim_identity_text(c->identity, want, sizeof want);
        swim_board_fail(b, SWIM_STOP_FAILED, "the board says it was made for %s; the "
                        "scenario's is %s", was, want);
    }
}

/* A HELLO: the board's calibration and identity; after the first, unasked,
 * a restart: the run goes on with the repeat filter and the reference new. */
static void on_hello(swim_board *b, const swim_link_frame *f)
{
    swim_link_hello h;
    if (!swim_link_unpack_hello(f, &h))
        return;
    if (h.version != SWIM_LINK_VERSION) {
        swim_board_fail(b, SWIM_STOP_FAILED, "the board speaks link v%u, the host v%u",
                        h.version, SWIM_LINK_VERSION);
        return;
    }
    check_identity(b, swim_identity_from_bytes(h.identity));
    b->centre_us = h.centre_us;
    b->us_per_pi = h.us_per_pi;
    b->min_us = h.min_us;
    b->max_us = h.max_us;
    b->hello = h;
    if (b->hellos++ && !(h.flags & SWIM_LINK_HELLO_ANSWER)) {
        b->restarts++;
        swim_board_warn(b, "the board restarted at t = %.2f s (%s); the run goes on",
                        swim_board_now(b), cause_name(h.reset_cause));
        if (b->have_report) { /* its counts begin again */
            b->board_accepted += b->report.accepted;
            b->board_rejected += b->report.rejected;
            b->board_repeats += b->report.repeats;
            b->board_overruns += b->report.overruns;
            b->have_report = 0;
        }
        swim_link_forget(&b->rx);
        b->have_board_seq = 0;
        b->pulse_cycles = 0; /* its count of cycles begins again, its cycle is lost */
        b->cycle_t0 = -1;
        b->last_sign = 0;
        b->fresh = 0;
        if (b->streaming)
            swim_board_send_reference(b, b->ref_sent);
    }
}

/* The watch on a cycle the board reported, against what the host saw. */
static void watch_cycle(swim_board *b, const swim_link_cycle *c)
{
    swim_watch_cycle w = {c->mode != SWIM_LINK_MODE_IDLE,
                          swim_table_omega_of_q15(c->omega1),
                          swim_table_omega_of_q15(c->omega2),
                          swim_table_angle_of_q15((int16_t)(uint16_t)((uint16_t)c->high -
                                                                      (uint16_t)c->low)),
                          b->seen_range, b->command_range};
    char why[400];
    swim_stop_reason r = swim_watch_cycle_seen(&b->watch, &w, why, sizeof why);
    if (r != SWIM_STOP_COMPLETED)
        swim_board_fail(b, r, "%s (at t = %.2f s)", why, swim_board_now(b));
}

void swim_board_match_report(swim_board *b)
{
    swim_plant_cycle *c = &b->cycle;
    const swim_link_cycle *r = &b->report;
    if (b->fresh && r->cycle == (uint16_t)b->pulse_cycles) {
        b->fresh = 0;
        c->heading_meas = swim_table_angle_of_q15(r->mean);
        c->omega1 = swim_table_omega_of_q15(r->omega1);
        c->omega2 = swim_table_omega_of_q15(r->omega2);
        c->status = "firmware";
        if (++b->k > 1) { /* the first cycle's mean starts before the board's */
            double e = swim_wrap_angle(c->heading_meas - b->sensor_error - c->heading_true);
            b->err_sq += e * e;
            b->err_n++;
        }
        watch_cycle(b, r);
    } else {
        b->cycles_lost++;
        swim_board_event(b, SWIM_EVENT_FRAME_LOST, 0, 0);
    }
    swim_board_event(b, SWIM_EVENT_LOAD, b->busiest, 0);
}

/* A CYCLE: kept to be matched with the cycle the pulses show; a board
 * that reports cycles its pulses do not show does not swim what it says. */
static void on_cycle(swim_board *b, const swim_link_cycle *c)
{
    b->report = *c;
    b->have_report = b->fresh = 1;
    if ((uint16_t)(c->cycle - (uint16_t)b->pulse_cycles) > 2 &&
        (uint16_t)(c->cycle - (uint16_t)b->pulse_cycles) < 1000)
        swim_board_fail(b, SWIM_STOP_SERVO_MISMATCH, "the board reports its cycle %u where its "
                        "pulses show %ld: the servo does not do the gait it reports (at t = "
                        "%.2f s)", (unsigned)c->cycle, b->pulse_cycles, swim_board_now(b));
}

/* The board's seq, for the frames to the host it lost on the way. */
static void count_lost(swim_board *b, uint8_t seq)
{
    if (b->have_board_seq) {
        unsigned gap = (uint8_t)(seq - b->board_seq - 1);
        b->frames_lost += gap < 128 ? gap : 0;
        for (unsigned i = 0; i < gap && i < 128; i++)
            swim_board_event(b, SWIM_EVENT_FRAME_LOST, 0, 0);
    }
    b->have_board_seq = 1;
    b->board_seq = seq;
}

void swim_board_take_frames(swim_board *b)
{
    swim_link_frame f;
    while (swim_link_pop(&b->rx, &f)) {
        b->last_new = swim_board_now(b);
        b->frames_received++;
        if (f.type == SWIM_LINK_HELLO) /* a restart begins its seq again */
            on_hello(b, &f);
        count_lost(b, f.seq);
        swim_link_cycle c;
        if (f.type == SWIM_LINK_CYCLE && swim_link_unpack_cycle(&f, &c))
            on_cycle(b, &c);
        else if (f.type == SWIM_LINK_ACK && f.len >= 2 && f.payload[0] == SWIM_LINK_STOP) {
            b->stop_acked = 1;
            b->stop_acked_at = swim_board_now(b);
        }
    }
    for (; b->rejected_seen < b->rx.rejected; b->rejected_seen++)
        swim_board_event(b, SWIM_EVENT_FRAME_REJECTED, 0, 0);
}

void swim_board_uart_byte(struct avr_irq_t *irq, uint32_t value, void *param)
{
    (void)irq;
    swim_board *b = param;
    int byte = swim_board_through_link(b, (uint8_t)value, 0);
    if (byte < 0)
        return;
    b->last_byte = swim_board_now(b);
    swim_link_push(&b->rx, (uint8_t)byte);
    swim_board_take_frames(b);
}

/* ---- the link's health ----------------------------------------------------- */

typedef struct {
    double to_host, to_board;       /* shares lost */
} health;

static health link_health(const swim_board *b)
{
    health h = {0, 0};
    /* a frame damaged on the way is a gap in the board's seq, as a lost one */
    long seen = b->frames_received + b->frames_lost;
    if (seen > 0)
        h.to_host = (double)b->frames_lost / (double)seen;
    long accepted = b->board_accepted + (b->have_report ? b->report.accepted : 0);
    if ((b->have_report || b->board_accepted) && b->frames_sent > 0)
        h.to_board = fmax(0, 1 - (double)accepted / (double)b->frames_sent);
    return h;
}

void swim_board_link_report(const swim_board *b, swim_report *r)
{
    health h = link_health(b);
    swim_report_number(r, "frames_sent", (double)b->frames_sent);
    swim_report_number(r, "frames_received", (double)b->frames_received);
    swim_report_number(r, "frames_rejected", (double)b->rx.rejected);
    long rejected = b->board_rejected + (b->have_report ? b->report.rejected : 0);
    swim_report_number(r, "board_frames_rejected", (double)rejected);
    swim_report_begin(r, "link_health");
    swim_report_begin(r, "to_host");
    swim_report_number(r, "received", (double)b->frames_received);
    swim_report_number(r, "rejected", (double)b->rx.rejected);
    swim_report_number(r, "repeats", (double)b->rx.repeats);
    swim_report_number(r, "lost", (double)b->frames_lost);
    swim_report_number(r, "cycles_lost", (double)b->cycles_lost);
    swim_report_number(r, "loss", h.to_host);
    swim_report_end(r);
    swim_report_begin(r, "to_board");
    swim_report_number(r, "sent", (double)b->frames_sent);
    int now = b->have_report;
    swim_report_number(r, "accepted", (double)(b->board_accepted + (now ? b->report.accepted : 0)));
    swim_report_number(r, "rejected", (double)rejected);
    swim_report_number(r, "repeats", (double)(b->board_repeats + (now ? b->report.repeats : 0)));
    swim_report_number(r, "overruns", (double)(b->board_overruns + (now ? b->report.overruns : 0)));
    swim_report_number(r, "late_gaits", now ? b->report.late : 0);
    swim_report_number(r, "loss", h.to_board);
    swim_report_end(r);
    swim_report_end(r);
}

void swim_board_link_verdict(swim_board *b)
{
    health h = link_health(b);
    long found = b->frames_received + (long)b->rx.rejected;
    double rejected = found ? (double)b->rx.rejected / (double)found : 0;
    if (h.to_host > 0.05 || h.to_board > 0.05)
        swim_board_warn(b, "the link lost %.0f %% of the frames to the host and %.0f %% of those "
                        "to the board (link_health in summary.json): check its cable or radio",
                        100 * h.to_host, 100 * h.to_board);
    if (rejected > 0.05)
        swim_board_warn(b, "the host rejected %u of the frames it found (%.0f %%): the board "
                        "sends what is not a frame, or the line is noisy (link_health in "
                        "summary.json)", (unsigned)b->rx.rejected, 100 * rejected);
}
