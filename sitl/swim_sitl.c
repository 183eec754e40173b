/* The board in the loop as a plant: simavr, the sensor and the link
 * around the full model, advanced from one reported cycle to the next. */
#include "swim_board.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>


void swim_sitl_config_default(swim_sitl_config *c)
{
    memset(c, 0, sizeof *c);
    c->max_rate = 5.8;
    c->centre_us = 1500;
    c->us_per_pi = 2000;
    c->min_us = 500;
    c->max_us = 2500;
    c->phi_margin = 10 * M_PI / 180;
    c->reference_interval = 0.1;
    c->silence = 1.0;
    c->hello_wait = 30.0;
    c->link_silence = 3.0;
    c->frame_silence = 30.0;
    c->ask_after = 0.5;
    c->stop_wait = 1.0;
    swim_faults_default(&c->faults);
}

static swim_status board_start(void *state, swim_pose start)
{
    swim_board *b = state;
    b->wall0 = swim_board_wall_clock();
    return swim_board_power(b, start);
}

/* A board that stops pulsing, or swims no cycle, or a link that stops
 * carrying, ends the run, not a hang; a board that has not said HELLO, or
 * has been quiet, is asked for one. */
static void watch_link(swim_board *b, double t)
{
    const swim_sitl_config *c = &b->cfg;
    const swim_host_link *l = &b->session.link;
    double since = fmax(b->boundary_at, b->streaming_at);
    if (t - b->last_pulse > c->silence)
        swim_outcome_fail(&b->out, SWIM_STOP_FAILED, "the board has stopped: no servo pulse for "
                          "%.3g s at t = %.2f s", t - b->last_pulse, t);
    else if (l->hellos && t - l->last_byte <= c->link_silence && t - since > c->frame_silence)
        swim_outcome_fail(&b->out, SWIM_STOP_FAILED, "the board swims no cycle: its pulses have "
                          "shown none for %.3g s at t = %.2f s", t - since, t);
    else
        swim_board_session_watch(&b->session, t, !b->session.stopping);
}

typedef enum { UNTIL_PULSE, UNTIL_CYCLE, UNTIL_REPORT, UNTIL_ACK, UNTIL_CENTRED } run_until;

/* Runs the board until what is awaited comes (or, for an ACK, until t_end);
 * SWIM_ERR_IO when it crashes, halts or a fault ends the run. */
static swim_status run_board(swim_board *b, run_until until, double t_end)
{
    for (;;) {
        if (b->out.st != SWIM_OK)
            return b->out.st;
        int late = swim_board_now(b) >= t_end;
        int reported = b->fresh && b->report.cycle == (uint16_t)b->pulse_cycles;
        if ((until == UNTIL_PULSE && b->pulses) || (until == UNTIL_CYCLE && b->cycle_ended) ||
            (until == UNTIL_REPORT && (reported || late)) ||
            (until == UNTIL_ACK && (b->session.link.stop_acked || late)) ||
            (until == UNTIL_CENTRED && (b->centred_since >= 0 || late)))
            return SWIM_OK;
        if (swim_board_step(b) != SWIM_OK)
            return b->out.st;
        if (b->polls % 1024 == 0 && (until == UNTIL_PULSE || until == UNTIL_CYCLE))
            watch_link(b, swim_board_now(b));
    }
}

