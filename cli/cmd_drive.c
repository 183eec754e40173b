/* swim drive: the closed loop of swim run against a real robot. */
#include <getopt.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "run_outputs.h"
#include "swim_identity.h"
#include "swim_live.h"
#include "swim_map_cache.h"
#include "swim_run_setup.h"

static const char *const help =
    "usage: swim drive SCENARIO [-s section.key=value]... [-d OUTDIR] [--map map.csv]\n"
    "                  [--dry-run] [-q]\n\n"
    "Swims the scenario's course with a real robot: its board (the Uno program\n"
    "make firmware builds) on the serial port [link] port (baud, 57600), its\n"
    "poses from the tracker at [tracker] source: udp://HOST:PORT, a FIFO, a file\n"
    "to replay or - (one pose a datagram or line, t,x,y[,theta] in s, m and rad\n"
    "as swim fit's DATA.csv; [tracker] units m or mm, origin_x, origin_y and\n"
    "rotation_deg put its frame onto the tank's; clock unix: t is Unix time, so\n"
    "each pose's age is measured).\n\n"
    "Before it opens the port it checks the outputs, the fence ([tank] x_min,\n"
    "x_max, y_min, y_max: needed to move the robot), the tracker's port (one\n"
    "another program listens on is refused) and the program's identity when\n"
    "[controller] firmware names it. It waits for the board's HELLO (the Uno\n"
    "resets when the port opens) and refuses one made for another robot or\n"
    "link version (exit 2). [drive] mode = gait (the default): the host's\n"
    "controller ([controller] kind, mpc with its estimator) decides every gait\n"
    "and sends it as GAIT, as each cycle starts or a cycle ahead ([drive]\n"
    "decide: auto, the default, chooses by the tracker's latency); mode =\n"
    "reference: the host's line of sight sends REF and the board's table\n"
    "steers, as kind = firmware in swim run. Every cycle a line on stderr\n"
    "(waypoint, heading error, cross-track, the estimate) unless -q. The\n"
    "simulation's keys ([disturbance], [plant], [faults], the tank's [tracker]\n"
    "keys) do nothing here: a warning names those the scenario gives.\n\n"
    "Safety: SIGINT, SIGTERM, SIGHUP or SIGQUIT, no pose for [tracker] timeout\n"
    "(0.5 s), poses faster than [tracker] max_speed or a theta faster than\n"
    "max_turn_rate_deg, a pose outside the fence, a dead link, a board that\n"
    "swims no cycle or says it stopped, or the cycle still running 2 s after\n"
    "[run] max_time send STOP, repeated until the board acknowledges it, and\n"
    "end the run (stop_reason interrupted, tracker_lost, tracker_implausible,\n"
    "out_of_bounds, link_lost, max_time); so does a crash. deadline_misses in\n"
    "summary.json counts the cycles the board swam without a gait of their\n"
    "own (its own count); the margins are the host's view.\n\n"
    "Writes to OUTDIR (default out/drive) what swim run writes (the trajectory\n"
    "from the tracker), and track.csv (DATA.csv) and experiment.ini (the gaits\n"
    "the board reported, from rest at the tracked start): a swim fit\n"
    "experiment.\n\n"
    "  -s, --set S.K=V   override a scenario key (repeatable)\n"
    "  -d, --dir D       output folder (made if missing)\n"
    "      --map F       the cycle-averaged map (default: identified and cached)\n"
    "      --dry-run     open the port and the tracker, print the board's HELLO\n"
    "                    and the tracker's rate and latency, move nothing\n"
    "  -q, --quiet       no line a cycle\n"
    "  -h, --help        this text\n\n"
    "Exit 0 when the course was completed, 3 when not (max_time, no_progress),\n"
    "1 when the robot was stopped for a fault (the outputs hold what was swum),\n"
    "128 + the signal after one (130 SIGINT, 143 SIGTERM, 129 SIGHUP, 131\n"
    "SIGQUIT; the same), 2 on bad input or a refusal (a board made for another\n"
    "robot or link version, no fence, a tracker's port in use, stamps that\n"
    "cannot be the clock [tracker] clock says).\n";

