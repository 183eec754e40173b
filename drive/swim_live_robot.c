/* The live robot as a plant: connecting (the tracker, the port, HELLO, the
 * first pose), each cycle in gait or reference mode, STOP, and its report. */
#include <math.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "swim_geom.h"
#include "swim_identity.h"
#include "swim_live_robot_state.h"
#include "swim_quantile.h"
#include "swim_table_data.h"

static void robot_free(void *state);
static void robot_stop(void *state);

/* ---- a crash stops the robot ------------------------------------------------ */

/* The ports of the robots connected now (a fleet has several), and
 * three STOPs, each with a seq of its own, encoded ahead: a signal
 * handler may only write(). A slot is taken and given back under a lock
 * (a fleet connects its robots in turn and frees them from their
 * threads); the handler reads the slots without it. */
#define CRASH_PORTS 128
static volatile sig_atomic_t crash_fd[CRASH_PORTS];
static volatile sig_atomic_t crash_used[CRASH_PORTS];
static uint8_t crash_stops[3 * 6];
static pthread_mutex_t crash_lock = PTHREAD_MUTEX_INITIALIZER;

static void arm_crash_stop(int fd, uint8_t seq)
{
    pthread_mutex_lock(&crash_lock);
    for (int i = 0; i < 3; i++) {
        swim_link_frame f = {SWIM_LINK_STOP, (uint8_t)(seq + i), 0, {0}};
        swim_link_encode(&f, crash_stops + 6 * i);
    }
    for (int k = 0; k < CRASH_PORTS; k++)
        if (!crash_used[k]) {
            crash_fd[k] = fd;
            crash_used[k] = 1;
            break;
        }
    pthread_mutex_unlock(&crash_lock);
}

static void disarm_crash_stop(int fd)
{
    pthread_mutex_lock(&crash_lock);
    for (int k = 0; k < CRASH_PORTS; k++)
        if (crash_used[k] && crash_fd[k] == fd)
            crash_used[k] = 0;
    pthread_mutex_unlock(&crash_lock);
}

static void on_crash(int sig)
{
    for (int k = 0; k < CRASH_PORTS; k++) /* nothing more to do for a port that fails: its
                                           * board stops by its link timeout */
        if (crash_used[k] && write(crash_fd[k], crash_stops, sizeof crash_stops) < 0)
            crash_used[k] = 0;
    signal(sig, SIG_DFL);
    raise(sig);
}

void swim_live_guard_crashes(void)
{
    static const int sigs[] = {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL};
    for (size_t i = 0; i < sizeof sigs / sizeof sigs[0]; i++)
        signal(sigs[i], on_crash);
}

/* ---- connecting ------------------------------------------------------------- */

static double cpu_seconds(const struct rusage *u)
{
    return (double)u->ru_utime.tv_sec + 1e-6 * (double)u->ru_utime.tv_usec +
           (double)u->ru_stime.tv_sec + 1e-6 * (double)u->ru_stime.tv_usec;
}

static int has_hello(const swim_live_robot *r)
{
    return r->session.link.hellos > 0;
}

static int has_pose(const swim_live_robot *r)
{
    return swim_pose_feed_last(r->feed) != NULL;
}

/* Stamps that cannot be Unix time: a latency of more than 2 s, or a pose
 * taken more than 0.5 s in the future of the host's clock. */
static swim_status check_clock(const swim_live_robot *r, char *why, size_t size)
{
    const swim_tracker_settings *k = &r->cfg.tracker;
    swim_pose_stats s;
    swim_pose_feed_stats(r->feed, &s);
    if (k->clock != SWIM_CLOCK_UNIX || !s.age_known)
        return SWIM_OK;
    double scale = r->cfg.drive.time_scale, late = s.age_max / scale, early = -s.age_min / scale;
    if (late > 2)
        snprintf(why, size, "the tracker's stamps are %.4g s behind the host's Unix time: they "
                 "are not Unix time (a tracker's own clock, since it started?); set [tracker] "
                 "clock = tracker, or stamp each pose with time.time() in its bridge", late);
    else if (early > 0.5)
        snprintf(why, size, "the tracker's stamps are %.4g s ahead of the host's Unix time: "
                 "stamps in ms, or two clocks apart (is NTP running on both?); set [tracker] "
                 "clock = tracker to take them as the tracker's own", early);
    else
        return SWIM_OK;
    return SWIM_ERR_INVALID;
}

