/* The live robot's I/O: the port and the tracker polled together, the
 * session's hooks, and the safety checks that stop the robot (a signal,
 * a silent tracker, poses that cannot be right, the fence, a dead link). */
#include <math.h>
#include <poll.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "swim_live_robot_state.h"

void swim_live_fail(swim_live_robot *r, swim_stop_reason reason, const char *fmt, ...)
{
    char text[400];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    swim_outcome_fail(&r->out, reason, "%s", text);
}

static void to_board(void *user, const uint8_t *bytes, size_t n)
{
    swim_live_robot *r = user;
    if (swim_serial_write(r->port, bytes, n, 200) != SWIM_OK && !r->session.stopping)
        swim_live_fail(r, SWIM_STOP_LINK_LOST, "the serial port takes no more bytes (the "
                        "cable, or the board's USB?)");
}

static double event_time(void *user)
{
    const swim_live_robot *r = user;
    return swim_clock_now(&r->clock) - r->t0;
}

static void on_cycle(void *user, const swim_link_cycle *c)
{
    swim_live_robot *r = user;
    r->report = *c;
    r->fresh = 1;
    /* its cycle ended as the frame began: a frame's 10 bits a byte before */
    double frame = (swim_link_cycle_len(c) + 6) * 10.0 / (double)r->cfg.link.baud;
    r->report_at = swim_clock_now(&r->clock) - frame;
}

/* A restart: the board is idle and counts from 0 (the session tells it
 * its course again). */
static void on_restart(void *user)
{
    swim_live_robot *r = user;
    r->expect = 1;
    r->fresh = 0;
    r->last_boundary = swim_clock_now(&r->clock);
}

static void on_event(void *user, const swim_plant_event *e)
{
    const swim_plant_events *ev = &((swim_live_robot *)user)->cfg.events;
    if (ev->on_event && e->kind == SWIM_EVENT_WARNING)
        ev->on_event(ev->user, e);
}

void swim_live_session_init(swim_live_robot *r)
{
    const swim_live_config *c = &r->cfg;
    swim_board_session_settings s;
    swim_board_session_settings_default(&s);
    s.link = c->host;
    s.reference = c->drive.mode == SWIM_DRIVE_REFERENCE;
    s.reference_interval = c->reference_interval;
    s.stop_wait = c->drive.stop_wait;
    s.baud = c->link.baud;
    if (c->longest_cycle > 0)
        s.longest_cycle = c->longest_cycle;
    /* a clock run faster than the wall makes the wall's pauses longer */
    s.cycle_margin = fmax(1.0, 0.3 * c->drive.time_scale);
    swim_board_session_hooks h = {to_board, event_time, NULL, on_restart, on_cycle, on_event, r};
    swim_board_session_init(&r->session, &s, &h, &r->out, swim_clock_now(&r->clock));
}

int swim_live_in_fence(const swim_live_robot *r, double x, double y)
{
    const swim_tank_settings *k = &r->cfg.tank;
    return x >= k->x_min && x <= k->x_max && y >= k->y_min && y <= k->y_max;
}

/* Poses the robot cannot have swum: faster than [tracker] max_speed over
 * half a second (a tracker in mm read as m, a marker that jumped), or a
 * theta that turns faster than max_turn_rate_deg (degrees read as
 * radians). */
static void check_plausible(swim_live_robot *r)
{
    const swim_tracker_settings *k = &r->cfg.tracker;
    double speed, turn;
    swim_pose_feed_motion(r->feed, 0.5, 0.1, &speed, &turn);
    if (speed > k->max_speed)
        swim_live_fail(r, SWIM_STOP_TRACKER_IMPLAUSIBLE, "the tracker's poses move the robot at "
                        "%.3g m/s (at most %g, [tracker] max_speed; it swims 0.06): a tracker in "
                        "mm read as m ([tracker] units = mm), or a marker that jumped; the robot "
                        "is stopped", speed, k->max_speed);
    else if (turn > k->max_turn_rate)
        swim_live_fail(r, SWIM_STOP_TRACKER_IMPLAUSIBLE, "the tracker's theta turns at %.0f "
                        "deg/s (at most %.0f, [tracker] max_turn_rate_deg): theta in degrees "
                        "read as radians (it must be in rad), or a marker that jumped; the robot "
                        "is stopped", turn * 180 / M_PI, k->max_turn_rate * 180 / M_PI);
}

