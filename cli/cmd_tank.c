/* swim tank: a virtual tank for swim drive, with its truth. */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli_common.h"
#include "swim_identity.h"
#include "swim_live.h"
#include "swim_runner.h"
#include "swim_summary.h"
#include "swim_tank_truth.h"

static const char *const help =
    "usage: swim tank SCENARIO --link PATH --tracker udp://127.0.0.1:PORT [--speed N]\n"
    "                 [--once] [-s section.key=value]... [-d OUTDIR]\n\n"
    "A virtual tank for testing swim drive without hardware: it makes a\n"
    "pseudo-terminal and a symlink to it at PATH (point the drive's [link] port\n"
    "there), runs the scenario's Uno program ([controller] firmware, the ELF a\n"
    "user flashes; without it the one make firmware keeps for the scenario's\n"
    "robot, build/firmware/robot-ID/swim_uno.elf) in simavr with its UART on\n"
    "that terminal, moves the full model (the scenario's plant, current and\n"
    "heading sensor) by the board's pulses, and sends the robot's poses over\n"
    "UDP to the tracker address as t,x,y,theta lines stamped with the Unix\n"
    "time of their capture, at [tracker] rate_hz with its noise (m),\n"
    "noise_deg, latency (s) and drop (share), falling silent at lost_at (s).\n"
    "The link between them goes through [faults]: link_cut_at, link_burst_at,\n"
    "link_delay, acks_lost (board times, from its start). It refuses a\n"
    "program made for another robot (exit 2, with the command that builds\n"
    "the right one).\n\n"
    "It serves one drive after another until SIGINT or SIGTERM (--once: the\n"
    "first only). Each opening of the port is a session: the robot at rest at\n"
    "[initial], the board reset (as an Uno on USB is) and started 0.5 s later,\n"
    "the session's clock from the opening. A session ends when the board has\n"
    "received STOP and centred its servo, when the drive has gone and the\n"
    "board has stopped by itself, or 60 s after [run] max_time; then OUTDIR/summary.json\n"
    "(default out/tank) is written with its truth: how it ended,\n"
    "crosstrack_rms_m, heading_error_rms_deg and time_s from the true\n"
    "positions, waypoints_reached, stop_received_s and servo_centred_s\n"
    "(session time, and as Unix times; null: never), the STOPs received, the\n"
    "poses sent and dropped.\n\n"
    "      --link PATH       the symlink to make (an existing symlink is replaced)\n"
    "      --tracker URL     udp://HOST:PORT: where the drive's [tracker] source listens\n"
    "      --speed N         run N times faster than real time (default 1; give the\n"
    "                        drive -s drive.time_scale=N too)\n"
    "      --once            end with the first session\n"
    "  -s, --set S.K=V       override a scenario key (repeatable)\n"
    "  -d, --dir D           output folder (made if missing)\n"
    "  -h, --help            this text\n\n"
    "Exit 0 when the tank ended with no session under way (--once: when its\n"
    "session's board received STOP), 3 when a session was cut short by the\n"
    "signal (--once: ended otherwise), 1 when the program or the model failed,\n"
    "2 on bad input or a refusal.\n";

typedef struct {
    const char *link, *tracker, *dir, *speed;
    int once;
    const swim_cli_input *in;
    const char *tracker_id;     /* a fleet's robot: its id first on each line */
} tank_args;

static volatile sig_atomic_t interrupted;

static void on_signal(int sig)
{
    (void)sig;
    interrupted = 1;
}

/* The tank's run: its parts, the truth of each session. */
typedef struct {
    const char *cmd;
    const swim_scenario *sc;
    const tank_args *a;
    swim_tank_config c;
    swim_tank_truth t;
    int failed;                     /* a summary could not be written */
} tank_run;

static int own_option(void *user, int opt, const char *arg)
{
    (void)arg;
    if (opt == 'o')
        ((tank_args *)user)->once = 1;
    return SWIM_EXIT_OK;
}