/* The tracker first (its port, refused when in use, before the board
 * resets), the port, the board's HELLO (its version and identity checked
 * by the session), the tracker's first pose and its clock. */
static swim_status connect_all(swim_live_robot *r, char *why, size_t size)
{
    const swim_live_config *c = &r->cfg;
    swim_pose_hooks hooks = {swim_live_on_pose, r};
    swim_status st = swim_pose_feed_open(&c->tracker, &r->clock, &hooks, &r->feed, why, size);
    if (st != SWIM_OK)
        return st;
    if ((st = swim_serial_open(c->link.port, c->link.baud, &r->port, why, size)) != SWIM_OK)
        return st;
    swim_live_session_init(r);
    arm_crash_stop(swim_serial_fd(r->port), 0xE0);
    /* a board just reset is silent through its bootloader: hello_wait */
    swim_host_link *l = &r->session.link;
    l->set.link_silence = fmax(c->host.link_silence, c->link.hello_wait + 1);
    double t = swim_clock_now(&r->clock);
    swim_live_pump(r, has_hello, t + c->link.hello_wait);
    l->set.link_silence = c->host.link_silence;
    if (r->out.st == SWIM_OK && !has_hello(r)) {
        snprintf(why, size, "%s: the board said no HELLO in %g s ([link] hello_wait): is it "
                 "running a program make firmware built, at %ld baud?", c->link.port,
                 c->link.hello_wait, c->link.baud);
        return SWIM_ERR_IO;
    }
    if (r->out.st == SWIM_OK) {
        t = swim_clock_now(&r->clock);
        swim_live_pump(r, has_pose, t + c->tracker.timeout + 2);
    }
    if (r->out.st != SWIM_OK) {
        snprintf(why, size, "%s", r->out.failure);
        return r->out.refused ? SWIM_ERR_INVALID : SWIM_ERR_IO;
    }
    if (!has_pose(r)) {
        char src[SWIM_PATH_MAX + 32];
        swim_tracker_source_text(&c->tracker, src, sizeof src);
        snprintf(why, size, "no pose from the tracker (%s) in %g s: is it sending t,x,y[,theta] "
                 "lines there?", src, c->tracker.timeout + 2);
        return SWIM_ERR_IO;
    }
    return check_clock(r, why, size);
}

/* Gait mode's timing: at_start needs the pose of each boundary within
 * half the board's grace; auto listens to the tracker for a second and
 * goes a cycle ahead when its poses are older than that. */
static swim_decide_timing choose_timing(swim_live_robot *r)
{
    const swim_drive_settings *d = &r->cfg.drive;
    if (d->decide != SWIM_DECIDE_AUTO)
        return d->decide;
    const swim_link_hello *h = &r->session.link.hello;
    double half_grace = h->tick_hz ? 0.5 * h->grace_ticks / h->tick_hz : 0;
    swim_live_pump(r, NULL, swim_clock_now(&r->clock) + 1.0);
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
    return d->mode == SWIM_DRIVE_REFERENCE ? &swim_plant_live_board
           : d->decide == SWIM_DECIDE_AHEAD ? &swim_plant_live_ahead
                                            : &swim_plant_live;
}

/* A robot that connected but will not swim: freed (which stops it). */
static swim_status give_up(swim_live_robot *r, swim_status st)
{
    robot_free(r);
    return st;
}

#define START_WINDOW 1.0 /* s of poses at rest that give the start */

swim_status swim_live_connect(const swim_live_config *cfg, swim_plant **out,
                               swim_live_found *found, char *why, size_t size)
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
    if (st != SWIM_OK)
        return give_up(r, st);
    if (cfg->drive.mode == SWIM_DRIVE_GAIT)
        r->cfg.drive.decide = choose_timing(r);
    /* the start: a second of poses at rest, their noise averaged away
     * (choosing the timing listened for one already) */
    if (r->out.st == SWIM_OK && cfg->drive.decide != SWIM_DECIDE_AUTO)
        swim_live_pump(r, NULL, swim_clock_now(&r->clock) + START_WINDOW);
    if (r->out.st != SWIM_OK) {
        snprintf(why, size, "%s", r->out.failure);
        return give_up(r, SWIM_ERR_IO);
    }
    swim_live_found *f = &r->found;
    f->hello = r->session.link.hello;
    f->backend = swim_serial_backend(r->port);
    f->backend_why = swim_serial_why(r->port);
    f->description = swim_serial_description(r->port);
    f->decide = r->cfg.drive.decide;
    f->decide_why = r->timing_why;
    swim_identity_text(swim_identity_from_bytes(r->session.link.hello.identity), r->board_id,
                       sizeof r->board_id);
    swim_pose_sample rest;
    swim_pose_feed_rest(r->feed, START_WINDOW, &rest);
    const swim_pose_sample *p = &rest;
    f->start_has_theta = !isnan(p->theta);
    f->rest_noise = swim_pose_feed_rest_noise(r->feed, START_WINDOW);
    f->start = (swim_pose){p->x, p->y, f->start_has_theta ? swim_wrap_angle(p->theta)
                                                            : cfg->start_heading};
    *found = *f;
    if (!(*out = swim_plant_make(type_of(&r->cfg.drive), r)))
        return SWIM_ERR_NOMEM;
    return SWIM_OK;
}

