/* The live robot as a plant: connecting (port, HELLO, the first pose),
 * each cycle in gait or reference mode, STOP, and its report. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "swim_geom.h"
#include "swim_identity.h"
#include "swim_robot_state.h"
#include "swim_table_data.h"

static void robot_free(void *state);

static double cpu_seconds(const struct rusage *u)
{
    return (double)u->ru_utime.tv_sec + 1e-6 * (double)u->ru_utime.tv_usec +
           (double)u->ru_stime.tv_sec + 1e-6 * (double)u->ru_stime.tv_usec;
}

static int has_hello(const swim_live_robot *r)
{
    return r->link.hellos > 0;
}

static int has_pose(const swim_live_robot *r)
{
    return swim_pose_feed_last(r->feed) != NULL;
}

/* The port, the board's HELLO (its identity checked by the link), the
 * tracker's first pose. */
static swim_status connect_all(swim_live_robot *r, char *why, size_t size)
{
    const swim_robot_config *c = &r->cfg;
    swim_status st = swim_serial_open(c->link.port, c->link.baud, &r->port, why, size);
    if (st != SWIM_OK)
        return st;
    swim_pose_hooks hooks = {swim_robot_on_pose, r};
    if ((st = swim_pose_feed_open(&c->tracker, &r->clock, &hooks, &r->feed, why, size)) != SWIM_OK)
        return st;
    swim_robot_link_init(r);
    /* a board just reset is silent through its bootloader: hello_wait */
    r->link.set.link_silence = fmax(c->host.link_silence, c->link.hello_wait + 1);
    double t = swim_clock_now(&r->clock);
    swim_robot_pump(r, has_hello, t + c->link.hello_wait);
    r->link.set.link_silence = c->host.link_silence;
    if (r->st == SWIM_OK && !has_hello(r)) {
        snprintf(why, size, "%s: the board said no HELLO in %g s ([link] hello_wait): is it "
                 "running a program make firmware built, at %ld baud?", c->link.port,
                 c->link.hello_wait, c->link.baud);
        return SWIM_ERR_IO;
    }
    if (r->st == SWIM_OK) {
        t = swim_clock_now(&r->clock);
        swim_robot_pump(r, has_pose, t + c->tracker.timeout + 2);
    }
    if (r->st != SWIM_OK) {
        snprintf(why, size, "%s", r->failure);
        return r->reason == SWIM_STOP_FAILED && has_hello(r) ? SWIM_ERR_INVALID : SWIM_ERR_IO;
    }
    if (!has_pose(r)) {
        char src[SWIM_PATH_MAX + 32];
        swim_tracker_source_text(&c->tracker, src, sizeof src);
        snprintf(why, size, "no pose from the tracker (%s) in %g s: is it sending t,x,y[,theta] "
                 "lines there?", src, c->tracker.timeout + 2);
        return SWIM_ERR_IO;
    }
    return SWIM_OK;
}

/* Gait mode's timing: at_start needs the pose of each boundary within
 * half the board's grace; auto listens to the tracker for a second and
 * goes a cycle ahead when its poses are older than that. */
static swim_decide_timing choose_timing(swim_live_robot *r)
{
    const swim_drive_settings *d = &r->cfg.drive;
    if (d->decide != SWIM_DECIDE_AUTO)
        return d->decide;
    const swim_link_hello *h = &r->link.hello;
    double half_grace = h->tick_hz ? 0.5 * h->grace_ticks / h->tick_hz : 0;
    swim_robot_pump(r, NULL, swim_clock_now(&r->clock) + 1.0);
    swim_pose_stats s;
    swim_pose_feed_stats(r->feed, &s);
    if (s.age_known)
        snprintf(r->timing_why, sizeof r->timing_why, "the tracker's poses are %.3f s old "
                 "(median), %s half the board's grace (%.3f s)", s.age_p50,
                 s.age_p50 > half_grace ? "over" : "within", half_grace);
    else
        snprintf(r->timing_why, sizeof r->timing_why, "the tracker's latency is unknown "
                 "([tracker] clock = tracker)");
    return s.age_known && s.age_p50 > half_grace ? SWIM_DECIDE_AHEAD : SWIM_DECIDE_AT_START;
}

static const swim_plant_type *type_of(const swim_drive_settings *d)
{
    return d->mode == SWIM_DRIVE_REFERENCE ? &swim_plant_robot_board
           : d->decide == SWIM_DECIDE_AHEAD ? &swim_plant_robot_ahead
                                            : &swim_plant_robot;
}