static int parse(int argc, char **argv, swim_cli_input *in, tank_args *a)
{
    static const struct option opts[] = {
        {"set", required_argument, 0, 's'},     {"dir", required_argument, 0, 'd'},
        {"link", required_argument, 0, 'l'},    {"tracker", required_argument, 0, 't'},
        {"speed", required_argument, 0, 'v'},   {"once", no_argument, 0, 'o'},
        {"help", no_argument, 0, 'h'},          {0, 0, 0, 0},
    };
    const swim_cli_text texts[] = {
        {'d', &a->dir}, {'l', &a->link}, {'t', &a->tracker}, {'v', &a->speed}, {0, NULL}};
    return swim_cli_parse("tank", argc, argv, "s:d:h", opts, help, texts, own_option, a, in);
}

/* No [controller] firmware: the program make firmware (and make demo)
 * keeps for the scenario's robot, build/firmware/robot-ID/swim_uno.elf,
 * when it is there; else the line that says where it looked and what
 * builds it. */
static int default_program(const char *cmd, swim_scenario *sc)
{
    if (sc->firmware_path[0])
        return SWIM_EXIT_OK;
    uint64_t id;
    int check_table;
    swim_error err;
    if (swim_runner_identity(sc, &id, &check_table, &err) != SWIM_OK)
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s", err.msg);
    char path[80];
    snprintf(path, sizeof path, "build/firmware/robot-%08x/swim_uno.elf",
             (unsigned)swim_identity_robot_part(id));
    if (access(path, R_OK) != 0)
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s: [controller] firmware is not given, and "
                              "this robot's Uno program is not in %s: build it with make "
                              "firmware SCENARIO=%s (or give -s controller.firmware=PATH)",
                              sc->path, path, sc->path);
    snprintf(sc->firmware_path, sizeof sc->firmware_path, "%s", path);
    snprintf(sc->firmware_where, sizeof sc->firmware_where, "%s", path);
    return SWIM_EXIT_OK;
}

/* The options into the tank's configuration. */
static int configure(const char *cmd, swim_scenario *sc, const tank_args *a,
                     swim_tank_config *c)
{
    swim_error err;
    if (!a->link || !a->tracker)
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "--link PATH and --tracker udp://HOST:PORT "
                              "are both needed (see swim tank --help)");
    swim_tracker_settings ts;
    char why[300] = "";
    swim_tracker_settings_default(&ts);
    if (!swim_tracker_source_parse(a->tracker, &ts, why, sizeof why))
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "--tracker: %s", why);
    if (ts.kind != SWIM_SOURCE_UDP) /* a path or -: the drive's, not the tank's */
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "--tracker: '%s' is not udp://HOST:PORT "
                              "(the tank sends its poses over UDP%s%s)", a->tracker,
                              strchr(a->tracker, ':') ? ": write udp://" : "",
                              strchr(a->tracker, ':') ? a->tracker : "");
    double speed = 1;
    if (a->speed && (!swim_parse_double(a->speed, &speed) || !(speed >= 0.1 && speed <= 1000)))
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "--speed: '%s' is not a number in 0.1..1000",
                              a->speed);
    int found = default_program(cmd, sc);
    if (found != SWIM_EXIT_OK)
        return found;
    if (swim_run_tank_config(sc, c, &err) != SWIM_OK)
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s", err.msg);
    c->link_path = a->link;
    snprintf(c->host, sizeof c->host, "%s", ts.host);
    c->port = ts.port;
    c->speed = speed;
    c->interrupted = &interrupted;
    if (a->tracker_id)
        snprintf(c->tracker_id, sizeof c->tracker_id, "%s", a->tracker_id);
    return SWIM_EXIT_OK;
}

/* A time, or "never". */
static const char *when(double t, char *buf, size_t size)
{
    if (isnan(t))
        snprintf(buf, size, "never");
    else
        snprintf(buf, size, "at %.2f s", t);
    return buf;
}