typedef struct {
    const char *dir, *map_path;
    int dry_run, quiet;
} drive_args;

static volatile sig_atomic_t stop_signal;
static const int stop_signals[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT};
#define N_STOP_SIGNALS (sizeof stop_signals / sizeof stop_signals[0])
static struct sigaction old_action[N_STOP_SIGNALS];

/* The first signal stops the robot (the run ends with STOP and its
 * outputs); a second is the outputs' own handler's (nothing half-written
 * is left). */
static void on_signal(int sig)
{
    stop_signal = sig;
    for (size_t i = 0; i < N_STOP_SIGNALS; i++)
        sigaction(stop_signals[i], &old_action[i], NULL);
}

/* A closed terminal (SIGHUP) or a dropped ssh session stops the robot as
 * SIGINT does; a reader gone (SIGPIPE) is a write error, not the end; a
 * crash writes STOP to the port on its way down. */
static void guard_signals(void)
{
    struct sigaction sa = {0};
    sa.sa_handler = on_signal;
    for (size_t i = 0; i < N_STOP_SIGNALS; i++)
        sigaction(stop_signals[i], &sa, &old_action[i]);
    signal(SIGPIPE, SIG_IGN);
    swim_live_guard_crashes();
}

static int own_option(void *user, int opt, const char *arg)
{
    (void)arg;
    drive_args *a = user;
    if (opt == 'n')
        a->dry_run = 1;
    else if (opt == 'q')
        a->quiet = 1;
    return SWIM_EXIT_OK;
}

static int parse(int argc, char **argv, swim_cli_input *in, drive_args *a)
{
    static const struct option opts[] = {
        {"set", required_argument, 0, 's'}, {"dir", required_argument, 0, 'd'},
        {"map", required_argument, 0, 'm'}, {"dry-run", no_argument, 0, 'n'},
        {"quiet", no_argument, 0, 'q'},     {"help", no_argument, 0, 'h'},
        {0, 0, 0, 0},
    };
    const swim_cli_text texts[] = {{'d', &a->dir}, {'m', &a->map_path}, {0, NULL}};
    return swim_cli_parse("drive", argc, argv, "s:d:qh", opts, help, texts, own_option, a, in);
}

/* ---- the drive's own logs: track.csv and experiment.ini ------------------ */

typedef struct {
    swim_run_sink *sink;
    int quiet;
    double (*pose)[4];          /* t from the swim's start, x, y, theta (NAN: none) */
    long n_pose, cap_pose;
    double (*gait)[2];          /* each cycle's, as the board reported it */
    long n_gait, cap_gait, lost;
    double end_t;               /* the last cycle's end */
    double start_t;             /* the first cycle's start (its end less its period) */
    double gait_s;              /* the gaits' periods, summed */
    int oom;
} drive_log;

static void keep_sample(void *user, const swim_sample *s)
{
    drive_log *d = user;
    swim_run_sink_sample(d->sink, s);
    if (s->t < 0)
        return;
    if (d->n_pose == d->cap_pose) {
        long cap = d->cap_pose ? 2 * d->cap_pose : 4096;
        void *p = realloc(d->pose, sizeof *d->pose * (size_t)cap);
        if (!p) {
            d->oom = 1;
            return;
        }
        d->pose = p;
        d->cap_pose = cap;
    }
    double *row = d->pose[d->n_pose++];
    row[0] = s->t;
    row[1] = s->x;
    row[2] = s->y;
    row[3] = s->theta;
}

/* A cycle: its rows, its gait kept (a cycle whose report was lost is given
 * the gait reported after it), its line. */