void swim_live_rest_again(swim_plant *plant)
{
    const swim_plant_type *t = swim_plant_type_of(plant);
    if (t != &swim_plant_live && t != &swim_plant_live_ahead && t != &swim_plant_live_board)
        return;
    swim_live_robot *r = swim_plant_state(plant, t);
    swim_pose_feed_take(r->feed, swim_clock_now(&r->clock));
    if (!swim_pose_feed_last(r->feed))
        return;
    swim_pose_sample rest;
    swim_pose_feed_drifting(r->feed, START_WINDOW, &rest);
    swim_live_found *f = &r->found;
    f->start.x = rest.x;
    f->start.y = rest.y;
    if (f->start_has_theta && !isnan(rest.theta))
        f->start.theta = swim_wrap_angle(rest.theta);
}

const swim_live_found *swim_live_found_of(const swim_plant *plant)
{
    const swim_plant_type *t = swim_plant_type_of(plant);
    if (t != &swim_plant_live && t != &swim_plant_live_ahead && t != &swim_plant_live_board)
        return NULL;
    const swim_live_robot *r = swim_plant_state(plant, t);
    return &r->found;
}

int swim_live_pose_stats(const swim_plant *plant, swim_pose_stats *out)
{
    if (!swim_live_found_of(plant))
        return 0;
    const swim_live_robot *r = swim_plant_state(plant, swim_plant_type_of(plant));
    swim_pose_feed_stats(r->feed, out);
    return 1;
}

void swim_live_listen(swim_plant *plant, double listen, swim_pose_stats *out)
{
    swim_live_robot *r = swim_plant_state(plant, swim_plant_type_of(plant));
    swim_live_pump(r, NULL, swim_clock_now(&r->clock) + listen);
    swim_pose_feed_stats(r->feed, out);
}

/* ---- swimming --------------------------------------------------------------- */

/* The swim begins where the tracker has the robot now: inside the fence,
 * or nothing is sent but STOP. */
