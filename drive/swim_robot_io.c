/* The live robot's I/O: the port and the tracker polled together, the
 * link's hooks, the reference streamed, and the safety checks that stop
 * the robot (a signal, a silent tracker, the fence, a dead link). */
#include <math.h>
#include <poll.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "swim_robot_state.h"

void swim_robot_fail(swim_live_robot *r, swim_stop_reason reason, const char *fmt, ...)
{
    if (r->failure[0])
        return; /* the first fault is the one that ended the run */
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(r->failure, sizeof r->failure, fmt, ap);
    va_end(ap);
    r->reason = reason;
    if (r->st == SWIM_OK)
        r->st = SWIM_ERR_IO;
}

void swim_robot_warn(swim_live_robot *r, const char *fmt, ...)
{
    char text[300];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    if (r->n_warnings < SWIM_ROBOT_WARNINGS)
        snprintf(r->warning[r->n_warnings++], sizeof r->warning[0], "%s", text);
    const swim_plant_events *e = &r->cfg.events;
    if (e->on_event) {
        swim_plant_event ev = {SWIM_EVENT_WARNING, swim_clock_now(&r->clock) - r->t0, 0, 0, text};
        e->on_event(e->user, &ev);
    }
}

static void to_board(void *user, const uint8_t *bytes, size_t n)
{
    swim_live_robot *r = user;
    if (swim_serial_write(r->port, bytes, n, 200) != SWIM_OK && !r->stopping)
        swim_robot_fail(r, SWIM_STOP_LINK_LOST, "the serial port takes no more bytes (the "
                        "cable, or the board's USB?)");
}

static void on_cycle(void *user, const swim_link_cycle *c)
{
    swim_live_robot *r = user;
    r->report = *c;
    r->fresh = 1;
    /* its cycle ended as the frame began: a frame's 10 bits a byte before */
    double frame = (SWIM_LINK_CYCLE_LEN + 6) * 10.0 / (double)r->cfg.link.baud;
    r->report_at = swim_clock_now(&r->clock) - frame;
}

/* A restart: the board is idle and counts from 0; it is told again. */
static void on_restart(void *user)
{
    swim_live_robot *r = user;
    r->expect = 1;
    r->fresh = 0;
    r->boundary = swim_clock_now(&r->clock);
    if (!r->swimming || r->stopping)
        return;
    if (r->cfg.drive.mode == SWIM_DRIVE_GAIT && r->sent_next)
        swim_host_link_send_gait(&r->link, r->next1, r->next2);
    else if (r->cfg.drive.mode == SWIM_DRIVE_REFERENCE)
        swim_robot_send_reference(r, r->ref_sent);
}

static void on_fail(void *user, swim_stop_reason reason, const char *text)
{
    swim_robot_fail(user, reason, "%s", text);
}

static void on_warn(void *user, const char *text)
{
    swim_robot_warn(user, "%s", text);
}

void swim_robot_link_init(swim_live_robot *r)
{
    swim_host_link_hooks h = {to_board, NULL, on_restart, on_cycle, on_fail, on_warn, NULL, r};
    swim_host_link_init(&r->link, &r->cfg.host, &h, swim_clock_now(&r->clock));
}

void swim_robot_send_reference(swim_live_robot *r, double ref)
{
    swim_host_link_send_reference(&r->link, ref);
    r->ref_sent = ref;
    r->ref_time = swim_clock_now(&r->clock);
}

void swim_robot_on_pose(void *user, const swim_pose_sample *p)
{
    swim_live_robot *r = user;
    const swim_tank_settings *k = &r->cfg.tank;
    if (r->swimming && !r->stopping &&
        !(p->x >= k->x_min && p->x <= k->x_max && p->y >= k->y_min && p->y <= k->y_max))
        swim_robot_fail(r, SWIM_STOP_OUT_OF_BOUNDS, "the robot at (%.3f, %.3f) m is outside the "
                        "tank's fence, x in [%g, %g], y in [%g, %g] m ([tank])", p->x, p->y,
                        k->x_min, k->x_max, k->y_min, k->y_max);
    const swim_observer *o = &r->cfg.samples;
    if (r->swimming && o->on_sample) {
        swim_sample s = {p->t - r->t0, p->x, p->y, p->theta, NAN, NAN, NAN, NAN, NAN, 0};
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
        swim_robot_fail(r, SWIM_STOP_INTERRUPTED, "interrupted at t = %.2f s: the robot is "
                        "stopped", now - r->t0);
    } else if (last && now - last->arrived > r->cfg.tracker.timeout) {
        swim_robot_fail(r, SWIM_STOP_TRACKER_LOST, "no pose from the tracker for %.2f s at t = "
                        "%.2f s ([tracker] timeout %g s): the robot is stopped",
                        now - last->arrived, now - r->t0, r->cfg.tracker.timeout);
    } else {
        swim_host_link_watch(&r->link, now, 1);
    }
}

/* Reference mode: the course's reference where the tracker has the robot
 * now, every reference_interval. */
static void stream_reference(swim_live_robot *r, double now)
{
    const swim_pose_sample *p = swim_pose_feed_last(r->feed);
    double ref;
    if (r->cfg.drive.mode != SWIM_DRIVE_REFERENCE || !r->swimming || r->stopping || !p ||
        now - r->ref_time < r->cfg.reference_interval)
        return;
    if (r->guide && r->guide->reference(r->guide->user, p->x, p->y, &ref))
        swim_robot_send_reference(r, ref);
    else
        swim_robot_send_reference(r, r->ref_sent);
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
            swim_host_link_receive(&r->link, t, buf[i]);
    }
    if (n < 0)
        swim_robot_fail(r, SWIM_STOP_LINK_LOST, "the serial port %s closed (the cable, or the "
                        "board's USB)", r->cfg.link.port);
    /* a source that ended falls silent: the tracker's timeout says so */
    swim_pose_feed_take(r->feed, swim_clock_now(&r->clock));
}

swim_status swim_robot_pump(swim_live_robot *r, int (*done)(const swim_live_robot *r), double until)
{
    for (;;) {
        if (r->st != SWIM_OK && !r->stopping)
            return r->st;
        double now = swim_clock_now(&r->clock);
        if ((done && done(r)) || now >= until)
            return r->stopping ? SWIM_OK : r->st;
        if (!r->stopping)
            check_safety(r, now);
        if (r->st != SWIM_OK && !r->stopping)
            return r->st;
        stream_reference(r, now);
        /* awake for what is due: the tracker's silence, a replay's pose, a
         * reference, and the link's watch every 0.1 s */
        double wake = fmin(until, now + 0.1);
        const swim_pose_sample *last = swim_pose_feed_last(r->feed);
        if (last && !r->stopping)
            wake = fmin(wake, fmax(now, last->arrived + r->cfg.tracker.timeout) + 1e-3);
        wake = fmin(wake, swim_pose_feed_due(r->feed));
        if (r->cfg.drive.mode == SWIM_DRIVE_REFERENCE && r->swimming && !r->stopping)
            wake = fmin(wake, r->ref_time + r->cfg.reference_interval);
        wait_io(r, now, wake);
    }
}