static void say_ready(void *user)
{
    tank_run *k = user;
    fprintf(stderr, "swim %s: the board's port is %s; poses go to udp://%s:%d; %g x real time; "
            "waiting for a drive to open the port\n", k->cmd, k->c.link_path, k->c.host,
            k->c.port, k->c.speed);
}

static void true_cycle(void *user, const swim_plant_cycle *c)
{
    swim_tank_truth_cycle(&((tank_run *)user)->t, c);
}

/* A session begins: its truth from the course's start. */
static void new_session(void *user)
{
    tank_run *k = user;
    swim_tank_truth_begin(&k->t, k->sc);
}

/* A session ended: its summary written (replacing the last), its line. */
static void session_done(void *user, const swim_tank_result *r)
{
    tank_run *k = user;
    static const char *const names[] = {"summary.json"};
    swim_outfile out;
    if (swim_cli_open_outputs(k->cmd, k->a->dir, names, 1, &out) != SWIM_EXIT_OK) {
        k->failed = 1;
        return;
    }
    swim_report rep;
    swim_tank_truth_report(&k->t, &k->c, r, &rep);
    swim_error err;
    if (swim_summary_write_report(out.f, out.path, &rep, &err) != SWIM_OK ||
        swim_outfile_commit(&out, &err) != SWIM_OK) {
        swim_cli_error(k->cmd, SWIM_EXIT_RUN, "%s (no output changed)", err.msg);
        k->failed = 1;
        return;
    }
    char stop[40], centred[40];
    fprintf(stderr, "swim %s: session %d %s at t = %.2f s; stop received %s, servo centred %s; "
            "true cross-track RMS %.3f m over %d cycles, %d/%d waypoints; outputs in %s\n",
            k->cmd, r->session, swim_names_name(&swim_tank_ends, r->end), r->time,
            when(r->stop_received_s, stop, sizeof stop),
            when(r->servo_centred_s, centred, sizeof centred),
            swim_report_get(&rep, "crosstrack_rms_m", 0), k->t.res.cycles,
            swim_route_reached(&k->t.route),
            k->sc->waypoints.n, k->a->dir);
}

static int run_tank(const char *cmd, swim_scenario *sc, void *user);

/* A fleet: a tank a robot, each in a process of its own (its board in a
 * simavr of its own, on its [fleet] port), all sending to the one
 * tracker address, each line its robot's [tracker] id first; a signal to
 * this one is every robot's. */
static pid_t children[SWIM_FLEET_MAX];
static int n_children;

static void stop_children(int sig)
{
    (void)sig;
    interrupted = 1;
    for (int k = 0; k < n_children; k++)
        kill(children[k], SIGTERM);
}