static swim_status robot_start(void *state, swim_pose start)
{
    (void)start; /* where the tracker has it */
    swim_live_robot *r = state;
    double now = swim_clock_now(&r->clock);
    /* what came while the rest of a fleet connected */
    swim_pose_feed_take(r->feed, now);
    const swim_pose_sample *p = swim_pose_feed_last(r->feed);
    r->t0 = r->last_boundary = now;
    r->expect = 1;
    r->late_at_start = swim_host_link_board_late(&r->session.link);
    if (r->out.st == SWIM_OK && p && !swim_live_in_fence(r, p->x, p->y)) {
        const swim_tank_settings *k = &r->cfg.tank;
        swim_live_fail(r, SWIM_STOP_OUT_OF_BOUNDS, "the robot at (%.3f, %.3f) m is outside the "
                        "tank's fence, x in [%g, %g], y in [%g, %g] m ([tank]): nothing was "
                        "moved", p->x, p->y, k->x_min, k->x_max, k->y_min, k->y_max);
    }
    if (r->out.st == SWIM_OK)
        swim_board_session_take_control(&r->session, now);
    return r->out.st;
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

/* A deadline's margin as the host sees it, s: how long before the board's
 * deadline a frame sent now arrives, the link's own latency not known. */
static void keep_margin(swim_live_robot *r, double deadline)
{
    double margin = deadline - swim_clock_now(&r->clock);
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
    int first = !r->session.gaits_sent;
    swim_board_session_send_gait(&r->session, swim_clock_now(&r->clock), cmd->omega1,
                                 cmd->omega2, 1);
    const swim_link_hello *h = &r->session.link.hello;
    double grace = h->tick_hz ? (double)h->grace_ticks / h->tick_hz : 0;
    if (!first) /* the first starts the board whenever it comes */
        keep_margin(r, r->last_boundary + grace - on_wire(r, 11));
}

/* Gait mode, a cycle ahead: the gait of the cycle after the running one,
 * before the board's next boundary (the first: the running one too, which
 * starts the board at once). */
static void send_gaits_ahead(swim_live_robot *r, const swim_plant_command *cmd)
{
    double now = swim_clock_now(&r->clock);
    if (!r->session.gaits_sent)
        swim_board_session_send_gait(&r->session, now, cmd->omega1, cmd->omega2, 0);
    swim_board_session_send_gait(&r->session, now, cmd->next1, cmd->next2, 0);
    keep_margin(r, r->last_boundary + swim_gait_period(cmd->omega1, cmd->omega2) - on_wire(r, 10));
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
    const swim_link_hello *h = &r->session.link.hello;
    if (r->cfg.drive.mode == SWIM_DRIVE_GAIT && r->cfg.drive.decide == SWIM_DECIDE_AT_START &&
        h->tick_hz)
        wait = fmin(wait, 0.5 * h->grace_ticks / h->tick_hz);
    swim_live_pump(r, pose_after_report, r->report_at + wait);
    double x, y, heading = swim_table_angle_of_q15(r->report.mean), mean;
    const swim_pose_sample *last = swim_pose_feed_last(r->feed);
    if (!swim_pose_feed_position(r->feed, r->report_at, k->timeout, &x, &y)) {
        x = last->x;
        y = last->y;
    }
    if (r->cfg.drive.heading == SWIM_HEADING_TRACKER &&
        swim_pose_feed_mean_heading(r->feed, r->last_boundary, r->report_at, &mean))
        heading = mean;
    /* unwrapped: a 180 deg leg does not jump between -179 and 179 */
    if (r->measured)
        heading = r->last_heading + swim_wrap_angle(heading - r->last_heading);
    r->last_heading = heading;
    int weight = (uint16_t)(r->report.cycle - r->expect) + 1;
    *out = (swim_plant_cycle){.cycles = weight, .t = r->report_at - r->t0, .x = x, .y = y,
                              .x_seen = NAN, .y_seen = NAN, .x_meas = x, .y_meas = y,
                              .current_x = NAN, .current_y = NAN,
                              /* the first cycle's tells the estimator the tracker's noise */
                              .pose_noise = r->measured ? NAN : r->found.rest_noise,
                              .heading_meas = heading, .heading_true = heading,
                              .heading_ref = cmd->heading_ref,
                              .omega1 = swim_table_omega_of_q15(r->report.omega1),
                              .omega2 = swim_table_omega_of_q15(r->report.omega2),
                              .status = r->cfg.drive.mode == SWIM_DRIVE_GAIT ? "robot" : "board"};
    r->expect = (uint16_t)(r->report.cycle + 1);
    r->measured = 1;
    r->last_boundary = r->report_at;
    r->fresh = 0;
}

/* The cycle's course sent; its report awaited, but not past max_time and
 * 2 s (a cycle still running then is cut: the run ends as at max_time). */
static swim_status robot_advance(void *state, const swim_plant_command *cmd,
                                 swim_plant_cycle *out)
{
    swim_live_robot *r = state;
    r->guide = cmd->guide;
    double now = swim_clock_now(&r->clock);
    if (r->cfg.drive.mode == SWIM_DRIVE_REFERENCE)
        swim_board_session_send_reference(&r->session, now, cmd->heading_ref);
    else if (r->cfg.drive.decide == SWIM_DECIDE_AHEAD)
        send_gaits_ahead(r, cmd);
    else
        send_gait_now(r, cmd);
    double cut = r->t0 + r->cfg.max_time + 2;
    swim_status st = swim_live_pump(r, reported, cut);
    if (st == SWIM_OK && !reported(r))
        swim_live_fail(r, SWIM_STOP_MAX_TIME, "the cycle running at [run] max_time (%g s) was "
                        "cut 2 s later: the robot is stopped", r->cfg.max_time);
    else if (st == SWIM_OK)
        measure(r, cmd, out);
    return r->out.st;
}

static double robot_time(const void *state)
{
    const swim_live_robot *r = state;
    return r->session.swimming ? swim_clock_now(&r->clock) - r->t0 : 0;
}

static int stop_over(const swim_live_robot *r)
{
    return swim_board_session_stop_over(&r->session, swim_clock_now(&r->clock));
}

/* STOP, repeated until the board acknowledges it, for stop_wait at most. */
static void stop_quietly(swim_live_robot *r)
{
    swim_board_session_stop_begin(&r->session, swim_clock_now(&r->clock));
    swim_live_pump(r, stop_over, INFINITY);
}

/* The end of a swim: STOP, and what the link says of itself. */
static void robot_stop(void *state)
{
    swim_live_robot *r = state;
    if (!r->port || r->session.stopping)
        return;
    stop_quietly(r);
    swim_board_session_stop_finish(&r->session);
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    r->wall = swim_clock_unix_now() - r->wall0;
    r->cpu_share = r->wall > 0 ? (cpu_seconds(&ru) - cpu_seconds(&r->ru0)) / r->wall : 0;
}

/* ---- the report ------------------------------------------------------------- */

/* The board's deadlines: the cycles it swam without a gait of their own
 * (its count, exact), and the margins the host saw (quantiles, s of the
 * drive's clock). */
static void report_margins(const swim_live_robot *r, swim_report *rep)
{
    long misses = swim_host_link_board_late(&r->session.link) - r->late_at_start;
    swim_report_number(rep, "deadline_misses", (double)misses);
    if (!r->n_margin)
        return;
    double *m = malloc(sizeof(double) * (size_t)r->n_margin);
    if (!m)
        return;
    memcpy(m, r->margin, sizeof(double) * (size_t)r->n_margin);
    long n = r->n_margin;
    swim_sort_doubles(m, n);
    swim_report_begin(rep, "deadline_margin_s");
    swim_report_number(rep, "min", m[0]);
    swim_report_number(rep, "p05", swim_quantile_sorted(m, n, 0.05));
    swim_report_number(rep, "p50", swim_quantile_sorted(m, n, 0.5));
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
    if (s.bad_lines) /* the feed's own copy: it outlives the report */
        swim_report_text(rep, "first_bad_line", swim_pose_feed_first_bad(r->feed));
    swim_report_number(rep, "out_of_order", (double)s.out_of_order);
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
    swim_report_number(rep, "board_tick_hz", r->session.link.hello.tick_hz);
    swim_board_session_report(&r->session, r->t0, rep);
    report_margins(r, rep);
    report_tracker(r, rep);
    swim_report_number(rep, "time_scale", r->cfg.drive.time_scale);
    swim_report_number(rep, "cpu_share", r->cpu_share);
    if (r->interrupted_unix > 0)
        swim_report_number(rep, "interrupted_unix_s", r->interrupted_unix);
    swim_outcome_report_warnings(&r->out, rep);
}

static const char *robot_failure(const void *state, swim_stop_reason *reason)
{
    return swim_outcome_failure(&((const swim_live_robot *)state)->out, reason);
}

/* A robot freed without its STOP (a path that ended early, a dry run, a
 * refusal) is stopped: a board that said anything may be swimming. */
static void robot_free(void *state)
{
    swim_live_robot *r = state;
    if (!r)
        return;
    if (r->port && !r->session.stopping && r->session.swimming)
        robot_stop(r);
    else if (r->port && !r->session.stopping && r->session.link.frames_received)
        stop_quietly(r);
    if (r->port)
        disarm_crash_stop(swim_serial_fd(r->port));
    swim_serial_close(r->port);
    swim_pose_feed_close(r->feed);
    swim_board_session_free(&r->session);
    free(r->margin);
    free(r);
}

static const struct swim_servo_record *robot_record(const void *state, double *epoch)
{
    const swim_live_robot *r = state;
    *epoch = r->t0; /* the session's times are the clock's; the loop's count from t0 */
    return &r->session.record;
}

/* The three modes are one robot: they differ in who decides and how far
 * ahead. */
#define LIVE_TYPE(type_name, board_decides, cycles_ahead)                                    \
    {                                                                                        \
        .name = type_name, .decides = board_decides, .lead = cycles_ahead,                   \
        .start = robot_start, .advance = robot_advance, .time = robot_time,                  \
        .stop = robot_stop, .report = robot_report, .failure = robot_failure,                \
        .free = robot_free, .record = robot_record,                                          \
    }
const swim_plant_type swim_plant_live = LIVE_TYPE("robot", 0, 0);
const swim_plant_type swim_plant_live_ahead = LIVE_TYPE("robot_ahead", 0, 1);
const swim_plant_type swim_plant_live_board = LIVE_TYPE("robot_board", 1, 0);