static int log_cycle(void *user, const swim_loop_cycle *c)
{
    drive_log *d = user;
    if (swim_run_sink_cycle(d->sink, c))
        return 1;
    for (int w = 0; w < c->weight; w++) {
        if (d->n_gait == d->cap_gait) {
            long cap = d->cap_gait ? 2 * d->cap_gait : 1024;
            void *g = realloc(d->gait, sizeof *d->gait * (size_t)cap);
            if (!g) {
                d->oom = 1;
                return 0;
            }
            d->gait = g;
            d->cap_gait = cap;
        }
        d->gait[d->n_gait][0] = c->omega1;
        d->gait[d->n_gait++][1] = c->omega2;
    }
    d->lost += c->weight - 1;
    d->end_t = c->t;
    double period = swim_gait_period(c->omega1, c->omega2);
    if (c->k == 0)
        d->start_t = c->t - period;
    d->gait_s += c->weight * period;
    if (!d->quiet) {
        fprintf(stderr, "swim drive: cycle %d at %.1f s: waypoint %d, heading error %.1f deg, "
                "cross-track %.3f m, gait (%.2f, %.2f) rad/s", c->k + 1, c->t, c->target + 1,
                c->heading_err * 180 / M_PI, c->cross, c->omega1, c->omega2);
        if (c->estimating)
            fprintf(stderr, ", current (%.3f, %.3f) m/s", c->estimate.current_x,
                    c->estimate.current_y);
        fputc('\n', stderr);
    }
    return 0;
}

/* DATA.csv: the poses from the first cycle's start to the gaits' end, t
 * from that start (as swim fit swims the experiment). */
static void write_track(FILE *f, const drive_log *d)
{
    fputs("# swim drive: the tracker's poses in the tank's frame, t from the start of the "
          "board's first cycle\nt,x,y,theta\n", f);
    for (long i = 0; i < d->n_pose; i++) {
        double t = d->pose[i][0] - d->start_t;
        if (t < 0 || t > d->gait_s)
            continue;
        fprintf(f, "%.6f,%.6f,%.6f,", t, d->pose[i][1], d->pose[i][2]);
        if (isfinite(d->pose[i][3]))
            fprintf(f, "%.6f", d->pose[i][3]);
        fputc('\n', f);
    }
}

/* The experiment: from rest at the tracked start, each run of equal gaits
 * one segment. */
/* Cycles whose gait the board began with the one before (gait mode,
 * decided as each cycle starts): their first lobes mix the two. */
static long mixed_cycles(const swim_scenario *sc, const swim_live_found *found,
                         const drive_log *d)
{
    long mixed = 0;
    if (sc->drive.mode == SWIM_DRIVE_GAIT && found->decide == SWIM_DECIDE_AT_START)
        for (long i = 1; i < d->n_gait; i++)
            mixed += d->gait[i][0] != d->gait[i - 1][0];
    return mixed;
}

static void write_experiment(FILE *f, const swim_scenario *sc, const swim_live_found *found,
                             const drive_log *d)
{
    fprintf(f, "; swim drive %s: the gaits the board reported, cycle by cycle, from rest at the\n"
            "; pose the tracker gave (track.csv beside this file is its DATA.csv)\n", sc->path);
    long mixed = mixed_cycles(sc, found, d);
    if (mixed)
        fprintf(f, "; %ld cycles began with the gait before theirs, which came a tick or two\n"
                "; into them (decide = at_start): their first lobes mix the two, so swim fit\n"
                "; sees them only roughly; drive with decide = ahead for an exact record\n",
                mixed);
    if (d->lost)
        fprintf(f, "; %ld cycles' reports were lost: each has the gait reported after it\n",
                d->lost);
    fprintf(f, "[initial]\nx = %.6f\ny = %.6f\nheading_deg = %.4f\n\n[gait]\n", found->start.x,
            found->start.y, found->start.theta * 180 / M_PI);
    for (long i = 0; i < d->n_gait;) {
        long j = i;
        while (j < d->n_gait && d->gait[j][0] == d->gait[i][0] && d->gait[j][1] == d->gait[i][1])
            j++;
        fprintf(f, "segment = %.6f %.6f %ld\n", d->gait[i][0], d->gait[i][1], j - i);
        i = j;
    }
}

static void free_log(drive_log *d)
{
    free(d->pose);
    free(d->gait);
}

/* ---- the run -------------------------------------------------------------- */

enum { OUT_TRACK = SWIM_NOUT, OUT_EXPERIMENT, N_OUT };