static int tank_fleet(const char *cmd, const swim_scenario *sc, const tank_args *a)
{
    if (a->link)
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "--link: a fleet's boards are on its [fleet] "
                              "port paths (one a robot), not one --link");
    char ids[SWIM_FLEET_MAX][SWIM_TRACKER_ID_MAX], refused[1200];
    if (swim_fleet_live_robots(sc, sc->path, ids, refused, sizeof refused) != SWIM_SESSION_OK)
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s", refused);
    struct sigaction sa = {0};
    sa.sa_handler = stop_children;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    sigaction(SIGHUP, &sa, NULL);
    fflush(NULL);
    for (int k = 0; k < sc->fleet.n; k++) {
        pid_t pid = fork();
        if (pid < 0) {
            stop_children(0);
            break;
        }
        if (pid == 0) { /* robot k's tank */
            signal(SIGINT, SIG_DFL);
            signal(SIGTERM, SIG_DFL);
            signal(SIGHUP, SIG_DFL);
            swim_scenario *own = malloc(sizeof *own);
            char why[1200], dir[1100];
            if (!own)
                _exit(SWIM_EXIT_RUN);
            swim_session_end end = swim_fleet_robot_scenario(a->in->scenario, a->in->overrides,
                                                             a->in->n_overrides, sc, k, 1, own,
                                                             why, sizeof why);
            if (end != SWIM_SESSION_OK)
                _exit(swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s", why));
            snprintf(dir, sizeof dir, "%s/robot%d", a->dir, k + 1);
            tank_args mine = *a;
            mine.link = sc->fleet.port[k];
            mine.dir = dir;
            mine.tracker_id = ids[k];
            int rc = run_tank(cmd, own, &mine);
            fflush(NULL);
            _exit(rc);
        }
        children[n_children++] = pid;
    }
    int worst = SWIM_EXIT_OK;
    for (int left = n_children; left > 0; left--) {
        int status;
        pid_t pid;
        while ((pid = wait(&status)) < 0 && errno == EINTR)
            ;
        if (pid < 0)
            break;
        int rc = WIFEXITED(status) ? WEXITSTATUS(status) : SWIM_EXIT_RUN;
        /* a robot's tank that could not begin: the fleet's cannot (one that
         * died later is a board that died: the others play on) */
        if (rc == SWIM_EXIT_USAGE && !interrupted)
            stop_children(0);
        if (rc == SWIM_EXIT_USAGE || (rc != SWIM_EXIT_OK && worst != SWIM_EXIT_USAGE &&
                                      (worst == SWIM_EXIT_OK || rc == SWIM_EXIT_RUN)))
            worst = rc;
    }
    return worst;
}

static int run_tank(const char *cmd, swim_scenario *sc, void *user)
{
    const tank_args *a = user;
    if (sc->fleet.n > 0 && !a->tracker_id)
        return tank_fleet(cmd, sc, a);
    tank_run *k = calloc(1, sizeof *k);
    if (!k)
        return swim_cli_error(cmd, SWIM_EXIT_RUN, "out of memory");
    k->cmd = cmd;
    k->sc = sc;
    k->a = a;
    static const char *const names[] = {"summary.json"};
    int rc = configure(cmd, sc, a, &k->c);
    if (rc == SWIM_EXIT_OK)
        rc = swim_cli_check_outputs(cmd, a->dir, names, 1);
    if (rc != SWIM_EXIT_OK) {
        free(k);
        return rc;
    }
    k->c.once = a->once;
    k->c.on_ready = say_ready;
    k->c.on_session = new_session;
    k->c.on_cycle = true_cycle;
    k->c.user = k;
    struct sigaction sa = {0};
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    sigaction(SIGHUP, &sa, NULL);
    swim_tank_result r;
    char why[600];
    swim_status st = swim_tank_run(&k->c, &r, session_done, why, sizeof why);
    if (st != SWIM_OK)
        rc = swim_cli_error(cmd, st == SWIM_ERR_INVALID ? SWIM_EXIT_USAGE : SWIM_EXIT_RUN, "%s",
                            why);
    else if (k->failed)
        rc = SWIM_EXIT_RUN;
    else if (r.session && r.end == SWIM_TANK_FAILED)
        rc = swim_cli_error(cmd, SWIM_EXIT_RUN, "%s", r.failure);
    else if (a->once ? r.session && r.end != SWIM_TANK_STOP_RECEIVED
                     : r.session && r.end == SWIM_TANK_INTERRUPTED)
        rc = SWIM_EXIT_INCOMPLETE;
    free(k);
    return rc;
}

int swim_cmd_tank(int argc, char **argv)
{
    const char *cmd = "tank";
    swim_cli_input in = {0};
    tank_args a = {NULL, NULL, "out/tank", NULL, 0, &in, NULL};
    int rc = parse(argc, argv, &in, &a);
    if (rc != SWIM_EXIT_OK)
        return rc < 0 ? SWIM_EXIT_OK : rc;
    return swim_cli_on_scenario(cmd, &in, run_tank, &a);
}
