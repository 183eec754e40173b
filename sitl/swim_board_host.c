/* The host's end of the board in the loop's wire. */
#include "swim_board_host.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "swim_geom.h"
#include "swim_table_data.h"

static void to_board(void *user, const uint8_t *bytes, size_t n)
{
    swim_board_host *h = user;
    for (size_t i = 0; i < n; i++)
        swim_board_send(h->board, bytes[i]);
}

static double board_time(void *user)
{
    return swim_board_now(((swim_board_host *)user)->board);
}

/* Every HELLO: the servo calibration the pulses are read with. */
static void on_hello(void *user, const swim_link_hello *hello)
{
    swim_board_host *h = user;
    swim_board_calibrate(h->board, hello->centre_us, hello->us_per_pi, hello->min_us,
                         hello->max_us);
}

/* A restart: the board counts its cycles from 0 again, and the cycle it
 * was swimming is lost (the session sends the course to it again). */
static void on_restart(void *user)
{
    swim_board_host *h = user;
    swim_board_forget_cycle(h->board);
    h->fresh = 0;
}

/* A CYCLE: kept to be matched with the cycle the pulses show; a board
 * that reports cycles its pulses do not show does not swim what it says. */
static void on_cycle(void *user, const swim_link_cycle *c)
{
    swim_board_host *h = user;
    h->report = *c;
    h->fresh = 1;
    long shown = swim_board_figures_of(h->board).cycles;
    if ((uint16_t)(c->cycle - (uint16_t)shown) > 2 && (uint16_t)(c->cycle - (uint16_t)shown) < 1000)
        swim_outcome_fail(h->out, SWIM_STOP_SERVO_MISMATCH, "the board reports its cycle %u "
                          "where its pulses show %ld: the servo does not do the gait it "
                          "reports (at t = %.2f s)", (unsigned)c->cycle, shown,
                          swim_board_now(h->board));
}

static void on_event(void *user, const swim_plant_event *e)
{
    const swim_plant_events *ev = &((swim_board_host *)user)->cfg->events;
    if (ev->on_event)
        ev->on_event(ev->user, e);
}

void swim_board_host_init(swim_board_host *h, const swim_sitl_config *cfg,
                          swim_plant_outcome *out)
{
    memset(h, 0, sizeof *h);
    h->cfg = cfg;
    h->out = out;
    swim_board_session_settings s;
    swim_board_session_settings_default(&s);
    s.link.identity = cfg->identity;
    s.link.check_robot = cfg->check_robot;
    s.link.check_table = cfg->check_table;
    s.link.hello_wait = cfg->hello_wait;
    s.link.link_silence = cfg->link_silence;
    s.link.frame_silence = cfg->frame_silence;
    s.link.ask_after = cfg->ask_after;
    s.reference = 1;
    s.reference_interval = cfg->reference_interval;
    s.stop_wait = cfg->stop_wait;
    if (cfg->map && cfg->map->grid.omega_min > 0)
        s.longest_cycle = 2 * M_PI / cfg->map->grid.omega_min;
    swim_board_session_hooks hooks = {to_board, board_time, on_hello, on_restart, on_cycle,
                                      on_event, h};
    swim_board_session_init(&h->session, &s, &hooks, out, 0);
    swim_watch_settings ws;
    swim_watch_settings_default(&ws, cfg->map, cfg->model.amplitude);
    swim_watch_init(&h->watch, &ws);
}

/* ---- what the core tells ---------------------------------------------------- */

static void byte_out(void *user, uint8_t byte)
{
    swim_board_host *h = user;
    swim_board_session_receive(&h->session, swim_board_now(h->board), byte);
}

/* A servo period: the reference from where the robot is now (the
 * guide's), or the last, when one is due. */
static void pulse(void *user, double t)
{
    swim_board_host *h = user;
    double x, y, theta;
    swim_board_pose(h->board, &x, &y, &theta);
    swim_board_session_stream(&h->session, t, h->guide, x, y);
}

static void cycle_end(void *user, const swim_board_cycle *c)
{
    swim_board_host *h = user;
    h->ended = *c;
    h->ended.truth.heading_ref = h->cycle_ref;
    h->cycle_ended = 1;
    h->cycle_ref = h->session.ref_sent; /* the next was decided on the reference it had */
}

swim_board_listener swim_board_host_listener(swim_board_host *h)
{
    return (swim_board_listener){byte_out, NULL, pulse, cycle_end, NULL, h};
}

void swim_board_host_attach(swim_board_host *h, swim_board *b)
{
    h->board = b;
}

/* ---- the cycles --------------------------------------------------------------- */

int swim_board_host_reported(const swim_board_host *h)
{
    return h->fresh && h->report.cycle == (uint16_t)swim_board_figures_of(h->board).cycles;
}

/* The watch on a cycle the board reported, against what the host saw. */
static void watch_cycle(swim_board_host *h, const swim_link_cycle *c)
{
    swim_watch_cycle w = {c->mode != SWIM_LINK_MODE_IDLE,
                          swim_table_omega_of_q15(c->omega1),
                          swim_table_omega_of_q15(c->omega2),
                          swim_table_angle_of_q15((int16_t)(uint16_t)((uint16_t)c->high -
                                                                      (uint16_t)c->low)),
                          h->ended.seen_range, h->ended.command_range};
    char why[400];
    swim_stop_reason r = swim_watch_cycle_seen(&h->watch, &w, why, sizeof why);
    if (r != SWIM_STOP_COMPLETED)
        swim_outcome_fail(h->out, r, "%s (at t = %.2f s)", why, swim_board_now(h->board));
}

swim_plant_cycle swim_board_host_take(swim_board_host *h, double sensor_error)
{
    swim_plant_cycle *c = &h->ended.truth;
    const swim_link_cycle *r = &h->report;
    if (swim_board_host_reported(h)) {
        h->fresh = 0;
        c->heading_meas = swim_table_angle_of_q15(r->mean);
        c->omega1 = swim_table_omega_of_q15(r->omega1);
        c->omega2 = swim_table_omega_of_q15(r->omega2);
        c->status = "firmware";
        if (++h->k > 1) { /* the first cycle's mean starts before the board's */
            double e = swim_wrap_angle(c->heading_meas - sensor_error - c->heading_true);
            h->err_sq += e * e;
            h->err_n++;
        }
        watch_cycle(h, r);
    } else {
        swim_host_link_cycle_lost(&h->session.link);
    }
    swim_board_event(h->board, SWIM_EVENT_LOAD, h->ended.busiest, 0);
    h->cycle_ended = 0;
    return *c;
}

double swim_board_host_mean_error(const swim_board_host *h)
{
    return h->err_n ? sqrt(h->err_sq / (double)h->err_n) : 0;
}