static void say_found(const char *cmd, const swim_scenario *sc, const swim_live_found *f)
{
    char id[64];
    swim_identity_text(swim_identity_from_bytes(f->hello.identity), id, sizeof id);
    char desc[300] = "";
    if (strcmp(f->description, sc->link.port) != 0)
        snprintf(desc, sizeof desc, "%s, ", f->description);
    fprintf(stderr, "swim %s: the board on %s (%sopened with %s: %s) speaks link v%u, ticks at "
            "%u Hz, started by %s; servo %u us at centre, %u us per pi, %u..%u us; it stops "
            "%u ms after the host falls silent; made for %s\n", cmd, sc->link.port,
            desc, f->backend, f->backend_why, f->hello.version, f->hello.tick_hz,
            swim_host_link_cause(f->hello.reset_cause), f->hello.centre_us, f->hello.us_per_pi,
            f->hello.min_us, f->hello.max_us, f->hello.link_timeout_ms, id);
}

static int dry_run(const char *cmd, const swim_scenario *sc, swim_plant *robot,
                   const swim_live_found *f)
{
    say_found(cmd, sc, f);
    swim_pose_stats s;
    swim_live_listen(robot, 2, &s);
    char src[1100];
    swim_tracker_source_text(&sc->tracker, src, sizeof src);
    fprintf(stderr, "swim %s: the tracker (%s): %.1f poses a second, %ld lines that are not "
            "poses, the longest gap %.3f s; ", cmd, src, s.rate_hz, s.bad_lines, s.longest_gap);
    if (s.age_known)
        fprintf(stderr, "latency %.3f s median, %.3f s at 95 %%, %.3f s at most", s.age_p50,
                s.age_p95, s.age_max);
    else
        fprintf(stderr, "latency unknown ([tracker] clock = tracker)");
    fprintf(stderr, "; the robot at (%.3f, %.3f) m, heading %s%.1f deg\n", f->start.x,
            f->start.y, f->start_has_theta ? "" : "([initial]) ", f->start.theta * 180 / M_PI);
    const swim_tank_settings *k = &sc->tank;
    if (!isfinite(k->x_min) || !isfinite(k->x_max) || !isfinite(k->y_min) || !isfinite(k->y_max))
        fprintf(stderr, "swim %s: no fence: a swim would be refused until [tank] x_min, x_max, "
                "y_min and y_max give one\n", cmd);
    else
        fprintf(stderr, "swim %s: the fence x in [%g, %g], y in [%g, %g] m: the robot is %s it\n",
                cmd, k->x_min, k->x_max, k->y_min, k->y_max,
                f->start.x >= k->x_min && f->start.x <= k->x_max && f->start.y >= k->y_min &&
                        f->start.y <= k->y_max
                    ? "inside"
                    : "OUTSIDE (a swim would stop at once)");
    fprintf(stderr, "swim %s: dry run: nothing was moved\n", cmd);
    return SWIM_EXIT_OK;
}

/* The swim and its outputs (all written, or none); the exit code. */
static int swim_and_write(const char *cmd, swim_scenario *sc, const drive_args *a,
                          const swim_runner *run, const swim_live_found *found,
                          const swim_turn_table *table, drive_log *log, double t_wall)
{
    static const char *const names[N_OUT] = {"trajectory.csv", "cycles.csv", "summary.json",
                                             "plot.svg",       "track.csv",  "experiment.ini"};
    swim_outfile out[N_OUT];
    int rc = swim_cli_open_outputs(cmd, a->dir, names, N_OUT, out);
    if (rc != SWIM_EXIT_OK)
        return rc;
    swim_run_sink_begin(log->sink, out);
    sc->initial = found->start; /* the course from where the tracker has the robot */
    swim_run_course rc_course;
    swim_run_course_of(sc, &rc_course);
    swim_run_end end = {cmd, sc, &rc_course, run, {0, 0}, NULL, 0, out, N_OUT, log->sink,
                        a->dir};
    swim_status st = swim_run_time_figures(sc, rc_course.planned ? NULL : &rc_course.route,
                                           table, &end.times[0], &end.times[1]);
    if (st != SWIM_OK) {
        swim_cli_abort_outputs(out, N_OUT);
        return swim_cli_run_failed(cmd, st, 0);
    }
    swim_loop_config cfg;
    swim_run_loop_config(sc, &cfg);
    cfg.start = found->start;
    cfg.on_cycle = log_cycle;
    cfg.user = log;
    swim_loop_result res;
    st = swim_loop_run(&cfg, run->plant, run->ctrl, &rc_course.course, &res);
    end.t_wall = swim_cli_wall() - t_wall;
    end.res = &res;
    if (st == SWIM_ERR_STOPPED || log->sink->oom || log->oom) {
        swim_cli_abort_outputs(out, N_OUT);
        return swim_cli_error(cmd, SWIM_EXIT_RUN, "%s", log->sink->write_error.msg[0]
                                                            ? log->sink->write_error.msg
                                                            : "out of memory recording the run");
    }
    write_track(out[OUT_TRACK].f, log);
    write_experiment(out[OUT_EXPERIMENT].f, sc, found, log);
    long mixed = mixed_cycles(sc, found, log);
    if (mixed && !a->quiet)
        fprintf(stderr, "swim %s: note: experiment.ini: %ld of %ld cycles changed gait a tick or "
                "two after they began (decide = at_start); for a swim fit experiment, drive "
                "with -s drive.decide=ahead\n", cmd, mixed, log->n_gait);
    return swim_run_outputs_finish(&end);
}

