/* The board's link: the host's session (ctrl/swim_board_session.c) on the
 * board's UART, through the link's damage and faults; the board's side of
 * what the host hears (calibration, restarts, cycles matched with the
 * pulses, the watch). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "swim_board.h"
#include "swim_geom.h"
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

void swim_board_link_flush(swim_board *b)
{
    double t = swim_board_now(b);
    uint8_t byte;
    while (swim_link_pipe_pop(&b->to_board, t, &byte)) {
        avr_raise_irq(b->uart_in, byte);
        if (b->heard)
            b->heard(b, byte);
    }
    while (swim_link_pipe_pop(&b->to_host, t, &byte))
        b->uart_out(b, byte);
}

void swim_board_link_in(swim_board *b, uint8_t value)
{
    int byte = swim_board_through_link(b, value, 1);
    if (byte >= 0)
        swim_link_pipe_push(&b->to_board, (uint8_t)byte, swim_board_now(b));
    swim_board_link_flush(b);
}

void swim_board_link_out(swim_board *b, uint8_t value)
{
    int byte = swim_board_through_link(b, value, 0);
    if (byte >= 0)
        swim_link_pipe_push(&b->to_host, (uint8_t)byte, swim_board_now(b));
    swim_board_link_flush(b);
}

static void to_board(void *user, const uint8_t *bytes, size_t n)
{
    for (size_t i = 0; i < n; i++)
        swim_board_link_in(user, bytes[i]);
}

static double board_time(void *user)
{
    return swim_board_now(user);
}

void swim_board_stream(swim_board *b, double t)
{
    double st[SWIM_S_COUNT];
    swim_sim_state_si(&b->sim, st);
    swim_board_session_stream(&b->session, t, b->guide, st[SWIM_S_X], st[SWIM_S_Y]);
}

/* Every HELLO: the servo calibration the pulses are read with. */
static void on_hello(void *user, const swim_link_hello *h)
{
    swim_board *b = user;
    b->centre_us = h->centre_us;
    b->us_per_pi = h->us_per_pi;
    b->min_us = h->min_us;
    b->max_us = h->max_us;
}

/* A restart: the board counts its cycles from 0 again, and the cycle it
 * was swimming is lost (the session sends the course to it again). */
static void on_restart(void *user)
{
    swim_board *b = user;
    b->pulse_cycles = 0;
    b->cycle_t0 = -1;
    b->last_sign = 0;
    b->fresh = 0;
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
        swim_outcome_fail(&b->out, r, "%s (at t = %.2f s)", why, swim_board_now(b));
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
        swim_host_link_cycle_lost(&b->session.link);
    }
    swim_board_event(b, SWIM_EVENT_LOAD, b->busiest, 0);
}

/* A CYCLE: kept to be matched with the cycle the pulses show; a board
 * that reports cycles its pulses do not show does not swim what it says. */
static void on_cycle(void *user, const swim_link_cycle *c)
{
    swim_board *b = user;
    b->report = *c;
    b->fresh = 1;
    if ((uint16_t)(c->cycle - (uint16_t)b->pulse_cycles) > 2 &&
        (uint16_t)(c->cycle - (uint16_t)b->pulse_cycles) < 1000)
        swim_outcome_fail(&b->out, SWIM_STOP_SERVO_MISMATCH, "the board reports its cycle %u "
                          "where its pulses show %ld: the servo does not do the gait it "
                          "reports (at t = %.2f s)", (unsigned)c->cycle, b->pulse_cycles,
                          swim_board_now(b));
}

static void on_event(void *user, const swim_plant_event *e)
{
    const swim_plant_events *ev = &((swim_board *)user)->cfg.events;
    if (ev->on_event)
        ev->on_event(ev->user, e);
}

void swim_board_link_init(swim_board *b)
{
    const swim_sitl_config *c = &b->cfg;
    swim_board_session_settings s;
    swim_board_session_settings_default(&s);
    s.link.identity = c->identity;
    s.link.check_robot = c->check_robot;
    s.link.check_table = c->check_table;
    s.link.hello_wait = c->hello_wait;
    s.link.link_silence = c->link_silence;
    s.link.frame_silence = c->frame_silence;
    s.link.ask_after = c->ask_after;
    s.reference = 1;
    s.reference_interval = c->reference_interval;
    s.stop_wait = c->stop_wait;
    if (c->map && c->map->grid.omega_min > 0)
        s.longest_cycle = 2 * M_PI / c->map->grid.omega_min;
    swim_board_session_hooks h = {to_board, board_time, on_hello, on_restart, on_cycle,
                                  on_event, b};
    swim_board_session_init(&b->session, &s, &h, &b->out, 0);
}

void swim_board_to_host(swim_board *b, uint8_t byte)
{
    swim_board_session_receive(&b->session, swim_board_now(b), byte);
}
