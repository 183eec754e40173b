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
#include "swim_course.h"
#include "swim_map_cache.h"
#include "swim_run_setup.h"
#include "swim_csv.h"
#include "swim_plot.h"
#include "swim_runner.h"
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

/* The per-cycle columns the plot needs. */
enum { COL_T, COL_HEADING, COL_REF, COL_W1, COL_W2, COL_MEAS, NCOL };

typedef struct {
    swim_outfile *traj, *cycles;
    swim_trace *trace;
    swim_board_trace *board;    /* what a board did, for its row of the plot */
    double *col[NCOL];
    int n, cap, oom;
    swim_error write_error; /* why the run was stopped, when a write failed */
} run_sink;

/* A plant's warning is a line on stderr as it comes; the rest is plotted. */
static void on_event(void *user, const swim_plant_event *e)
{
    run_sink *k = user;
    if (e->kind == SWIM_EVENT_WARNING)
        fprintf(stderr, "swim run: warning: %s\n", e->text);
    else
        swim_board_trace_add(k->board, e);
}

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
    fprintf(k->cycles->f, "%d,%.10g,%.10g,%.10g,", c->k, c->t, c->x, c->y);
    if (isfinite(c->heading_meas)) /* a board's report lost: nothing measured */
        fprintf(k->cycles->f, "%.10g", c->heading_meas);
    fprintf(k->cycles->f, ",%.10g,%.10g,%.10g,%.10g,%d,%.1f,%s", c->heading_ref, c->heading_err,
            c->omega1, c->omega2, c->target, c->solve_us, c->status);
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
    k->col[COL_MEAS][k->n] = c->heading_meas;
    k->n++;
    return 0;
}

static double wall(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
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
        rc->course = (swim_course){swim_course_from_plan, &sc->plan, swim_course_peek_plan, NULL};
    } else {
        swim_route_init(&rc->route, &sc->route, start, sc->waypoint, sc->n_waypoints);
        rc->course = (swim_course){swim_course_from_route, &rc->route, swim_course_peek_route,
                                    swim_course_pass_route};
    }
}

/* What the controller and the plant say of themselves. */
typedef struct {
    swim_report controller, plant;
} run_reports;

/* What summary.json says of the run. */
static void summarise(const swim_scenario *sc, const run_course *rc, const swim_runner *run,
                      const double times[2], const swim_loop_result *res,
                      const run_reports *rep, double t_wall, swim_run_summary *sum)
{
    int planned = rc->planned;
    *sum = (swim_run_summary){0};
    sum->stop_reason = swim_stop_reason_name(res->stop);
    sum->scenario = sc->path;
    sum->controller = sc->kind->name;
    sum->plant = swim_plant_type_of(run->plant)->name;
    sum->error = res->failure[0] ? res->failure : NULL;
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
    sum->controller_report = run->ctrl ? &rep->controller : NULL;
    sum->plant_report = &rep->plant;
    sum->wall_s = t_wall;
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
    swim_run_plot rp = {sink->trace,         wx,
                        wy,                  sc->n_waypoints,
                        sc->route.acceptance_radius,
                        sink->col[COL_T],    sink->col[COL_HEADING],
                        sink->col[COL_REF],  sink->col[COL_W1],
                        sink->col[COL_W2],   sink->col[COL_MEAS],
                        sink->n,             sink->board};
    char title[1200];
    snprintf(title, sizeof title, "swim run %s (%s)", sc->path, controller);
    swim_plot_run(f, &rp, title);
}

