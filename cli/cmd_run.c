/* swim run: a waypoint scenario in closed loop against the full model. */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "run_outputs.h"
#include "swim_map_cache.h"
#include "swim_run_setup.h"
#include "swim_sitl.h"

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
    "its servo pulses drive phi, the host speaks link v2 with it over its\n"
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

/* Swims the course with the runner ready, writes every output and returns
 * the exit code. */
static int swim_and_write(const char *cmd, swim_scenario *sc, const swim_runner *run,
                          swim_run_sink *sink, const swim_turn_table *table, const char *dir,
                          double t_wall)
{
    swim_outfile out[SWIM_NOUT];
    int rc_exit = swim_cli_open_outputs(cmd, dir, swim_run_out_names, SWIM_NOUT, out);
    if (rc_exit != SWIM_EXIT_OK)
        return rc_exit;
    swim_run_sink_begin(sink, out);
    swim_run_course rc;
    swim_run_course_of(sc, &rc);
    swim_run_end end = {cmd, sc, &rc, run, {0, 0}, NULL, 0, out, SWIM_NOUT, sink, dir};
    swim_status tst = swim_run_time_figures(sc, rc.planned ? NULL : &rc.route, table,
                                            &end.times[0], &end.times[1]);
    if (tst != SWIM_OK) {
        swim_cli_abort_outputs(out, SWIM_NOUT);
        return swim_cli_run_failed(cmd, tst, 0);
    }
    swim_loop_config cfg;
    swim_run_loop_config(sc, &cfg);
    cfg.on_cycle = swim_run_sink_cycle;
    cfg.user = sink;
    swim_loop_result res;
    swim_status st = swim_loop_run(&cfg, run->plant, run->ctrl, &rc.course, &res);
    end.t_wall = swim_cli_wall() - t_wall;
    end.res = &res;
    if (st == SWIM_ERR_STOPPED || sink->oom) { /* nothing half-written is kept */
        swim_cli_abort_outputs(out, SWIM_NOUT);
        return sink->oom ? swim_cli_error(cmd, SWIM_EXIT_RUN, "out of memory recording the cycles")
                         : swim_cli_error(cmd, SWIM_EXIT_RUN, "%s", sink->write_error.msg);
    }
    /* The model failing is an outcome of the run: what was swum is kept
     * and the summary says how it ended. */
    if (st != SWIM_OK && !res.failure[0])
        snprintf(res.failure, sizeof res.failure, "the model failed at t = %.6g s: %s", res.time,
                 swim_status_string(st));
    return swim_run_outputs_finish(&end);
}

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

/* With the scenario loaded: the table, the map, the runner (plant and
 * controller, each checked before any output), the run. */
/* One scenario is run under every kind (campaigns, the regression): the
 * board's faults are not refused elsewhere, but said to be unused. */
static void warn_unused_faults(const char *cmd, const swim_scenario *sc, const swim_runner *run)
{
    char keys[600];
    if (swim_scenario_given(sc, "tracker", &swim_tank_tracker_keys, NULL, keys, sizeof keys))
        fprintf(stderr, "swim %s: warning: [tracker] %s: the virtual tank's (swim tank); swim "
                "run's tracker is [disturbance] position_noise, position_latency and "
                "position_drop\n", cmd, keys);
    if (swim_plant_type_of(swim_plant_base(run->plant)) == &swim_plant_board)
        return;
    if (swim_faults_any(&sc->faults) || sc->damage.link_corruption > 0)
        fprintf(stderr, "swim %s: warning: [faults] and link_corruption act on the board in the "
                "loop only (kind = firmware); kind = %s swims without them\n", cmd,
                sc->kind->name);
}

static int run_scenario(const char *cmd, swim_scenario *sc, const char *dir, const char *map_path)
{
    swim_error err;
    swim_table_values *values;
    swim_status st = swim_run_load_table(sc, &values, &err);
    if (st != SWIM_OK)
        return swim_cli_error(cmd, st == SWIM_ERR_NOMEM ? SWIM_EXIT_RUN : SWIM_EXIT_USAGE, "%s",
                              err.msg);
    swim_map map;
    double t_wall = swim_cli_wall();
    int rc = swim_cli_obtain_map(cmd, sc, map_path, &map);
    if (rc != SWIM_EXIT_OK) {
        free(values);
        return rc;
    }
    swim_turn_table table;
    swim_run_sink sink;
    if (!swim_run_sink_make(&sink, cmd, 0))
        rc = swim_cli_error(cmd, SWIM_EXIT_RUN, "out of memory");
    else if ((st = swim_turn_table_build(&table, &map)) != SWIM_OK)
        rc = swim_cli_run_failed(cmd, st, 0);
    if (rc == SWIM_EXIT_OK) {
        swim_ctrl_config cc;
        swim_run_ctrl_config(sc, &map, &table, values, &cc);
        swim_runner_hooks hooks = {{.on_sample = swim_run_sink_sample, .user = &sink},
                                   {swim_run_sink_event, &sink}};
        swim_runner run;
        if ((st = swim_runner_make(sc, &cc, &hooks, &run, &err)) != SWIM_OK)
            rc = swim_cli_error(cmd, st == SWIM_ERR_NOMEM ? SWIM_EXIT_RUN : SWIM_EXIT_USAGE, "%s",
                                err.msg);
        else {
            warn_unused_faults(cmd, sc, &run);
            rc = swim_and_write(cmd, sc, &run, &sink, &table, dir, t_wall);
        }
        swim_runner_free(&run);
    }
    swim_run_sink_free(&sink);
    swim_map_free(&map);
    free(values);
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
    swim_scenario *sc = malloc(sizeof *sc);
    if (!sc)
        return swim_cli_error(cmd, SWIM_EXIT_RUN, "out of memory");
    if ((rc = swim_cli_load(cmd, &in, sc)) == SWIM_EXIT_OK) {
        if (sc->waypoints.n < 1 && sc->plan.n < 1)
            rc = swim_cli_error(cmd, SWIM_EXIT_USAGE,
                                "%s: [waypoints] needs at least one 'wp = x y' line (or give a "
                                "[plan] of steps)", sc->path);
        else
            rc = run_scenario(cmd, sc, a.dir, a.map_path);
    }
    free(sc);
    return rc;
}