swim_status swim_robot_connect(const swim_robot_config *cfg, swim_plant **out,
                               swim_robot_found *found, char *why, size_t size)
{
    *out = NULL;
    swim_live_robot *r = calloc(1, sizeof *r);
    if (!r)
        return SWIM_ERR_NOMEM;
    r->cfg = *cfg;
    swim_clock_start(&r->clock, cfg->drive.time_scale);
    r->wall0 = swim_clock_unix_now();
    getrusage(RUSAGE_SELF, &r->ru0);
    swim_status st = connect_all(r, why, size);
    if (st != SWIM_OK) {
        robot_free(r);
        return st;
    }
    if (cfg->drive.mode == SWIM_DRIVE_GAIT)
        r->cfg.drive.decide = choose_timing(r);
    swim_robot_found *f = &r->found;
    f->hello = r->link.hello;
    f->backend = swim_serial_backend(r->port);
    f->backend_why = swim_serial_why(r->port);
    f->description = swim_serial_description(r->port);
    f->decide = r->cfg.drive.decide;
    f->decide_why = r->timing_why;
    swim_identity_text(swim_identity_from_bytes(r->link.hello.identity), r->board_id,
                       sizeof r->board_id);
    const swim_pose_sample *p = swim_pose_feed_last(r->feed);
    f->start_has_theta = !isnan(p->theta);
    f->start = (swim_pose){p->x, p->y, f->start_has_theta ? swim_wrap_angle(p->theta)
                                                            : cfg->start_heading};
    *found = *f;
    if (!(*out = swim_plant_make(type_of(&r->cfg.drive), r)))
        return SWIM_ERR_NOMEM;
    return SWIM_OK;
}

void swim_robot_listen(swim_plant *plant, double listen, swim_pose_stats *out)
{
    swim_live_robot *r = swim_plant_state(plant, swim_plant_type_of(plant));
    swim_robot_pump(r, NULL, swim_clock_now(&r->clock) + listen);
    swim_pose_feed_stats(r->feed, out);
}

static swim_status robot_start(void *state, swim_pose start)
{
    (void)start; /* where the tracker has it */
    swim_live_robot *r = state;
    r->t0 = r->boundary = swim_clock_now(&r->clock);
    r->swimming = 1;
    r->expect = 1;
    return r->st;
}

static int reported(const swim_live_robot *r)
{
    return r->fresh && (uint16_t)(r->report.cycle - r->expect) < 1000;
}

static int pose_after_report(const swim_live_robot *r)
{
    const swim_pose_sample *p = swim_pose_feed_last(r->feed);
    return p && p->t >= r->report_at;
}

/* A deadline's margin, s: how long before the board's deadline a frame
 * sent now arrives. */
static void keep_margin(swim_live_robot *r, double deadline)
{
    double margin = deadline - swim_clock_now(&r->clock);
    if (margin < 0)
        r->deadline_misses++;
    if (r->n_margin == r->cap_margin) {
        long cap = r->cap_margin ? 2 * r->cap_margin : 256;
        double *m = realloc(r->margin, sizeof(double) * (size_t)cap);
        if (!m)
            return; /* the margins are a figure: the run goes on without more */
        r->margin = m;
        r->cap_margin = cap;
    }
    r->margin[r->n_margin++] = margin;
}

/* The s a frame of n bytes takes on the wire. */
static double on_wire(const swim_live_robot *r, int n)
{
    return n * 10.0 / (double)r->cfg.link.baud;
}

/* Gait mode, at each cycle's start: its gait, which the board takes in
 * the cycle's first grace ticks (the first starts an idle board). */
static void send_gait_now(swim_live_robot *r, const swim_plant_command *cmd)
{
    uint8_t p[5];
    swim_link_put16(p, (uint16_t)swim_table_omega_q15(cmd->omega1));
    swim_link_put16(p + 2, (uint16_t)swim_table_omega_q15(cmd->omega2));
    p[4] = SWIM_LINK_GAIT_NOW;
    swim_host_link_send(&r->link, SWIM_LINK_GAIT, p, 5);
    r->next1 = cmd->omega1;
    r->next2 = cmd->omega2;
    double grace = r->link.hello.tick_hz ? (double)r->link.hello.grace_ticks / r->link.hello.tick_hz
                                         : 0;
    if (r->sent_next) /* the first starts the board whenever it comes */
        keep_margin(r, r->boundary + grace - on_wire(r, 11));
    r->sent_next = 1;
}

/* Gait mode, a cycle ahead: the gait of the cycle after the running one,
 * before the board's next boundary (the first: the running one too, which
 * starts the board at once). */
static void send_gaits_ahead(swim_live_robot *r, const swim_plant_command *cmd)
{
    if (!r->sent_next)
        swim_host_link_send_gait(&r->link, cmd->omega1, cmd->omega2);
    swim_host_link_send_gait(&r->link, cmd->next1, cmd->next2);
    r->next1 = cmd->next1;
    r->next2 = cmd->next2;
    r->sent_next = 1;
    keep_margin(r, r->boundary + swim_gait_period(cmd->omega1, cmd->omega2) - on_wire(r, 10));
}

