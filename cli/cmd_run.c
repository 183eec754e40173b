/* swim run: a waypoint scenario in closed loop against the full model. */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

#include "cli_common.h"
#include "course.h"
#include "map_cache.h"
#include "run_setup.h"
#include "swim_csv.h"
#include "swim_plot.h"
#include "swim_sitl.h"
#include "swim_summary.h"

static const char *const help =
    "usage: swim run SCENARIO [-s section.key=value]... [-d OUTDIR] [--map map.csv]\n\n"
    "Swims the scenario's [waypoints] (or its [plan] of primitives: forward N,\n"
    "turn DEG, out_and_back N) in closed loop against the full model with the\n"
    "[controller] (kind = %s) and writes to OUTDIR\n"
    "(default out/run):\n"
    "  trajectory.csv  t,x,y,theta,theta_dot,phi,phi_dot,vx,vy,open_flap\n"
    "  cycles.csv      k,t,x,y,heading_meas,heading_ref,heading_err,omega1,omega2,\n"
    "                  wp_index,solve_us,status, and the estimator's est_current_x,\n"
    "                  est_current_y,est_turn_scale,est_turn_offset_deg,\n"
    "                  est_speed_scale,est_heading_bias_deg (one row a cycle)\n"
    "  summary.json    stop_reason, heading error RMS and max, cross-track RMS,\n"
    "                  waypoints, time, its nominal and lower bound, estimates...\n"
    "  plot.svg        path, waypoints, headings, reference and gaits\n\n"
    "kind = firmware runs [controller] firmware = PROGRAM.elf (make firmware)\n"
    "on a simulated ATmega328P at 16 MHz (simavr): its ADC reads the heading,\n"
    "its servo pulses drive phi, the host sends the course's reference over\n"
    "its UART; summary.json adds the board's cycles, ticks, load and frames.\n\n"
    "  -s, --set S.K=V   override a scenario key (repeatable)\n"
    "  -d, --dir D       output folder (made if missing)\n"
    "      --map F       the cycle-averaged map (default: identified for the\n"
    "                    scenario and cached, see swim identify)\n"
    "  -h, --help        this text\n\n"
    "Exit 0 when the course was completed, 3 when the run ended without\n"
    "completing it (stop_reason max_time, or no_progress: no progress towards\n"
    "the waypoint for [run] progress_window s), 1 when the model failed or the\n"
    "board stopped (the outputs hold what was swum), 2 on bad input.\n";

/* The per-cycle columns the plot needs. */
enum { COL_T, COL_HEADING, COL_REF, COL_W1, COL_W2, NCOL };

typedef struct {
    swim_outfile *traj, *cycles;
    swim_trace *trace;
    double *col[NCOL];
    int n, cap, oom;
    swim_error write_error; /* why the run was stopped, when a write failed */
} run_sink;

static void on_sample(void *user, const swim_sample *s)
{
    run_sink *k = user;
    swim_csv_trajectory_row(k->traj->f, s);
    swim_trace_add(k->trace, s);
}

/* A cycle's row; a failed write (a full disk, a size limit) stops the run. */
static int on_cycle(void *user, const swim_loop_cycle *c)
{
    run_sink *k = user;
    fprintf(k->cycles->f, "%d,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%d,%.1f,%s", c->k,
            c->t, c->x, c->y, c->heading_meas, c->heading_ref, c->heading_err, c->omega1,
            c->omega2, c->target, c->solve_us, c->status);
    const swim_estimate *e = &c->estimate;
    if (c->estimating)
        fprintf(k->cycles->f, ",%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n", e->current_x, e->current_y,
                e->turn_scale, e->turn_offset * 180 / M_PI, e->speed_scale,
                e->heading_bias * 180 / M_PI);
    else
        fputs(",,,,,,\n", k->cycles->f);
    if (!swim_outfile_ok(k->traj, &k->write_error) || !swim_outfile_ok(k->cycles, &k->write_error))
        return 1;
    if (k->n == k->cap) {
        int cap = k->cap ? 2 * k->cap : 256;
        for (int j = 0; j < NCOL; j++) {
            double *grown = realloc(k->col[j], sizeof(double) * cap);
            if (!grown) {
                k->oom = 1;
                return 0;
            }
            k->col[j] = grown;
        }
        k->cap = cap;
    }
    k->col[COL_T][k->n] = c->t;
    k->col[COL_HEADING][k->n] = c->heading_true;
    k->col[COL_REF][k->n] = c->heading_ref;
    k->col[COL_W1][k->n] = c->omega1;
    k->col[COL_W2][k->n] = c->omega2;
    k->n++;
    return 0;
}