void swim_live_on_pose(void *user, const swim_pose_sample *p)
{
    swim_live_robot *r = user;
    int swimming = r->session.swimming && !r->session.stopping;
    if (!r->session.stopping)
        check_plausible(r);
    if (swimming && !swim_live_in_fence(r, p->x, p->y)) {
        const swim_tank_settings *k = &r->cfg.tank;
        swim_live_fail(r, SWIM_STOP_OUT_OF_BOUNDS, "the robot at (%.3f, %.3f) m is outside the "
                        "tank's fence, x in [%g, %g], y in [%g, %g] m ([tank])", p->x, p->y,
                        k->x_min, k->x_max, k->y_min, k->y_max);
    }
    const swim_observer *o = &r->cfg.samples;
    if (r->session.swimming && o->on_sample) {
        swim_sample s = {p->t - r->t0, p->x, p->y, p->theta, NAN, p->phi, NAN, NAN, NAN, 0};
        o->on_sample(o->user, &s);
    }
    if (r->cfg.poses.on_pose)
        r->cfg.poses.on_pose(r->cfg.poses.user, p);
}

/* What stops the robot, now. */
static void check_safety(swim_live_robot *r, double now)
{
    const swim_pose_sample *last = swim_pose_feed_last(r->feed);
    if (r->cfg.interrupted && *r->cfg.interrupted) {
        r->interrupted_unix = swim_clock_unix_now();
        swim_live_fail(r, SWIM_STOP_INTERRUPTED, "interrupted at t = %.2f s: the robot is "
                        "stopped", r->session.swimming ? now - r->t0 : 0);
    } else if (last && now - last->arrived > r->cfg.tracker.timeout) {
        swim_live_fail(r, SWIM_STOP_TRACKER_LOST, "no pose from the tracker for %.2f s at t = "
                        "%.2f s ([tracker] timeout %g s): the robot is stopped",
                        now - last->arrived, now - r->t0, r->cfg.tracker.timeout);
    } else {
        swim_board_session_watch(&r->session, now, 1);
    }
}

/* Waits for the port or the tracker, until the clock reaches wake. */
static void wait_io(swim_live_robot *r, double now, double wake)
{
    struct pollfd p[2] = {{swim_serial_fd(r->port), POLLIN, 0},
                          {swim_pose_feed_fd(r->feed), POLLIN, 0}};
    int nfds = p[1].fd >= 0 ? 2 : 1;
    double span = swim_clock_wall_span(&r->clock, fmax(0, wake - now));
    poll(p, (nfds_t)nfds, (int)ceil(fmin(span, 1.0) * 1000));
    uint8_t buf[256];
    long n;
    while ((n = swim_serial_read(r->port, buf, sizeof buf)) > 0) {
        double t = swim_clock_now(&r->clock);
        for (long i = 0; i < n; i++)
            swim_board_session_receive(&r->session, t, buf[i]);
    }
    if (n < 0)
        swim_live_fail(r, SWIM_STOP_LINK_LOST, "the serial port %s closed (the cable, or the "
                        "board's USB)", r->cfg.link.port);
    /* a source that ended falls silent: the tracker's timeout says so */
    swim_pose_feed_take(r->feed, swim_clock_now(&r->clock));
}

swim_status swim_live_pump(swim_live_robot *r, int (*done)(const swim_live_robot *r), double until)
{
    swim_board_session *s = &r->session;
    for (;;) {
        if (r->out.st != SWIM_OK && !s->stopping)
            return r->out.st;
        double now = swim_clock_now(&r->clock);
        if ((done && done(r)) || now >= until)
            return s->stopping ? SWIM_OK : r->out.st;
        if (!s->stopping)
            check_safety(r, now);
        if (r->out.st != SWIM_OK && !s->stopping)
            return r->out.st;
        const swim_pose_sample *last = swim_pose_feed_last(r->feed);
        swim_board_session_stream(s, now, r->guide, last ? last->x : NAN, last ? last->y : NAN);
        swim_board_session_stop_tick(s, now);
        /* awake for what is due: the tracker's silence, a replay's pose, the
         * session's frames, and the watch every 0.1 s */
        double wake = fmin(until, now + 0.1);
        if (last && !s->stopping)
            wake = fmin(wake, fmax(now, last->arrived + r->cfg.tracker.timeout) + 1e-3);
        wake = fmin(wake, swim_pose_feed_due(r->feed));
        wake = fmin(wake, swim_board_session_due(s));
        wait_io(r, now, wake);
    }
}