/* The cycle the board reported, measured: the position at its boundary
 * from the poses around it, its mean heading. */
static void measure(swim_live_robot *r, const swim_plant_command *cmd, swim_plant_cycle *out)
{
    const swim_tracker_settings *k = &r->cfg.tracker;
    /* the pose at the boundary, waited for; at_start, no longer than half
     * the grace, so that the decision still makes it */
    double period = swim_gait_period(swim_table_omega_of_q15(r->report.omega1),
                                     swim_table_omega_of_q15(r->report.omega2));
    double wait = fmin(k->timeout, 0.5 * period);
    if (r->cfg.drive.mode == SWIM_DRIVE_GAIT && r->cfg.drive.decide == SWIM_DECIDE_AT_START &&
        r->link.hello.tick_hz)
        wait = fmin(wait, 0.5 * r->link.hello.grace_ticks / r->link.hello.tick_hz);
    swim_robot_pump(r, pose_after_report, r->report_at + wait);
    double x, y, heading = swim_table_angle_of_q15(r->report.mean), mean;
    const swim_pose_sample *last = swim_pose_feed_last(r->feed);
    if (!swim_pose_feed_position(r->feed, r->report_at, k->timeout, &x, &y)) {
        x = last->x;
        y = last->y;
    }
    if (r->cfg.drive.heading == SWIM_HEADING_TRACKER &&
        swim_pose_feed_mean_heading(r->feed, r->boundary, r->report_at, &mean))
        heading = mean;
    int weight = (uint16_t)(r->report.cycle - r->expect) + 1;
    *out = (swim_plant_cycle){.cycles = weight, .t = r->report_at - r->t0, .x = x, .y = y,
                              .x_seen = NAN, .y_seen = NAN, .current_x = NAN, .current_y = NAN,
                              .heading_meas = heading, .heading_true = heading,
                              .heading_ref = cmd->heading_ref,
                              .omega1 = swim_table_omega_of_q15(r->report.omega1),
                              .omega2 = swim_table_omega_of_q15(r->report.omega2),
                              .status = r->cfg.drive.mode == SWIM_DRIVE_GAIT ? "robot" : "board"};
    r->expect = (uint16_t)(r->report.cycle + 1);
    r->boundary = r->report_at;
    r->fresh = 0;
}

static swim_status robot_advance(void *state, const swim_plant_command *cmd,
                                 swim_plant_cycle *out)
{
    swim_live_robot *r = state;
    r->guide = cmd->guide;
    if (r->cfg.drive.mode == SWIM_DRIVE_REFERENCE)
        swim_robot_send_reference(r, cmd->heading_ref);
    else if (r->cfg.drive.decide == SWIM_DECIDE_AHEAD)
        send_gaits_ahead(r, cmd);
    else
        send_gait_now(r, cmd);
    swim_status st = swim_robot_pump(r, reported, INFINITY);
    if (st == SWIM_OK)
        measure(r, cmd, out);
    return r->st;
}

static double robot_time(const void *state)
{
    const swim_live_robot *r = state;
    return r->swimming ? swim_clock_now(&r->clock) - r->t0 : 0;
}

static int acknowledged(const swim_live_robot *r)
{
    return r->link.stop_acked;
}