static swim_status board_advance(void *state, const swim_plant_command *cmd,
                                 swim_plant_cycle *out)
{
    swim_board *b = state;
    b->sensor_error = cmd->sensor_bias + cmd->sensor_noise;
    b->guide = cmd->guide;
    swim_status st = SWIM_OK;
    if (!b->session.swimming) { /* the first pulse says the program runs: the stream starts */
        st = run_board(b, UNTIL_PULSE, 0);
        b->streaming_at = swim_board_now(b);
        if (st == SWIM_OK)
            swim_board_session_take_control(&b->session, b->streaming_at);
        b->cycle_ref = cmd->heading_ref;
    }
    if (st == SWIM_OK) {
        swim_board_session_send_reference(&b->session, swim_board_now(b), cmd->heading_ref);
        st = run_board(b, UNTIL_CYCLE, 0);
    }
    /* its report comes before the pulses show the cycle's end, as a rule:
     * a little longer is waited for, then the cycle stands as it was seen */
    if (st == SWIM_OK)
        st = run_board(b, UNTIL_REPORT, b->boundary_at + 2.5 * b->servo.period);
    if (st == SWIM_OK)
        swim_board_match_report(b);
    b->wall = swim_board_wall_clock() - b->wall0;
    if (st != SWIM_OK || (st = b->out.st) != SWIM_OK)
        return st;
    *out = b->cycle;
    b->cycle_ended = 0;
    return SWIM_OK;
}

static double board_time(const void *state)
{
    return ((const swim_board *)state)->servo.t;
}

/* STOP, repeated until the board acknowledges it, for stop_wait at most. */
static void board_stop(void *state)
{
    swim_board *b = state;
    swim_board_session *s = &b->session;
    if (!b->avr || s->stopping)
        return;
    swim_board_session_stop_begin(s, swim_board_now(b));
    while (!swim_board_session_stop_over(s, swim_board_now(b)) && b->out.st == SWIM_OK) {
        swim_board_session_stop_tick(s, swim_board_now(b));
        run_board(b, UNTIL_ACK, fmin(s->stop_next, s->stop_end));
    }
    if (s->link.stop_acked && b->out.st == SWIM_OK) /* and the pulse that centres the servo */
        run_board(b, UNTIL_CENTRED, swim_board_now(b) + 0.1);
    b->servo_centred_at = b->centred_since;
    swim_board_session_stop_finish(s);
}

static void board_report(const void *state, swim_report *r)
{
    const swim_board *b = state;
    swim_report_number(r, "firmware_cycles", b->avr ? (double)b->avr->cycle : 0);
    swim_report_number(r, "firmware_ticks", (double)b->ticks);
    swim_report_number(r, "firmware_pulses", (double)b->pulses);
    swim_report_number(r, "firmware_max_tick_cycles", (double)b->max_tick_cycles);
    double budget = (double)lround(b->servo.period * SWIM_AVR_HZ);
    swim_report_number(r, "firmware_tick_budget_cycles", budget);
    swim_report_number(r, "firmware_max_tick_load", budget > 0 ? b->max_tick_cycles / budget : 0);
    double rms = b->err_n ? sqrt(b->err_sq / (double)b->err_n) : 0;
    swim_report_number(r, "firmware_mean_error_rms_deg", rms * 180 / M_PI);
    swim_board_session_report(&b->session, 0, r);
    if (b->servo_centred_at >= 0)
        swim_report_number(r, "servo_centred_s", b->servo_centred_at);
    swim_outcome_report_warnings(&b->out, r);
    if (b->wall > 0)
        swim_report_number(r, "realtime_factor", b->servo.t / b->wall);
}

static const char *board_failure(const void *state, swim_stop_reason *reason)
{
    return swim_outcome_failure(&((const swim_board *)state)->out, reason);
}

static void board_free(void *state)
{
    swim_board *b = state;
    if (!b)
        return;
    swim_board_release(b);
    free(b);
}

const swim_plant_type swim_plant_board = {
    .name = "board",
    .decides = 1,
    .start = board_start,
    .advance = board_advance,
    .time = board_time,
    .stop = board_stop,
    .report = board_report,
    .failure = board_failure,
    .free = board_free,
};

swim_status swim_sitl_new(const swim_sitl_config *cfg, swim_plant **out)
{
    void *state;
    swim_status st = swim_plant_create(&swim_plant_board, sizeof(swim_board), out, &state);
    if (st != SWIM_OK)
        return st;
    swim_board *b = state;
    swim_board_init(b, cfg, swim_board_to_host);
    swim_board_link_init(b);
    return SWIM_OK;
}
