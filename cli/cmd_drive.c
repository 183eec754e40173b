/* swim drive: the closed loop of swim run against a real robot. */
#include <getopt.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_common.h"
#include "swim_identity.h"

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
    const swim_cli_input *in;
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

/* ---- the run -------------------------------------------------------------- */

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

/* A fleet: every robot on its [fleet] port, one tracker for all. */
static int drive_fleet(const char *cmd, const drive_args *a)
{
    swim_fleet_options o = {.dir = a->dir, .map_path = a->map_path, .interrupted = &stop_signal,
                            .voice = swim_cli_voice(cmd), .live = 1, .dry_run = a->dry_run};
    int rc = swim_cli_fleet(cmd, a->in, &o);
    return stop_signal ? 128 + (int)stop_signal : rc;
}

/* With the scenario loaded: the session's parts (what can be checked
 * before the port opens first, the robot found and checked last), then
 * the swim or the dry run. */
static int drive(const char *cmd, swim_scenario *sc, void *user)
{
    const drive_args *a = user;
    if (sc->fleet.n > 0)
        return drive_fleet(cmd, a);
    swim_session_options o = {.cmd = cmd, .plant = "robot", .dir = a->dir,
                              .map_path = a->map_path, .dry_run = a->dry_run, .quiet = a->quiet,
                              .interrupted = &stop_signal, .voice = swim_cli_voice(cmd)};
    swim_session *s;
    swim_session_end end = swim_session_open(sc, &o, &s);
    int rc;
    if (end != SWIM_SESSION_OK) {
        rc = swim_cli_session_exit(cmd, end, s);
    } else if (a->dry_run) {
        rc = dry_run(cmd, sc, swim_session_plant(s), swim_session_found(s));
    } else {
        const swim_live_found *found = swim_session_found(s);
        if (!a->quiet && sc->drive.mode == SWIM_DRIVE_GAIT)
            fprintf(stderr, "swim %s: the host decides each gait %s%s%s\n", cmd,
                    found->decide == SWIM_DECIDE_AHEAD ? "a cycle ahead" : "as its cycle starts",
                    found->decide_why[0] ? ": " : "", found->decide_why);
        rc = swim_cli_session_exit(cmd, swim_session_swim(s), s);
    }
    swim_session_free(s);
    if (stop_signal && rc != 128 + (int)stop_signal)
        rc = 128 + (int)stop_signal; /* a signal ended it, whatever else did */
    return rc;
}

int swim_cmd_drive(int argc, char **argv)
{
    const char *cmd = "drive";
    swim_cli_input in = {0};
    drive_args a = {"out/drive", NULL, 0, 0, &in};
    int rc = parse(argc, argv, &in, &a);
    if (rc != SWIM_EXIT_OK)
        return rc < 0 ? SWIM_EXIT_OK : rc;
    guard_signals();
    return swim_cli_on_scenario(cmd, &in, drive, &a);
}