/* STOP, repeated until the board acknowledges it, for stop_wait at most. */
static void robot_stop(void *state)
{
    swim_live_robot *r = state;
    if (!r->port || r->stopping)
        return;
    r->stopping = 1;
    double t_end = swim_clock_now(&r->clock) + r->cfg.drive.stop_wait;
    while (!r->link.stop_acked && swim_clock_now(&r->clock) < t_end) {
        swim_host_link_send(&r->link, SWIM_LINK_STOP, NULL, 0);
        swim_robot_pump(r, acknowledged, fmin(swim_clock_now(&r->clock) + 0.1, t_end));
    }
    if (!r->link.stop_acked)
        swim_robot_warn(r, "the board did not acknowledge STOP in %g s: check that the robot "
                        "has stopped (it stops by itself %u ms after the host's last frame)",
                        r->cfg.drive.stop_wait, (unsigned)r->link.hello.link_timeout_ms);
    swim_host_link_verdict(&r->link);
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    r->wall = swim_clock_unix_now() - r->wall0;
    r->cpu_share = r->wall > 0 ? (cpu_seconds(&ru) - cpu_seconds(&r->ru0)) / r->wall : 0;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The deadline margins' least and quantiles, s of the drive's clock. */
static void report_margins(const swim_live_robot *r, swim_report *rep)
{
    swim_report_number(rep, "deadline_misses", (double)r->deadline_misses);
    if (!r->n_margin)
        return;
    double *m = malloc(sizeof(double) * (size_t)r->n_margin);
    if (!m)
        return;
    memcpy(m, r->margin, sizeof(double) * (size_t)r->n_margin);
    qsort(m, (size_t)r->n_margin, sizeof(double), cmp_double);
    long n = r->n_margin;
    swim_report_begin(rep, "deadline_margin_s");
    swim_report_number(rep, "min", m[0]);
    swim_report_number(rep, "p05", m[(long)floor(0.05 * (double)(n - 1))]);
    swim_report_number(rep, "p50", m[(long)floor(0.5 * (double)(n - 1))]);
    swim_report_end(rep);
    free(m);
}

static void report_tracker(const swim_live_robot *r, swim_report *rep)
{
    swim_pose_stats s;
    swim_pose_feed_stats(r->feed, &s);
    swim_report_begin(rep, "tracker");
    swim_report_number(rep, "poses", (double)s.poses);
    swim_report_number(rep, "rate_hz", s.rate_hz);
    swim_report_number(rep, "bad_lines", (double)s.bad_lines);
    if (s.bad_lines)
        swim_report_text(rep, "first_bad_line", s.first_bad);
    swim_report_number(rep, "longest_gap_s", s.longest_gap);
    if (s.age_known) {
        swim_report_number(rep, "latency_mean_s", s.age_mean);
        swim_report_number(rep, "latency_p50_s", s.age_p50);
        swim_report_number(rep, "latency_p95_s", s.age_p95);
        swim_report_number(rep, "latency_max_s", s.age_max);
    }
    swim_report_end(rep);
}

static void robot_report(const void *state, swim_report *rep)
{
    const swim_live_robot *r = state;
    swim_report_text(rep, "mode", swim_names_name(&swim_drive_modes, r->cfg.drive.mode));
    if (r->cfg.drive.mode == SWIM_DRIVE_GAIT) {
        swim_report_text(rep, "decide", swim_names_name(&swim_decide_timings,
                                                        r->cfg.drive.decide));
        if (r->timing_why[0])
            swim_report_text(rep, "decide_why", r->timing_why);
    }
    swim_report_text(rep, "port", r->cfg.link.port);
    swim_report_text(rep, "port_opened_with", r->found.backend ? r->found.backend : "");
    swim_report_text(rep, "board_identity", r->board_id);
    swim_report_number(rep, "board_tick_hz", r->link.hello.tick_hz);
    swim_host_link_report(&r->link, rep);
    swim_report_number(rep, "board_restarts", r->link.restarts);
    swim_report_number(rep, "stop_acknowledged", r->link.stop_acked);
    if (r->link.stop_acked)
        swim_report_number(rep, "stop_acknowledged_s", r->link.stop_acked_at - r->t0);
    report_margins(r, rep);
    report_tracker(r, rep);
    swim_report_number(rep, "time_scale", r->cfg.drive.time_scale);
    swim_report_number(rep, "cpu_share", r->cpu_share);
    if (r->interrupted_unix > 0)
        swim_report_number(rep, "interrupted_unix_s", r->interrupted_unix);
    if (r->n_warnings) {
        static const char *const keys[SWIM_ROBOT_WARNINGS] = {"1", "2", "3", "4", "5", "6"};
        swim_report_begin(rep, "warnings");
        for (int i = 0; i < r->n_warnings; i++)
            swim_report_text(rep, keys[i], r->warning[i]);
        swim_report_end(rep);
    }
}

static const char *robot_failure(const void *state, swim_stop_reason *reason)
{
    const swim_live_robot *r = state;
    *reason = r->failure[0] ? r->reason : SWIM_STOP_FAILED;
    return r->failure[0] ? r->failure : NULL;
}

static void robot_free(void *state)
{
    swim_live_robot *r = state;
    if (!r)
        return;
    swim_serial_close(r->port);
    swim_pose_feed_close(r->feed);
    free(r->margin);
    free(r);
}

const swim_plant_type swim_plant_robot = {
    .name = "robot",
    .start = robot_start,
    .advance = robot_advance,
    .time = robot_time,
    .stop = robot_stop,
    .report = robot_report,
    .failure = robot_failure,
    .free = robot_free,
};

const swim_plant_type swim_plant_robot_ahead = {
    .name = "robot_ahead",
    .start = robot_start,
    .advance = robot_advance,
    .time = robot_time,
    .stop = robot_stop,
    .report = robot_report,
    .failure = robot_failure,
    .free = robot_free,
    .lead = 1,
};

const swim_plant_type swim_plant_robot_board = {
    .name = "robot_board",
    .decides = 1,
    .start = robot_start,
    .advance = robot_advance,
    .time = robot_time,
    .stop = robot_stop,
    .report = robot_report,
    .failure = robot_failure,
    .free = robot_free,
};