static double wall(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* What swims the course: the host's controller in the cycle loop, or
 * (ctrl NULL) the board's program in the loop (kind = firmware). */
typedef struct {
    swim_controller *ctrl;
    const swim_scenario *sc;
    swim_sitl_result board;
} runner;

static swim_status run_course_with(runner *r, const swim_loop_config *cfg,
                                   const swim_course *course, swim_loop_result *res)
{
    if (r->ctrl)
        return swim_loop_run(cfg, r->ctrl, course, res);
    swim_sitl_config sc;
    swim_sitl_config_default(&sc);
    sc.elf = r->sc->firmware_path;
    sc.loop = *cfg;
    sc.max_rate = r->sc->servo.max_rate;
    sc.link_corruption = r->sc->link_corruption;
    sc.reference_interval = 1 / r->sc->reference_hz;
    swim_status st = swim_sitl_run(&sc, course, &r->board);
    *res = r->board.loop;
    return st;
}

/* The course: the waypoints, or a plan of primitives. */
typedef struct {
    swim_route route;
    int planned;
    swim_course course;
} run_course;

static void course_of(swim_scenario *sc, run_course *rc)
{
    swim_point start = {sc->initial.x, sc->initial.y};
    rc->planned = sc->n_waypoints == 0;
    if (rc->planned) {
        swim_plan_start(&sc->plan, start, sc->initial.theta);
        rc->course = (swim_course){swim_course_from_plan, &sc->plan, swim_course_peek_plan};
    } else {
        swim_route_init(&rc->route, &sc->route, start, sc->waypoint, sc->n_waypoints);
        rc->course = (swim_course){swim_course_from_route, &rc->route, swim_course_peek_route};
    }
}

/* What summary.json says of the run. */
static void summarise(const swim_scenario *sc, const run_course *rc, const runner *run,
                      const double times[2], const swim_loop_result *res,
                      const char *failure, double t_wall, swim_run_summary *sum)
{
    const swim_controller *ctrl = run->ctrl;
    int planned = rc->planned;
    *sum = (swim_run_summary){0};
    sum->stop_reason = swim_stop_reason_name(res->stop);
    sum->scenario = sc->path;
    sum->controller = ctrl ? swim_controller_name(ctrl) : swim_ctrl_firmware.name;
    sum->algorithm = sc->controller == &swim_ctrl_mpc ? nlopt_algorithm_to_string(sc->mpc.algorithm)
                                                      : NULL;
    sum->error = failure[0] ? failure : NULL;
    sum->heading_error_rms_deg = res->heading_rms * 180 / M_PI;
    sum->heading_error_max_deg = res->heading_max * 180 / M_PI;
    sum->heading_error_rms_settled_deg = res->heading_rms_settled * 180 / M_PI;
    sum->crosstrack_rms_m = res->cross_rms;
    sum->waypoints_reached = planned ? 0 : swim_route_reached(&rc->route);
    sum->waypoints_total = sc->n_waypoints;
    sum->waypoint_miss_max_m = planned ? 0 : swim_route_worst_miss(&rc->route);
    sum->plan_steps_done = planned ? swim_plan_steps_done(&sc->plan) : 0;
    sum->plan_steps_total = sc->plan.n;
    sum->completed = res->completed && res->status == SWIM_OK;
    sum->time_s = res->time;
    sum->cycles = res->cycles;
    sum->nominal_time_s = times[0];
    sum->lower_bound_time_s = times[1];
    sum->solve_us_median = res->solve_us_median;
    sum->solve_us_max = res->solve_us_max;
    sum->fallbacks = res->fallbacks;
    sum->rescued = res->stats.rescued;
    sum->nlopt_results = sc->controller == &swim_ctrl_mpc ? res->stats.results : NULL;
    sum->estimate = res->stats.estimating ? &res->stats.estimate : NULL;
    sum->wall_s = t_wall;
    if (!ctrl) {
        const swim_sitl_result *b = &run->board;
        sum->firmware = 1;
        sum->firmware_cycles = b->avr_cycles;
        sum->firmware_ticks = b->ticks;
        sum->firmware_pulses = b->pulses;
        sum->firmware_mean_error_rms = b->mean_error_rms;
        sum->firmware_max_tick_cycles = b->max_tick_cycles;
        sum->firmware_tick_budget_cycles = b->tick_cycles;
        sum->frames_sent = b->frames_sent;
        sum->frames_received = b->frames_received;
        sum->frames_rejected = b->frames_rejected;
        sum->board_frames_rejected = b->board_rejected;
        sum->wall_s = b->wall_s;
    }
    struct rusage ru;
    sum->max_rss_kb = getrusage(RUSAGE_SELF, &ru) == 0 ? ru.ru_maxrss : -1;
}

static void write_plot(FILE *f, const swim_scenario *sc, const run_sink *sink,
                       const char *controller)
{
    double wx[SWIM_ROUTE_MAX], wy[SWIM_ROUTE_MAX];
    for (int i = 0; i < sc->n_waypoints; i++) {
        wx[i] = sc->waypoint[i].x;
        wy[i] = sc->waypoint[i].y;
    }
    swim_run_plot rp = {sink->trace, wx, wy, sc->n_waypoints, sc->route.acceptance_radius,
                        sink->col[COL_T], sink->col[COL_HEADING], sink->col[COL_REF],
                        sink->col[COL_W1], sink->col[COL_W2], sink->n};
    char title[1200];
    snprintf(title, sizeof title, "swim run %s (%s)", sc->path, controller);
    swim_plot_run(f, &rp, title);
}

/* Why a run that did not complete stopped, in a few words. */
static void why_stopped(const swim_loop_result *res, const swim_loop_settings *set, char *buf,
                        size_t size)
{
    size_t n = (size_t)snprintf(buf, size, "%s", swim_stop_reason_name(res->stop));
    if (res->stop == SWIM_STOP_NO_PROGRESS)
        n += (size_t)snprintf(buf + n, n < size ? size - n : 0,
                              ": no progress towards waypoint %d for %.0f s, %.2f m from it",
                              res->target + 1, res->stalled_s, res->distance);
    else if (res->stop == SWIM_STOP_MAX_TIME)
        n += (size_t)snprintf(buf + n, n < size ? size - n : 0, ": [run] max_time %g s reached",
                              set->max_time);
    if (res->stop == SWIM_STOP_NO_PROGRESS && res->stats.estimating && n < size)
        snprintf(buf + n, size - n, " (estimated current %.3f m/s)",
                 hypot(res->stats.estimate.current_x, res->stats.estimate.current_y));
}

static void say_done(const swim_run_summary *sum, const char *why, int planned, const char *dir)
{
    fprintf(stderr,
            "%s: %s, %d/%d %s in %.1f s (nominal %.1f s, lower bound %.1f s), %d cycles; heading "
            "error RMS %.2f deg (max %.1f), cross-track RMS %.3f m; solve median %.0f us, "
            "%ld fallbacks; outputs in %s\n",
            sum->scenario, why,
            planned ? sum->plan_steps_done : sum->waypoints_reached,
            planned ? sum->plan_steps_total : sum->waypoints_total,
            planned ? "plan steps" : "waypoints", sum->time_s, sum->nominal_time_s,
            sum->lower_bound_time_s, sum->cycles, sum->heading_error_rms_deg, sum->heading_error_max_deg,
            sum->crosstrack_rms_m, sum->solve_us_median, sum->fallbacks, dir);
}

enum { OUT_TRAJ, OUT_CYCLES, OUT_SUMMARY, OUT_PLOT, NOUT };
static const char *const out_names[NOUT] = {"trajectory.csv", "cycles.csv", "summary.json",
                                            "plot.svg"};

static void abort_outputs(swim_outfile *out)
{
    swim_cli_abort_outputs(out, NOUT);
}

static void free_sink(run_sink *sink)
{
    free(sink->trace);
    for (int j = 0; j < NCOL; j++)
        free(sink->col[j]);
}

/* Swims the course with the controller ready, writes every output (all
 * four committed together, or none) and returns the exit code. */
static int swim_and_write(const char *cmd, swim_scenario *sc, runner *run,
                          const swim_turn_table *table, const char *dir, double t_wall)
{
    swim_outfile out[NOUT];
    int rc_exit = swim_cli_open_outputs(cmd, dir, out_names, NOUT, out);
    if (rc_exit != SWIM_EXIT_OK)
        return rc_exit;
    swim_csv_trajectory_header(out[OUT_TRAJ].f);
    fputs("k,t,x,y,heading_meas,heading_ref,heading_err,omega1,omega2,wp_index,solve_us,"
          "status,est_current_x,est_current_y,est_turn_scale,est_turn_offset_deg,"
          "est_speed_scale,est_heading_bias_deg\n", out[OUT_CYCLES].f);
    run_sink sink = {&out[OUT_TRAJ], &out[OUT_CYCLES], malloc(sizeof(swim_trace)), {NULL},
                     0, 0, 0, {{0}}};
    if (!sink.trace) {
        abort_outputs(out);
        return swim_cli_error(cmd, SWIM_EXIT_RUN, "out of memory");
    }
    swim_trace_init(sink.trace);
    run_course rc;
    course_of(sc, &rc);
    double times[2];
    swim_status tst = swim_cli_time_figures(sc, rc.planned ? NULL : &rc.route, table, &times[0],
                                            &times[1]);
    if (tst != SWIM_OK) {
        abort_outputs(out);
        free_sink(&sink);
        return swim_cli_run_failed(cmd, tst, 0);
    }
    swim_loop_config cfg;
    swim_cli_loop_config(sc, &cfg);
    cfg.observer = (swim_observer){.on_sample = on_sample, .user = &sink};
    cfg.on_cycle = on_cycle;
    cfg.user = &sink;
    swim_loop_result res;
    swim_status st = run_course_with(run, &cfg, &rc.course, &res);
    t_wall = wall() - t_wall;
    if (st == SWIM_ERR_STOPPED || sink.oom) { /* nothing half-written is kept */
        abort_outputs(out);
        free_sink(&sink);
        return sink.oom ? swim_cli_error(cmd, SWIM_EXIT_RUN, "out of memory recording the cycles")
                        : swim_cli_error(cmd, SWIM_EXIT_RUN, "%s", sink.write_error.msg);
    }

    /* The model failing is an outcome of the run: what was swum is kept
     * and the summary says how it ended. */
    char failure[300] = "";
    if (st != SWIM_OK && !run->ctrl && run->board.failure[0])
        snprintf(failure, sizeof failure, "%s", run->board.failure);
    else if (st != SWIM_OK)
        snprintf(failure, sizeof failure, "the model failed at t = %.6g s: %s", res.time,
                 swim_status_string(st));
    swim_run_summary sum;
    summarise(sc, &rc, run, times, &res, failure, t_wall, &sum);
    write_plot(out[OUT_PLOT].f, sc, &sink, sum.controller);
    swim_error err;
    swim_outfile *all[NOUT] = {&out[0], &out[1], &out[2], &out[3]};
    if (swim_summary_write(out[OUT_SUMMARY].f, out[OUT_SUMMARY].path, &sum, &err) != SWIM_OK ||
        swim_outfile_commit_all(all, NOUT, &err) != SWIM_OK) {
        abort_outputs(out);
        free_sink(&sink);
        return swim_cli_error(cmd, SWIM_EXIT_RUN, "%s (no output changed)", err.msg);
    }
    free_sink(&sink);
    char why[300];
    why_stopped(&res, &sc->run, why, sizeof why);
    if (st != SWIM_OK)
        return swim_cli_error(cmd, SWIM_EXIT_RUN, "%s (outputs so far in %s)", failure, dir);
    say_done(&sum, why, rc.planned, dir);
    return res.stop == SWIM_STOP_COMPLETED ? SWIM_EXIT_OK : SWIM_EXIT_INCOMPLETE;
}

static int parse_options(int argc, char **argv, swim_cli_input *in, const char **dir,
                         const char **map_path)
{
    static const struct option opts[] = {
        {"set", required_argument, 0, 's'}, {"dir", required_argument, 0, 'd'},
        {"map", required_argument, 0, 'm'}, {"help", no_argument, 0, 'h'},
        {0, 0, 0, 0},
    };
    const char *cmd = "run";
    int c;
    swim_cli_getopt_start();
    while ((c = getopt_long(argc, argv, "s:d:h", opts, NULL)) != -1) {
        switch (c) {
        case 's':
            if (!swim_cli_add_override(cmd, in, optarg))
                return SWIM_EXIT_USAGE;
            break;
        case 'd': *dir = optarg; break;
        case 'm': *map_path = optarg; break;
        case 'h': {
            char kinds[200];
            swim_names_list(&swim_controller_names, kinds, sizeof kinds);
            printf(help, kinds);
            return -1;
        }
        default:
            return swim_cli_bad_option(cmd, argv, optind);
        }
    }
    return swim_cli_take_scenario(cmd, argc, argv, in);
}

/* With the scenario loaded: the table, the map, the controller, the run. */
static int run_scenario(const char *cmd, swim_scenario *sc, const char *dir, const char *map_path)
{
    int board = sc->controller == &swim_ctrl_firmware;
    char why[1200];
    if (board && !sc->firmware_path[0])
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s: [controller] kind = firmware needs "
                              "firmware = path/to/program.elf", sc->path);
    if (board && swim_sitl_check_program(sc->firmware_path, why, sizeof why) != SWIM_OK)
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s: [controller] firmware: %s", sc->path,
                              why);
    swim_table_values *values;
    int rc = swim_cli_load_table(cmd, sc, &values);
    if (rc != SWIM_EXIT_OK)
        return rc;
    swim_map map;
    double t_wall = wall();
    if ((rc = swim_cli_obtain_map(cmd, sc, map_path, &map)) != SWIM_EXIT_OK) {
        free(values);
        return rc;
    }
    swim_turn_table table;
    swim_status st = swim_turn_table_build(&table, &map);
    runner run;
    memset(&run, 0, sizeof run);
    run.sc = sc;
    swim_ctrl_config cc;
    swim_cli_ctrl_config(sc, &map, &table, values, &cc);
    if (st != SWIM_OK)
        rc = swim_cli_run_failed(cmd, st, 0);
    else if (board || (rc = swim_cli_controller(cmd, sc->controller, &cc, &run.ctrl)) ==
                          SWIM_EXIT_OK)
        rc = swim_and_write(cmd, sc, &run, &table, dir, t_wall);
    swim_controller_free(run.ctrl);
    swim_map_free(&map);
    free(values);
    return rc;
}

int swim_cmd_run(int argc, char **argv)
{
    const char *cmd = "run";
    swim_cli_input in = {0};
    const char *dir = "out/run", *map_path = NULL;
    int rc = parse_options(argc, argv, &in, &dir, &map_path);
    if (rc != SWIM_EXIT_OK)
        return rc < 0 ? SWIM_EXIT_OK : rc;
    swim_scenario *sc = malloc(sizeof *sc);
    if (!sc)
        return swim_cli_error(cmd, SWIM_EXIT_RUN, "out of memory");
    if ((rc = swim_cli_load(cmd, &in, sc)) == SWIM_EXIT_OK) {
        if (sc->n_waypoints < 1 && sc->plan.n < 1)
            rc = swim_cli_error(cmd, SWIM_EXIT_USAGE,
                                "%s: [waypoints] needs at least one 'wp = x y' line (or give a "
                                "[plan] of steps)", sc->path);
        else
            rc = run_scenario(cmd, sc, dir, map_path);
    }
    free(sc);
    return rc;
}