/* Why a run that did not complete stopped, in a few words. */
static void why_stopped(const swim_loop_result *res, const swim_loop_settings *set,
                        const swim_controller *ctrl, char *buf, size_t size)
{
    size_t n = (size_t)snprintf(buf, size, "%s", swim_stop_reason_name(res->stop));
    if (res->stop == SWIM_STOP_NO_PROGRESS)
        n += (size_t)snprintf(buf + n, n < size ? size - n : 0,
                              ": no progress towards waypoint %d for %.0f s, %.2f m from it",
                              res->target + 1, res->stalled_s, res->distance);
    else if (res->stop == SWIM_STOP_MAX_TIME)
        n += (size_t)snprintf(buf + n, n < size ? size - n : 0, ": [run] max_time %g s reached",
                              set->max_time);
    swim_estimate e;
    if (res->stop == SWIM_STOP_NO_PROGRESS && ctrl && swim_controller_estimate(ctrl, &e) &&
        n < size)
        snprintf(buf + n, size - n, " (estimated current %.3f m/s)",
                 hypot(e.current_x, e.current_y));
}

static void say_done(const swim_run_summary *sum, const char *why, int planned, const char *dir)
{
    char solve[120] = "";
    const swim_report *r = sum->controller_report;
    if (r && swim_report_get(r, "solve_us_median", -1) >= 0)
        snprintf(solve, sizeof solve, "; solve median %.0f us, %.0f fallbacks",
                 swim_report_get(r, "solve_us_median", 0), swim_report_get(r, "fallbacks", 0));
    fprintf(stderr,
            "%s: %s, %d/%d %s in %.1f s (nominal %.1f s, lower bound %.1f s), %d cycles; heading "
            "error RMS %.2f deg (max %.1f), cross-track RMS %.3f m%s; outputs in %s\n",
            sum->scenario, why,
            planned ? sum->plan_steps_done : sum->waypoints_reached,
            planned ? sum->plan_steps_total : sum->waypoints_total,
            planned ? "plan steps" : "waypoints", sum->time_s, sum->nominal_time_s,
            sum->lower_bound_time_s, sum->cycles, sum->heading_error_rms_deg, sum->heading_error_max_deg,
            sum->crosstrack_rms_m, solve, dir);
}

enum { OUT_TRAJ, OUT_CYCLES, OUT_SUMMARY, OUT_PLOT, NOUT };
static const char *const out_names[NOUT] = {"trajectory.csv", "cycles.csv", "summary.json",
                                            "plot.svg"};

static void free_sink(run_sink *sink)
{
    free(sink->trace);
    free(sink->board);
    for (int j = 0; j < NCOL; j++)
        free(sink->col[j]);
}

/* The summary and the plot, then all four outputs committed together (or
 * none); the exit code. */
static int write_and_commit(const char *cmd, const swim_scenario *sc, const run_course *rc,
                            const swim_runner *run, const double times[2],
                            const swim_loop_result *res, double t_wall, swim_outfile *out,
                            run_sink *sink, const char *dir)
{
    run_reports rep;
    swim_report_init(&rep.controller);
    swim_report_init(&rep.plant);
    if (run->ctrl)
        swim_controller_report(run->ctrl, &rep.controller);
    swim_plant_report(run->plant, &rep.plant);
    swim_run_summary sum;
    summarise(sc, rc, run, times, res, &rep, t_wall, &sum);
    write_plot(out[OUT_PLOT].f, sc, sink, sum.controller);
    swim_error err;
    swim_outfile *all[NOUT] = {&out[0], &out[1], &out[2], &out[3]};
    if (swim_summary_write(out[OUT_SUMMARY].f, out[OUT_SUMMARY].path, &sum, &err) != SWIM_OK ||
        swim_outfile_commit_all(all, NOUT, &err) != SWIM_OK) {
        swim_cli_abort_outputs(out, NOUT);
        return swim_cli_error(cmd, SWIM_EXIT_RUN, "%s (no output changed)", err.msg);
    }
    if (res->status != SWIM_OK)
        return swim_cli_error(cmd, SWIM_EXIT_RUN, "%s (outputs so far in %s)", sum.error, dir);
    char why[300];
    why_stopped(res, &sc->run, run->ctrl, why, sizeof why);
    say_done(&sum, why, rc->planned, dir);
    return res->stop == SWIM_STOP_COMPLETED ? SWIM_EXIT_OK : SWIM_EXIT_INCOMPLETE;
}

/* Swims the course with the runner ready, writes every output and returns
 * the exit code. */
