/* swim run: a waypoint scenario in closed loop against the full model. */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>

#include "cli_common.h"

static const char *const help =
    "usage: swim run SCENARIO [-s section.key=value]... [-d OUTDIR] [--map map.csv]\n\n"
    "Swims the scenario's [waypoints] (or its [plan] of primitives: forward N,\n"
    "turn DEG, out_and_back N) in closed loop against the full model with the\n"
    "[controller] (kind = %s) and writes to OUTDIR\n"
    "(default out/run):\n"
    "  trajectory.csv  t,x,y,theta,theta_dot,phi,phi_dot,vx,vy,open_flap\n"
    "  cycles.csv      one row a cycle, the unit in each column's name (docs/\n"
    "                  outputs.md): k,t_s,x_m,y_m, the true, measured and reference\n"
    "                  heading and the error (deg, on one branch, the error within\n"
    "                  +-180), cross_track_m, the gait, wp_index, solve_us, status,\n"
    "                  the estimator's estimates, the tracker's pose and the true\n"
    "                  current\n"
    "  summary.json    stop_reason, heading error RMS and max, cross-track RMS,\n"
    "                  waypoints, time, its nominal and lower bound, estimates...\n"
    "  plot.svg        path, waypoints, headings, reference and gaits\n\n"
    "kind = firmware runs [controller] firmware = PROGRAM.elf (make firmware)\n"
    "on a simulated ATmega328P at 16 MHz (simavr): its ADC reads the heading,\n"
    "its servo pulses drive phi, the host speaks link v4 with it over its\n"
    "UART (HELLO, the course's reference, its cycles, STOP and ACK). A\n"
    "program for another chip, robot or table is refused (exit 2). Board\n"
    "faults end the run with their stop_reason (link_lost, servo_out_of_range,\n"
    "servo_mismatch, sensor_fault, failed); a restart or a lossy link is a\n"
    "warning; [faults] injects them at set times. summary.json adds the\n"
    "board's cycles, ticks, load, link_health and warnings; the plot a row\n"
    "for the board.\n\n"
    "  -s, --set S.K=V   override a scenario key (repeatable)\n"
    "  -d, --dir D       output folder (made if missing)\n"
    "      --map F       the cycle-averaged map (default: identified for the\n"
    "                    scenario and cached, see swim identify)\n"
    "  -h, --help        this text\n\n"
    "Exit 0 when the course was completed, 3 when the run ended without\n"
    "completing it (stop_reason max_time, or no_progress: no progress towards\n"
    "the waypoint for [run] progress_window s), 1 when the model failed or the\n"
    "board failed (the outputs hold what was swum), 2 on bad input.\n";

typedef struct {
    const char *dir, *map_path;
} run_args;

static int parse_options(int argc, char **argv, swim_cli_input *in, run_args *a)
{
    static const struct option opts[] = {
        {"set", required_argument, 0, 's'}, {"dir", required_argument, 0, 'd'},
        {"map", required_argument, 0, 'm'}, {"help", no_argument, 0, 'h'},
        {0, 0, 0, 0},
    };
    char kinds[200], text[4096];
    swim_names_list(&swim_run_kinds, kinds, sizeof kinds);
    snprintf(text, sizeof text, help, kinds);
    const swim_cli_text texts[] = {{'d', &a->dir}, {'m', &a->map_path}, {0, NULL}};
    return swim_cli_parse("run", argc, argv, "s:d:h", opts, text, texts, NULL, NULL, in);
}

/* With the scenario loaded: the session's parts, then the swim. */
static int run_scenario(const char *cmd, swim_scenario *sc, void *user)
{
    const run_args *a = user;
    swim_session_options o = {.cmd = cmd, .dir = a->dir, .map_path = a->map_path,
                              .voice = swim_cli_voice(cmd)};
    swim_session *s;
    swim_session_end end = swim_session_open(sc, &o, &s);
    if (end == SWIM_SESSION_OK)
        end = swim_session_swim(s);
    int rc = swim_cli_session_exit(cmd, end, s);
    swim_session_free(s);
    return rc;
}

int swim_cmd_run(int argc, char **argv)
{
    const char *cmd = "run";
    swim_cli_input in = {0};
    run_args a = {"out/run", NULL};
    int rc = parse_options(argc, argv, &in, &a);
    if (rc != SWIM_EXIT_OK)
        return rc < 0 ? SWIM_EXIT_OK : rc;
    return swim_cli_on_scenario(cmd, &in, run_scenario, &a);
}