/* What the simulation adds, which a drive does nothing with: the keys the
 * scenario gives of it, named once. */
static void warn_simulation_keys(const char *cmd, const swim_scenario *sc)
{
    static const struct {
        const char *section;
        const swim_key_table *keys;
        const char *key;
    } sim[] = {{"disturbance", NULL, NULL}, {"plant", NULL, NULL}, {"faults", NULL, NULL},
               {"tracker", &swim_tank_tracker_keys, NULL}, {"controller", NULL, "link_corruption"}};
    char all[1200] = "", some[600];
    for (size_t i = 0; i < sizeof sim / sizeof sim[0]; i++)
        if (swim_scenario_given(sc, sim[i].section, sim[i].keys, sim[i].key, some, sizeof some))
            snprintf(all + strlen(all), sizeof all - strlen(all), "%s[%s] %s", all[0] ? "; " : "",
                     sim[i].section, some);
    if (all[0])
        fprintf(stderr, "swim %s: warning: %s: the simulation's (swim run, swim tank); a real "
                "robot swims without them\n", cmd, all);
}

/* What can be checked before the port is opened (the Uno resets then):
 * the course, the fence, the outputs, the program's identity. */
static int check_before(const char *cmd, const swim_scenario *sc, const drive_args *a)
{
    static const char *const names[N_OUT] = {"trajectory.csv", "cycles.csv", "summary.json",
                                             "plot.svg",       "track.csv",  "experiment.ini"};
    if (a->dry_run)
        return SWIM_EXIT_OK;
    if (sc->waypoints.n < 1 && sc->plan.n < 1)
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s: [waypoints] needs at least one 'wp = "
                              "x y' line (or give a [plan] of steps)", sc->path);
    const swim_tank_settings *k = &sc->tank;
    if (!isfinite(k->x_min) || !isfinite(k->x_max) || !isfinite(k->y_min) ||
        !isfinite(k->y_max))
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s: [tank] x_min, x_max, y_min and y_max "
                              "are needed to move the robot: the fence it must stay in, m in "
                              "the tank's frame (--dry-run works without one)", sc->path);
    if (sc->initial.x < k->x_min || sc->initial.x > k->x_max || sc->initial.y < k->y_min ||
        sc->initial.y > k->y_max)
        fprintf(stderr, "swim %s: note: [initial] (%.3f, %.3f) m is outside the fence; the "
                "drive starts where the tracker has the robot\n", cmd, sc->initial.x,
                sc->initial.y);
    int rc = swim_cli_check_outputs(cmd, a->dir, names, N_OUT);
    if (rc != SWIM_EXIT_OK)
        return rc;
    swim_error err;
    if (sc->firmware_path[0] && swim_run_check_program(sc, &err) != SWIM_OK)
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s", err.msg);
    return SWIM_EXIT_OK;
}

/* Why the robot could not be connected: a signal's exit, a refusal's, or
 * a fault's. */