static int swim_and_write(const char *cmd, swim_scenario *sc, const swim_runner *run,
                          run_sink *sink, const swim_turn_table *table, const char *dir,
                          double t_wall)
{
    swim_outfile out[NOUT];
    int rc_exit = swim_cli_open_outputs(cmd, dir, out_names, NOUT, out);
    if (rc_exit != SWIM_EXIT_OK)
        return rc_exit;
    sink->traj = &out[OUT_TRAJ];
    sink->cycles = &out[OUT_CYCLES];
    swim_csv_trajectory_header(out[OUT_TRAJ].f);
    fputs("k,t,x,y,heading_meas,heading_ref,heading_err,omega1,omega2,wp_index,solve_us,"
          "status,est_current_x,est_current_y,est_turn_scale,est_turn_offset_deg,"
          "est_speed_scale,est_heading_bias_deg\n", out[OUT_CYCLES].f);
    run_course rc;
    course_of(sc, &rc);
    double times[2];
    swim_status tst = swim_run_time_figures(sc, rc.planned ? NULL : &rc.route, table, &times[0],
                                            &times[1]);
    if (tst != SWIM_OK) {
        swim_cli_abort_outputs(out, NOUT);
        return swim_cli_run_failed(cmd, tst, 0);
    }
    swim_loop_config cfg;
    swim_run_loop_config(sc, &cfg);
    cfg.on_cycle = on_cycle;
    cfg.user = sink;
    swim_loop_result res;
    swim_status st = swim_loop_run(&cfg, run->plant, run->ctrl, &rc.course, &res);
    t_wall = wall() - t_wall;
    if (st == SWIM_ERR_STOPPED || sink->oom) { /* nothing half-written is kept */
        swim_cli_abort_outputs(out, NOUT);
        return sink->oom ? swim_cli_error(cmd, SWIM_EXIT_RUN, "out of memory recording the cycles")
                         : swim_cli_error(cmd, SWIM_EXIT_RUN, "%s", sink->write_error.msg);
    }
    /* The model failing is an outcome of the run: what was swum is kept
     * and the summary says how it ended. */
    if (st != SWIM_OK && !res.failure[0])
        snprintf(res.failure, sizeof res.failure, "the model failed at t = %.6g s: %s", res.time,
                 swim_status_string(st));
    return write_and_commit(cmd, sc, &rc, run, times, &res, t_wall, out, sink, dir);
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
    if (swim_plant_type_of(run->plant) == &swim_plant_board)
        return;
    if (swim_faults_any(&sc->faults) || sc->link_corruption > 0)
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
    double t_wall = wall();
    int rc = swim_cli_obtain_map(cmd, sc, map_path, &map);
    if (rc != SWIM_EXIT_OK) {
        free(values);
        return rc;
    }
    swim_turn_table table;
    run_sink sink = {NULL, NULL, malloc(sizeof(swim_trace)), malloc(sizeof(swim_board_trace)),
                     {NULL}, 0, 0, 0, {{0}}};
    if ((st = swim_turn_table_build(&table, &map)) != SWIM_OK)
        rc = swim_cli_run_failed(cmd, st, 0);
    else if (!sink.trace || !sink.board)
        rc = swim_cli_error(cmd, SWIM_EXIT_RUN, "out of memory");
    if (rc == SWIM_EXIT_OK) {
        swim_trace_init(sink.trace);
        swim_board_trace_init(sink.board);
        swim_ctrl_config cc;
        swim_run_ctrl_config(sc, &map, &table, values, &cc);
        swim_runner_hooks hooks = {{.on_sample = on_sample, .user = &sink}, {on_event, &sink}};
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
    free_sink(&sink);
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
        if (sc->n_waypoints < 1 && sc->plan.n < 1)
            rc = swim_cli_error(cmd, SWIM_EXIT_USAGE,
                                "%s: [waypoints] needs at least one 'wp = x y' line (or give a "
                                "[plan] of steps)", sc->path);
        else
            rc = run_scenario(cmd, sc, a.dir, a.map_path);
    }
    free(sc);
    return rc;
}
