/* The virtual tank: a pseudo-terminal, the board in simavr on the full
 * model, a tracker on UDP, all on one clock speed times the wall's. */
#define _GNU_SOURCE /* posix_openpt, ppoll */
#include "swim_tank.h"

#include <arpa/inet.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <netinet/in.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/inotify.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include "swim_board.h"
#include "swim_geom.h"
#include "swim_link.h"

#define POSE_QUEUE 4096 /* poses in flight: 10 s of latency at 400 Hz */

static const struct {
    const char *name;
} end_names[] = {{"stop_received"}, {"drive_gone"}, {"max_time"}, {"interrupted"}, {"failed"}};
const swim_names swim_tank_ends = SWIM_NAMES(end_names);

typedef struct {
    double send_at;         /* tank time */
    char line[144];
} queued_pose;

/* The tank's clock runs from its start; a session's from the opening of
 * the port that began it (sess0, on the tank's clock). */
typedef struct {
    const swim_tank_config *cfg;
    swim_tank_result *out;
    void (*done)(void *user, const swim_tank_result *r);
    swim_board *b;          /* the session's (NULL before the first) */
    swim_plant_outcome board_out; /* its first fault */
    swim_board_cycle ended; /* the last cycle its pulses ended */
    int cycle_ended;        /* and not yet told */
    int master, watch, sock;
    struct sockaddr_in to;
    char slave[128];
    double mono0, unix0;
    int active;             /* a session is running */
    int sessions;
    double sess0;           /* tank time of the session's start */
    double boot_at;         /* tank time the board starts (INFINITY: not yet) */
    int booted;
    double t_boot;          /* tank time of board time 0 */
    swim_rng rng;
    double next_sample;
    struct {
        double t, x, y, theta, phi;
    } seen[64];                         /* poses the board's model stopped for (tank time) */
    unsigned n_seen;
    queued_pose queue[POSE_QUEUE];
    long q_head, q_tail;
    swim_link_decoder sniff;/* what the drive sends, for its STOP */
    int drive_gone;
} tank;

void swim_tank_config_default(swim_tank_config *c)
{
    memset(c, 0, sizeof *c);
    swim_sitl_config_default(&c->board);
    swim_tank_tracker_default(&c->tracker);
    c->speed = 1;
    c->frame_scale = 1;
    c->max_time = 600;
    c->boot_delay = 0.5;
}