static int connect_failed(const char *cmd, swim_status st, const char *why)
{
    if (stop_signal)
        return swim_cli_error(cmd, 128 + (int)stop_signal, "%s", why);
    return swim_cli_error(cmd, st == SWIM_ERR_INVALID ? SWIM_EXIT_USAGE : SWIM_EXIT_RUN, "%s",
                          why);
}

/* With the scenario loaded: what can be checked first, the robot's parts,
 * the map, the controller, the board and the tracker found, then the swim
 * (or the dry run). */
static int drive(const char *cmd, swim_scenario *sc, const drive_args *a)
{
    swim_error err;
    swim_live_config rcfg;
    if (swim_run_live_config(sc, &rcfg, &err) != SWIM_OK)
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s", err.msg);
    int rc = check_before(cmd, sc, a);
    if (rc != SWIM_EXIT_OK)
        return rc;
    warn_simulation_keys(cmd, sc);
    double t_wall = swim_cli_wall();
    swim_map map;
    if ((rc = swim_cli_obtain_map(cmd, sc, a->map_path, &map)) != SWIM_EXIT_OK)
        return rc;
    swim_turn_table table;
    swim_runner run = {NULL, NULL};
    swim_run_sink sink;
    drive_log log = {&sink, a->quiet, NULL, 0, 0, NULL, 0, 0, 0, 0, 0, 0, 0};
    swim_status st;
    if (!swim_run_sink_make(&sink, cmd, 1)) {
        rc = swim_cli_error(cmd, SWIM_EXIT_RUN, "out of memory");
    } else if ((st = swim_turn_table_build(&table, &map)) != SWIM_OK) {
        rc = swim_cli_run_failed(cmd, st, 0);
    } else {
        swim_ctrl_config cc;
        swim_run_ctrl_config(sc, &map, &table, NULL, &cc);
        if (swim_run_drive_controller(sc, &cc, &run.ctrl, &err) != SWIM_OK)
            rc = swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s", err.msg);
    }
    if (rc == SWIM_EXIT_OK) {
        rcfg.samples = (swim_observer){.on_sample = keep_sample, .user = &log};
        rcfg.events = (swim_plant_events){swim_run_sink_event, &sink};
        rcfg.interrupted = &stop_signal;
        rcfg.longest_cycle = 2 * M_PI / map.grid.omega_min;
        swim_live_found found;
        char why[600];
        st = swim_live_connect(&rcfg, &run.plant, &found, why, sizeof why);
        if (st != SWIM_OK)
            rc = connect_failed(cmd, st, why);
        else if (a->dry_run)
            rc = dry_run(cmd, sc, run.plant, &found);
        else {
            if (!a->quiet && sc->drive.mode == SWIM_DRIVE_GAIT)
                fprintf(stderr, "swim %s: the host decides each gait %s%s%s\n", cmd,
                        found.decide == SWIM_DECIDE_AHEAD ? "a cycle ahead" : "as its cycle starts",
                        found.decide_why[0] ? ": " : "", found.decide_why);
            rc = swim_and_write(cmd, sc, a, &run, &found, &table, &log, t_wall);
        }
    }
    swim_runner_free(&run);
    swim_run_sink_free(&sink);
    free_log(&log);
    swim_map_free(&map);
    if (stop_signal && rc != 128 + (int)stop_signal)
        rc = 128 + (int)stop_signal; /* a signal ended it, whatever else did */
    return rc;
}

int swim_cmd_drive(int argc, char **argv)
{
    const char *cmd = "drive";
    swim_cli_input in = {0};
    drive_args a = {"out/drive", NULL, 0, 0};
    int rc = parse(argc, argv, &in, &a);
    if (rc != SWIM_EXIT_OK)
        return rc < 0 ? SWIM_EXIT_OK : rc;
    swim_scenario *sc = malloc(sizeof *sc);
    if (!sc)
        return swim_cli_error(cmd, SWIM_EXIT_RUN, "out of memory");
    guard_signals();
    if ((rc = swim_cli_load(cmd, &in, sc)) == SWIM_EXIT_OK)
        rc = drive(cmd, sc, &a);
    free(sc);
    return rc;
}
