/* The board in the loop as a plant: the board's core (simavr, its pins on
 * the full model, its wire) and the host's end of the wire, advanced from
 * one reported cycle to the next. */
#include "swim_sitl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "swim_board_host.h"

typedef struct {
    swim_sitl_config cfg;
    swim_plant_outcome out;         /* the first fault (the model's status, or SWIM_ERR_IO for a
                                     * fault and its line), the warnings */
    swim_board *board;
    swim_board_host host;
    double sensor_error;            /* rad: bias + this cycle's noise */
    double streaming_at;            /* the session took control then */
    double servo_centred_at;
    long polls;
    double wall0, wall;
} board_plant;

static double wall_clock(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void swim_sitl_config_default(swim_sitl_config *c)
{
    memset(c, 0, sizeof *c);
    c->max_rate = 5.8;
    c->centre_us = 1500;
    c->us_per_pi = 2000;
    c->min_us = 500;
    c->max_us = SWIM_SERVO_MAX_WIDTH * 1e6;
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
    board_plant *p = state;
    p->wall0 = wall_clock();
    return swim_board_power(p->board, start, 0);
}

/* A board that stops pulsing, or swims no cycle, or a link that stops
 * carrying, ends the run, not a hang; a board that has not said HELLO, or
 * has been quiet, is asked for one. */
static void watch_link(board_plant *p, double t)
{
    const swim_sitl_config *c = &p->cfg;
    swim_board_session *s = &p->host.session;
    const swim_host_link *l = &s->link;
    swim_board_figures f = swim_board_figures_of(p->board);
    double since = fmax(f.boundary_at, p->streaming_at);
    if (t - f.last_pulse > c->silence)
        swim_outcome_fail(&p->out, SWIM_STOP_FAILED, "the board has stopped: no servo pulse for "
                          "%.3g s at t = %.2f s", t - f.last_pulse, t);
    else if (l->hellos && t - l->last_byte <= c->link_silence && t - since > c->frame_silence)
        swim_outcome_fail(&p->out, SWIM_STOP_FAILED, "the board swims no cycle: its pulses have "
                          "shown none for %.3g s at t = %.2f s", t - since, t);
    else
        swim_board_session_watch(s, t, !s->stopping);
}

typedef enum { UNTIL_PULSE, UNTIL_CYCLE, UNTIL_REPORT, UNTIL_ACK, UNTIL_CENTRED } run_until;

/* Runs the board until what is awaited comes (or, for an ACK, until t_end);
 * SWIM_ERR_IO when it crashes, halts or a fault ends the run. */
static int awaited_came(const board_plant *p, run_until until, double t_end)
{
    const swim_board_host *h = &p->host;
    swim_board_figures f = swim_board_figures_of(p->board);
    int late = f.now >= t_end;
    switch (until) {
    case UNTIL_PULSE:
        return f.pulses > 0;
    case UNTIL_CYCLE:
        return h->cycle_ended;
    case UNTIL_REPORT:
        return swim_board_host_reported(h) || late;
    case UNTIL_ACK:
        return h->session.link.stop_acked || late;
    default:
        return f.centred_since >= 0 || late;
    }
}

static swim_status run_board(board_plant *p, run_until until, double t_end)
{
    for (;;) {
        if (p->out.st != SWIM_OK)
            return p->out.st;
        if (awaited_came(p, until, t_end))
            return SWIM_OK;
        if (swim_board_step(p->board) != SWIM_OK)
            return p->out.st;
        if (++p->polls % 1024 == 0 && (until == UNTIL_PULSE || until == UNTIL_CYCLE))
            watch_link(p, swim_board_now(p->board));
    }
}

static swim_status board_advance(void *state, const swim_plant_command *cmd,
                                 swim_plant_cycle *out)
{
    board_plant *p = state;
    swim_board_host *h = &p->host;
    p->sensor_error = cmd->sensor_bias + cmd->sensor_noise;
    swim_board_set_sensor_error(p->board, p->sensor_error);
    h->guide = cmd->guide;
    swim_status st = SWIM_OK;
    if (!h->session.swimming) { /* the first pulse says the program runs: the stream starts */
        st = run_board(p, UNTIL_PULSE, 0);
        p->streaming_at = swim_board_now(p->board);
        if (st == SWIM_OK)
            swim_board_session_take_control(&h->session, p->streaming_at);
        h->cycle_ref = cmd->heading_ref;
    }
    if (st == SWIM_OK) {
        swim_board_session_send_reference(&h->session, swim_board_now(p->board),
                                          cmd->heading_ref);
        st = run_board(p, UNTIL_CYCLE, 0);
    }
    /* its report comes before the pulses show the cycle's end, as a rule:
     * a little longer is waited for, then the cycle stands as it was seen */
    swim_board_figures f = swim_board_figures_of(p->board);
    if (st == SWIM_OK)
        st = run_board(p, UNTIL_REPORT, f.boundary_at + 2.5 * f.servo_period);
    swim_plant_cycle c = {0};
    if (st == SWIM_OK)
        c = swim_board_host_take(h, p->sensor_error);
    p->wall = wall_clock() - p->wall0;
    if (st != SWIM_OK || (st = p->out.st) != SWIM_OK)
        return st;
    *out = c;
    return SWIM_OK;
}

static double board_time(const void *state)
{
    return swim_board_figures_of(((const board_plant *)state)->board).servo_t;
}

/* STOP, repeated until the board acknowledges it, for stop_wait at most. */
static void board_stop(void *state)
{
    board_plant *p = state;
    swim_board_session *s = &p->host.session;
    if (!swim_board_figures_of(p->board).powered || s->stopping)
        return;
    swim_board *b = p->board;
    swim_board_session_stop_begin(s, swim_board_now(b));
    while (!swim_board_session_stop_over(s, swim_board_now(b)) && p->out.st == SWIM_OK) {
        swim_board_session_stop_tick(s, swim_board_now(b));
        run_board(p, UNTIL_ACK, fmin(s->stop_next, s->stop_end));
    }
    if (s->link.stop_acked && p->out.st == SWIM_OK) /* and the pulse that centres the servo */
        run_board(p, UNTIL_CENTRED, swim_board_now(b) + 0.1);
    p->servo_centred_at = swim_board_figures_of(b).centred_since;
    swim_board_session_stop_finish(s);
}

static void board_report(const void *state, swim_report *r)
{
    const board_plant *p = state;
    swim_board_figures f = swim_board_figures_of(p->board);
    swim_report_number(r, "firmware_cycles", (double)f.avr_cycles);
    swim_report_number(r, "firmware_ticks", (double)f.ticks);
    swim_report_number(r, "firmware_pulses", (double)f.pulses);
    swim_report_number(r, "firmware_max_tick_cycles", (double)f.max_tick_cycles);
    double budget = (double)lround(f.servo_period * SWIM_BOARD_HZ);
    swim_report_number(r, "firmware_tick_budget_cycles", budget);
    swim_report_number(r, "firmware_max_tick_load", budget > 0 ? f.max_tick_cycles / budget : 0);
    swim_report_number(r, "firmware_mean_error_rms_deg",
                       swim_board_host_mean_error(&p->host) * 180 / M_PI);
    swim_board_session_report(&p->host.session, 0, r);
    if (p->servo_centred_at >= 0)
        swim_report_number(r, "servo_centred_s", p->servo_centred_at);
    swim_outcome_report_warnings(&p->out, r);
    if (p->wall > 0)
        swim_report_number(r, "realtime_factor", f.servo_t / p->wall);
}

static const char *board_failure(const void *state, swim_stop_reason *reason)
{
    return swim_outcome_failure(&((const board_plant *)state)->out, reason);
}

static void board_free(void *state)
{
    board_plant *p = state;
    if (!p)
        return;
    swim_board_free(p->board);
    swim_board_session_free(&p->host.session);
    free(p);
}

static const struct swim_servo_record *board_record(const void *state, double *epoch)
{
    *epoch = 0; /* the session's clock is the board's, which the model's is */
    return &((const board_plant *)state)->host.session.record;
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
    .record = board_record,
};

swim_status swim_sitl_new(const swim_sitl_config *cfg, swim_plant **out)
{
    void *state;
    swim_status st = swim_plant_create(&swim_plant_board, sizeof(board_plant), out, &state);
    if (st != SWIM_OK)
        return st;
    board_plant *p = state;
    p->cfg = *cfg;
    p->servo_centred_at = -1;
    swim_board_host_init(&p->host, &p->cfg, &p->out);
    swim_board_listener l = swim_board_host_listener(&p->host);
    if (!(p->board = swim_board_new(&p->cfg, &p->out, &l))) {
        swim_plant_free(*out);
        *out = NULL;
        return SWIM_ERR_NOMEM;
    }
    swim_board_host_attach(&p->host, p->board);
    return SWIM_OK;
}