static double mono(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double tank_now(const tank *k)
{
    return (mono() - k->mono0) * k->cfg->speed;
}

/* The Unix time of a tank time (the wall's, unscaled). */
static double unix_of(const tank *k, double t)
{
    return k->unix0 + t / k->cfg->speed;
}

/* ---- the port ------------------------------------------------------------- */

/* The pseudo-terminal in raw mode (no echo of what the board says back to
 * it), its symlink made by a rename (an existing symlink replaced), and a
 * watch on its opening. */
static swim_status make_port(tank *k, char *why, size_t size)
{
    const char *path = k->cfg->link_path;
    struct stat st;
    if (lstat(path, &st) == 0 && !S_ISLNK(st.st_mode)) {
        snprintf(why, size, "--link %s: something that is not a symlink is there (refused: only "
                 "a symlink is replaced)", path);
        return SWIM_ERR_INVALID;
    }
    k->master = posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    struct termios t;
    if (k->master < 0 || grantpt(k->master) != 0 || unlockpt(k->master) != 0 ||
        tcgetattr(k->master, &t) != 0) {
        snprintf(why, size, "no pseudo-terminal: %s", strerror(errno));
        return SWIM_ERR_IO;
    }
    cfmakeraw(&t);
    tcsetattr(k->master, TCSANOW, &t);
    snprintf(k->slave, sizeof k->slave, "%s", ptsname(k->master));
    char tmp[1100];
    snprintf(tmp, sizeof tmp, "%s.tmp%ld", path, (long)getpid());
    unlink(tmp);
    if (symlink(k->slave, tmp) != 0 || rename(tmp, path) != 0) {
        int e = errno;
        snprintf(why, size, "--link %s: %s%s", path, strerror(e),
                 e == ENOENT ? " (its folder is not there)" : "");
        unlink(tmp);
        return e == ENOENT || e == EACCES || e == ENOTDIR || e == EROFS ? SWIM_ERR_INVALID
                                                                        : SWIM_ERR_IO;
    }
    k->watch = inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
    if (k->watch < 0 || inotify_add_watch(k->watch, k->slave, IN_OPEN | IN_CLOSE) < 0) {
        snprintf(why, size, "cannot watch %s for the drive's opening: %s", k->slave,
                 strerror(errno));
        return SWIM_ERR_IO;
    }
    return SWIM_OK;
}

/* The symlink removed, if it is still the one the tank made (another
 * tank's live link, made since, is left alone). */
static void remove_port(const tank *k)
{
    char target[sizeof k->slave];
    ssize_t n = readlink(k->cfg->link_path, target, sizeof target - 1);
    if (n > 0) {
        target[n] = '\0';
        if (strcmp(target, k->slave) == 0)
            unlink(k->cfg->link_path);
    }
}

static void begin_session(tank *k, double now);

/* The port opened (a session begins, or the board is reset, as an Uno's
 * DTR does, and starts after its bootloader) or closed (the drive has gone). */
static void port_events(tank *k, double now)
{
    char buf[4096] __attribute__((aligned(__alignof__(struct inotify_event))));
    ssize_t n;
    while ((n = read(k->watch, buf, sizeof buf)) > 0)
        for (char *p = buf; p < buf + n;) {
            const struct inotify_event *e = (const void *)p;
            if (e->mask & IN_OPEN) {
                if (!k->active)
                    begin_session(k, now);
                k->out->port_opens++;
                k->boot_at = now + k->cfg->boot_delay;
                k->drive_gone = 0;
            }
            if (e->mask & IN_CLOSE)
                k->drive_gone = 1;
            p += sizeof *e + e->len;
        }
}

/* The board's bytes, past the link's faults, to the drive (dropped, as on
 * a wire, when nobody reads and the pseudo-terminal is full). */
static void to_drive(void *user, uint8_t byte)
{
    tank *k = user;
    if (write(k->master, &byte, 1) < 0 && errno != EAGAIN)
        k->drive_gone = 1;
}

/* The drive's bytes to the board, through the link's faults (none reach an
 * unpowered one). */
static void from_drive(tank *k)
{
    uint8_t buf[256];
    ssize_t n;
    while ((n = read(k->master, buf, sizeof buf)) > 0)
        for (ssize_t i = 0; i < n; i++)
            if (k->booted)
                swim_board_send(k->b, buf[i]);
}

/* A byte the board's UART took: its STOPs noted (those that reached it). */
static void board_heard(void *user, uint8_t byte)
{
    tank *k = user;
    swim_link_push(&k->sniff, byte);
    swim_link_frame f;
    while (swim_link_pop(&k->sniff, &f)) {
        if (f.type != SWIM_LINK_STOP)
            continue;
        double now = k->t_boot + swim_board_now(k->b);
        k->out->stops_received++;
        if (isnan(k->out->stop_received_s)) {
            k->out->stop_received_s = now - k->sess0;
            k->out->stop_received_unix = unix_of(k, now);
        }
    }
}

/* ---- the board and the sessions ---------------------------------------------- */

/* A session's world: the robot at rest at its start, the board unpowered
 * until the port's opening has reset it, its results blank. */
static void cycle_end(void *user, const swim_board_cycle *c)
{
    tank *k = user;
    k->ended = *c;
    k->cycle_ended = 1;
}

static void board_sample(void *user, double t);

static void begin_session(tank *k, double now)
{
    swim_tank_result *o = k->out;
    swim_board_free(k->b);
    memset(&k->board_out, 0, sizeof k->board_out);
    swim_board_listener l = {to_drive, board_heard, NULL, cycle_end, board_sample, k};
    k->b = swim_board_new(&k->cfg->board, &k->board_out, &l);
    if (!k->b)
        swim_outcome_fail(&k->board_out, SWIM_STOP_FAILED, "out of memory for the board");
    else
        swim_board_set_sensor_error(k->b, k->cfg->sensor_bias +
                                              k->cfg->sensor_noise * swim_rng_gaussian(&k->rng));
    k->booted = k->cycle_ended = 0;
    swim_link_decoder_init(&k->sniff);
    memset(o, 0, sizeof *o);
    o->session = ++k->sessions;
    o->first_pulse_s = o->stop_received_s = o->servo_centred_s = o->tracker_lost_s = NAN;
    o->stop_received_unix = o->servo_centred_unix = NAN;
    k->sess0 = now;
    k->active = 1;
    if (k->cfg->on_session)
        k->cfg->on_session(k->cfg->user);
}

/* Powered at the session's first opening; reset (its reset pin) at a later one. */
static swim_status boot(tank *k, double now)
{
    k->boot_at = INFINITY;
    k->out->board_boots++;
    if (!k->b)
        return SWIM_ERR_NOMEM;
    if (!k->booted) { /* on USB, powered already: the port's opening pulls its reset pin */
        k->booted = 1;
        k->t_boot = now;
        swim_status st = swim_board_power(k->b, k->cfg->start, 1);
        double first = k->next_sample; /* the tracker's instants from here on */
        while (first < now)
            first += 1 / k->cfg->tracker.rate_hz;
        swim_board_sample_at(k->b, first - k->t_boot);
        return st;
    }
    swim_board_reset(k->b);
    return SWIM_OK;
}

/* A true cycle the board's pulses ended: told (on the session's clock),
 * and the sensor's error of the next drawn. */
static void cycle_ended(tank *k)
{
    k->cycle_ended = 0;
    swim_plant_cycle c = k->ended.truth;
    c.t += k->t_boot - k->sess0;
    k->out->cycles++;
    if (k->cfg->on_cycle && k->active)
        k->cfg->on_cycle(k->cfg->user, &c);
    swim_board_set_sensor_error(k->b, k->cfg->sensor_bias +
                                          k->cfg->sensor_noise * swim_rng_gaussian(&k->rng));
}

/* The board run up to the tank's now. */
static swim_status run_board(tank *k, double now)
{
    swim_board *b = k->b;
    double until = now - k->t_boot;
    while (k->board_out.st == SWIM_OK && swim_board_now(b) < until) {
        if (swim_board_step(b) != SWIM_OK)
            break;
        if (k->cycle_ended)
            cycle_ended(k);
    }
    swim_board_flush(b);
    swim_board_figures f = swim_board_figures_of(b);
    if (f.pulses && isnan(k->out->first_pulse_s))
        k->out->first_pulse_s = k->t_boot + f.last_pulse - k->sess0;
    return k->board_out.st;
}

/* ---- the tracker ---------------------------------------------------------- */

/* The board's model at a pose's instant, kept for the tracker, and the
 * next instant asked for. */
static void board_sample(void *user, double t)
{
    tank *k = user;
    unsigned q = k->n_seen++ % 64;
    k->seen[q].t = t + k->t_boot;
    swim_board_pose(k->b, &k->seen[q].x, &k->seen[q].y, &k->seen[q].theta);
    k->seen[q].phi = swim_board_phi(k->b);
    swim_board_sample_at(k->b, t + 1 / k->cfg->tracker.rate_hz);
}

/* The model's pose at tank time t (at rest before the board starts). */
static void true_pose(tank *k, double t, double *x, double *y, double *theta, double *phi)
{
    for (unsigned i = 0; i < 64 && i < k->n_seen; i++) { /* the model stopped there for it */
        unsigned q = (k->n_seen - 1 - i) % 64;
        if (fabs(k->seen[q].t - t) < 1e-9) {
            *x = k->seen[q].x;
            *y = k->seen[q].y;
            *theta = swim_wrap_angle(k->seen[q].theta);
            *phi = k->seen[q].phi;
            return;
        }
    }
    if (!k->booted) {
        *x = k->cfg->start.x;
        *y = k->cfg->start.y;
        *theta = k->cfg->start.theta;
        *phi = 0;
        return;
    }
    swim_board_advance_plant(k->b, fmax(t - k->t_boot, swim_board_figures_of(k->b).servo_t));
    swim_board_pose(k->b, x, y, theta);
    *theta = swim_wrap_angle(*theta);
    *phi = swim_board_phi(k->b);
}

/* A pose in the tank's frame into the tracker's. */
static void to_tracker_frame(const swim_tank_config *c, double *x, double *y, double *th)
{
    double dx = *x - c->frame_origin_x, dy = *y - c->frame_origin_y;
    double cs = cos(c->frame_rotation), sn = sin(c->frame_rotation);
    *x = (cs * dx + sn * dy) / c->frame_scale;
    *y = (-sn * dx + cs * dy) / c->frame_scale;
    *th = swim_wrap_angle(*th - c->frame_rotation);
}

/* Each pose due by now: captured, noised, dropped or queued for its
 * latency; those whose time has come sent. The tracker falls silent at
 * the session's lost_at. */
static void tracker(tank *k, double now)
{
    const swim_tank_tracker *s = &k->cfg->tracker;
    for (; k->next_sample <= now; k->next_sample += 1 / s->rate_hz) {
        double t = k->next_sample, x, y, th, phi;
        if (k->active && s->lost_at >= 0 && t - k->sess0 >= s->lost_at) {
            if (isnan(k->out->tracker_lost_s))
                k->out->tracker_lost_s = s->lost_at;
            continue;
        }
        /* the board run to the pose's instant first: the model swum past
         * a pulse the board has yet to send would skip it */
        if (k->booted)
            run_board(k, t);
        true_pose(k, t, &x, &y, &th, &phi);
        x += s->noise * swim_rng_gaussian(&k->rng);
        y += s->noise * swim_rng_gaussian(&k->rng);
        th = swim_wrap_angle(th + s->noise_deg * swim_rng_gaussian(&k->rng));
        to_tracker_frame(k->cfg, &x, &y, &th);
        if (swim_rng_uniform(&k->rng) < s->drop || k->q_tail - k->q_head >= POSE_QUEUE) {
            k->out->poses_dropped++;
            continue;
        }
        queued_pose *q = &k->queue[k->q_tail++ % POSE_QUEUE];
        q->send_at = t + s->latency;
        /* a fleet's tracker says whose pose it is first */
        const char *id = k->cfg->tracker_id, *comma = id[0] ? "," : "";
        if (s->send_theta && s->send_phi) /* phi is relative: no frame turns it */
            snprintf(q->line, sizeof q->line, "%s%s%.6f,%.6f,%.6f,%.6f,%.6f\n", id, comma,
                     unix_of(k, t), x, y, th, phi + s->noise_phi_deg * swim_rng_gaussian(&k->rng));
        else if (s->send_theta)
            snprintf(q->line, sizeof q->line, "%s%s%.6f,%.6f,%.6f,%.6f\n", id, comma,
                     unix_of(k, t), x, y, th);
        else
            snprintf(q->line, sizeof q->line, "%s%s%.6f,%.6f,%.6f\n", id, comma, unix_of(k, t), x,
                     y);
    }
    for (; k->q_head < k->q_tail && k->queue[k->q_head % POSE_QUEUE].send_at <= now; k->q_head++) {
        const char *line = k->queue[k->q_head % POSE_QUEUE].line;
        sendto(k->sock, line, strlen(line), 0, (const struct sockaddr *)&k->to, sizeof k->to);
        k->out->poses_sent++;
    }
}

static swim_status open_socket(tank *k, char *why, size_t size)
{
    k->sock = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    k->to.sin_family = AF_INET;
    k->to.sin_port = htons((uint16_t)k->cfg->port);
    if (k->sock < 0 || inet_pton(AF_INET, k->cfg->host, &k->to.sin_addr) != 1) {
        snprintf(why, size, "--tracker udp://%s:%d: %s", k->cfg->host, k->cfg->port,
                 k->sock < 0 ? strerror(errno) : "not an IPv4 address");
        return SWIM_ERR_INVALID;
    }
    return SWIM_OK;
}

/* ---- the run -------------------------------------------------------------- */

/* 1 when the session is done: out->end says why. */
static int session_over(tank *k, double now)
{
    swim_tank_result *o = k->out;
    swim_board_figures f = k->b ? swim_board_figures_of(k->b) : (swim_board_figures){0};
    const swim_plant_outcome *fault = &k->board_out;
    double t = now - k->sess0;
    int centred = k->booted && f.centred_since >= 0;
    if (centred && !isnan(o->stop_received_s) && isnan(o->servo_centred_s)) {
        double at = k->t_boot + fmax(f.centred_since, o->stop_received_s + k->sess0 - k->t_boot);
        o->servo_centred_s = at - k->sess0;
        o->servo_centred_unix = unix_of(k, at);
    }
    if ((k->booted || !k->b) && fault->st != SWIM_OK) {
        o->end = SWIM_TANK_FAILED;
        snprintf(o->failure, sizeof o->failure, "%s", fault->failure[0] ? fault->failure
                                                                         : "the model failed");
    } else if (!isnan(o->servo_centred_s) && (t > o->servo_centred_s + 0.3 || k->drive_gone)) {
        o->end = SWIM_TANK_STOP_RECEIVED; /* a moment more for its ACK to go */
    } else if (k->drive_gone && (!k->booted || (centred && now - k->t_boot -
                                                                f.centred_since > 0.5))) {
        o->end = SWIM_TANK_DRIVE_GONE;
    } else if (t >= k->cfg->max_time) {
        o->end = SWIM_TANK_MAX_TIME;
    } else if (k->cfg->interrupted && *k->cfg->interrupted) {
        o->end = SWIM_TANK_INTERRUPTED;
    } else {
        return 0;
    }
    o->time = t;
    o->ticks = f.ticks;
    o->max_tick_cycles = (long)f.max_tick_cycles;
    return 1;
}

/* Sleeps until something is due (a pose, a boot, a slow link's byte) or
 * the drive speaks; at most 0.5 ms of the wall, so that the board's bytes
 * go out within that of their time (at --speed 10, 5 ms of the tank's). */
static void wait_for(tank *k, double now)
{
    double wake = fmin(now + 0.0005 * k->cfg->speed, k->next_sample);
    if (k->q_head < k->q_tail)
        wake = fmin(wake, k->queue[k->q_head % POSE_QUEUE].send_at);
    wake = fmin(wake, k->boot_at);
    struct pollfd p[2] = {{k->master, POLLIN, 0}, {k->watch, POLLIN, 0}};
    double span = fmax(0, wake - now) / k->cfg->speed;
    struct timespec ts = {(time_t)span, (long)((span - floor(span)) * 1e9)};
    ppoll(p, 2, &ts, NULL);
}

static void run(tank *k)
{
    k->mono0 = mono();
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    k->unix0 = (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
    for (;;) {
        double now = tank_now(k);
        port_events(k, now);
        if (now >= k->boot_at && boot(k, now) != SWIM_OK && k->board_out.st == SWIM_OK)
            k->board_out.st = SWIM_ERR_IO; /* its failure says why */
        from_drive(k);
        /* no further than the next pose: the tracker sees the robot at its
         * instant, not a slice of a tick later (phi moves 5 rad/s) */
        if (k->booted)
            run_board(k, fmin(now, k->next_sample));
        tracker(k, now);
        if (k->active && session_over(k, now)) {
            k->active = 0;
            if (k->done)
                k->done(k->cfg->user, k->out);
            if (k->cfg->once || k->out->end == SWIM_TANK_INTERRUPTED)
                return;
        }
        if (!k->active && k->cfg->interrupted && *k->cfg->interrupted)
            return;
        wait_for(k, now);
    }
}

swim_status swim_tank_run(const swim_tank_config *c, swim_tank_result *out,
                          void (*done)(void *user, const swim_tank_result *r), char *why,
                          size_t size)
{
    memset(out, 0, sizeof *out);
    tank *k = calloc(1, sizeof *k);
    if (!k)
        return SWIM_ERR_NOMEM;
    k->cfg = c;
    k->out = out;
    k->done = done;
    k->master = k->watch = k->sock = -1;
    k->boot_at = INFINITY;
    swim_rng_seed(&k->rng, (uint64_t)c->seed ^ 0x74616e6b00000000ULL);
    swim_status st = make_port(k, why, size);
    if (st == SWIM_OK)
        st = open_socket(k, why, size);
    if (st == SWIM_OK) {
        if (c->on_ready)
            c->on_ready(c->user);
        run(k);
    }
    if (k->master >= 0)
        remove_port(k);
    swim_board_free(k->b);
    if (k->master >= 0)
        close(k->master);
    if (k->watch >= 0)
        close(k->watch);
    if (k->sock >= 0)
        close(k->sock);
    free(k);
    return st;
}
