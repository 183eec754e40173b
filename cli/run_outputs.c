/* What swim run and swim drive write of a closed loop. */
#include "run_outputs.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <time.h>

#include "swim_csv.h"
#include "swim_geom.h"
#include "swim_plot.h"
#include "swim_summary.h"

const char *const swim_run_out_names[SWIM_NOUT] = {"trajectory.csv", "cycles.csv",
                                                   "summary.json", "plot.svg"};

double swim_cli_wall(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

int swim_run_sink_make(swim_run_sink *k, const char *cmd, int tracked)
{
    *k = (swim_run_sink){0};
    k->cmd = cmd;
    k->tracked = tracked;
    k->trace = malloc(sizeof(swim_trace));
    k->board = malloc(sizeof(swim_board_trace));
    if (!k->trace || !k->board)
        return 0;
    swim_trace_init(k->trace);
    swim_board_trace_init(k->board);
    return 1;
}

void swim_run_sink_free(swim_run_sink *k)
{
    free(k->trace);
    free(k->board);
    for (int j = 0; j < SWIM_NCOL; j++)
        free(k->col[j]);
}

void swim_run_sink_begin(swim_run_sink *k, swim_outfile *out)
{
    k->traj = &out[SWIM_OUT_TRAJ];
    k->cycles = &out[SWIM_OUT_CYCLES];
    swim_csv_trajectory_header(k->traj->f);
    fputs(SWIM_CYCLES_COLUMNS "\n", k->cycles->f);
}

/* A plant's warning is a line on stderr as it comes; the rest is plotted. */
void swim_run_sink_event(void *user, const swim_plant_event *e)
{
    swim_run_sink *k = user;
    if (e->kind == SWIM_EVENT_WARNING)
        fprintf(stderr, "swim %s: warning: %s\n", k->cmd, e->text);
    else
        swim_board_trace_add(k->board, e);
}

void swim_run_sink_sample(void *user, const swim_sample *s)
{
    swim_run_sink *k = user;
    if (k->tracked)
        swim_csv_tracked_row(k->traj->f, s);
    else
        swim_csv_trajectory_row(k->traj->f, s);
    swim_trace_add(k->trace, s);
}

/* A number, or an empty cell for one not known. */
static void num(FILE *f, const char *fmt, double v)
{
    fputc(',', f);
    if (isfinite(v))
        fprintf(f, fmt, v);
}

/* A cycle's row, every angle in degrees, the headings on the true one's
 * branch (so that ref - meas is the error as it looks), the errors
 * wrapped to +-180; a failed write (a full disk, a size limit) stops the
 * run. */
int swim_run_sink_cycle(void *user, const swim_loop_cycle *c)
{
    swim_run_sink *k = user;
    FILE *f = k->cycles->f;
    const double deg = 180 / M_PI;
    double branch = isfinite(c->heading_true) ? c->heading_true : c->heading_meas;
    fprintf(f, "%d,%.10g,%.10g,%.10g", c->k, c->t, c->x, c->y);
    num(f, "%.8g", c->heading_true * deg);
    num(f, "%.8g", (branch + swim_wrap_angle(c->heading_meas - branch)) * deg);
    num(f, "%.8g", (branch + swim_wrap_angle(c->heading_ref - branch)) * deg);
    num(f, "%.8g", c->heading_err * deg);
    num(f, "%.8g", c->cross);
    fprintf(f, ",%.10g,%.10g,%d,%.1f,%s", c->omega1, c->omega2, c->target, c->solve_us,
            c->status);
    const swim_estimate *e = &c->estimate;
    if (c->estimating)
        fprintf(f, ",%.6g,%.6g,%.6g,%.6g,%.6g,%.6g", e->current_x, e->current_y, e->turn_scale,
                e->turn_offset * deg, e->speed_scale, e->heading_bias * deg);
    else
        fputs(",,,,,,", f);
    /* the tracker's pose and the true current: empty when there is none */
    num(f, "%.10g", c->x_meas);
    num(f, "%.10g", c->y_meas);
    num(f, "%.10g", c->current_x);
    num(f, "%.10g", c->current_y);
    fputc('\n', f);
    if (!swim_outfile_ok(k->traj, &k->write_error) || !swim_outfile_ok(k->cycles, &k->write_error))
        return 1;
    if (k->n == k->cap) {
        int cap = k->cap ? 2 * k->cap : 256;
        for (int j = 0; j < SWIM_NCOL; j++) {
            double *grown = realloc(k->col[j], sizeof(double) * cap);
            if (!grown) {
                k->oom = 1;
                return 0;
            }
            k->col[j] = grown;
        }
        k->cap = cap;
    }
    k->col[SWIM_COL_T][k->n] = c->t;
    k->col[SWIM_COL_HEADING][k->n] = c->heading_true;
    k->col[SWIM_COL_REF][k->n] = c->heading_ref;
    k->col[SWIM_COL_W1][k->n] = c->omega1;
    k->col[SWIM_COL_W2][k->n] = c->omega2;
    k->col[SWIM_COL_MEAS][k->n] = c->heading_meas;
    k->col[SWIM_COL_X][k->n] = c->x;
    k->col[SWIM_COL_Y][k->n] = c->y;
    k->col[SWIM_COL_CX][k->n] = c->current_x;
    k->col[SWIM_COL_CY][k->n] = c->current_y;
    k->col[SWIM_COL_CROSS][k->n] = c->cross;
    k->n++;
    return 0;
}


void swim_run_course_of(swim_scenario *sc, swim_run_course *rc)
{
    swim_point start = {sc->initial.x, sc->initial.y};
    rc->planned = sc->waypoints.n == 0;
    if (rc->planned) {
        swim_plan_start(&sc->plan, start, sc->initial.theta);
        rc->course = (swim_course){swim_course_from_plan, &sc->plan, swim_course_peek_plan, NULL};
    } else {
        swim_route_init(&rc->route, &sc->waypoints.settings, start, sc->waypoints.point, sc->waypoints.n);
        /* the MPC's estimator learns the current: no integral beside it */
        swim_route_hold_integral(&rc->route,
                                 swim_ctrl_compensates_current(&sc->ctrl, sc->controller));
        rc->course = (swim_course){swim_course_from_route, &rc->route, swim_course_peek_route,
                                    swim_course_pass_route};
    }
}

/* What the controller and the plant say of themselves. */
typedef struct {
    swim_report controller, plant;
} run_reports;

/* What summary.json says of the run. */
static void summarise(const swim_scenario *sc, const swim_run_course *rc, const swim_runner *run,
                      const double times[2], const swim_loop_result *res,
                      const run_reports *rep, double t_wall, swim_run_summary *sum)
{
    int planned = rc->planned;
    *sum = (swim_run_summary){0};
    sum->stop_reason = swim_stop_reason_name(res->stop);
    sum->scenario = sc->path;
    sum->controller = sc->kind->name;
    sum->plant = swim_plant_type_of(swim_plant_base(run->plant))->name;
    sum->error = res->failure[0] ? res->failure : NULL;
    sum->heading_error_rms_deg = res->heading_rms * 180 / M_PI;
    sum->heading_error_max_deg = res->heading_max * 180 / M_PI;
    sum->heading_error_rms_settled_deg = res->heading_rms_settled * 180 / M_PI;
    sum->crosstrack_rms_m = res->cross_rms;
    sum->course_error_rms_deg = res->course_rms * 180 / M_PI;
    sum->crab_angle_mean_deg = res->crab_mean * 180 / M_PI;
    sum->waypoints_reached = planned ? 0 : swim_route_reached(&rc->route);
    sum->waypoints_total = sc->waypoints.n;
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

static void write_plot(FILE *f, const swim_scenario *sc, const swim_run_sink *sink,
                       const char *controller)
{
    double wx[SWIM_ROUTE_MAX], wy[SWIM_ROUTE_MAX];
    for (int i = 0; i < sc->waypoints.n; i++) {
        wx[i] = sc->waypoints.point[i].x;
        wy[i] = sc->waypoints.point[i].y;
    }
    swim_run_plot rp = {.trace = sink->trace,
                        .wp_x = wx,
                        .wp_y = wy,
                        .n_wp = sc->waypoints.n,
                        .acceptance_radius = sc->waypoints.settings.acceptance_radius,
                        .t = sink->col[SWIM_COL_T],
                        .heading = sink->col[SWIM_COL_HEADING],
                        .reference = sink->col[SWIM_COL_REF],
                        .omega1 = sink->col[SWIM_COL_W1],
                        .omega2 = sink->col[SWIM_COL_W2],
                        .measured = sink->col[SWIM_COL_MEAS],
                        .x = sink->col[SWIM_COL_X],
                        .y = sink->col[SWIM_COL_Y],
                        .current_x = sink->col[SWIM_COL_CX],
                        .current_y = sink->col[SWIM_COL_CY],
                        .cross = sink->col[SWIM_COL_CROSS],
                        .n_cycles = sink->n,
                        .board = sink->board};
    char title[1200];
    snprintf(title, sizeof title, "swim %s %s (%s)", sink->cmd, sc->path, controller);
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

/* The one line: what the controller aims at first (the track: its
 * cross-track and course error, and the crab angle it holds for them; a
 * plan's steps: the heading), the heading error after; solve times only
 * from a kind that solves; a board's speed and load. */
static void say_done(const swim_run_summary *sum, const char *why, int planned, const char *dir)
{
    char aim[300], solve[120] = "", board[160] = "";
    const swim_report *r = sum->controller_report, *p = sum->plant_report;
    if (!planned && isfinite(sum->course_error_rms_deg))
        snprintf(aim, sizeof aim,
                 "cross-track RMS %.3f m, course error RMS %.1f deg (crab angle %.1f deg); "
                 "heading error RMS %.1f deg (max %.1f)",
                 sum->crosstrack_rms_m, sum->course_error_rms_deg, sum->crab_angle_mean_deg,
                 sum->heading_error_rms_deg, sum->heading_error_max_deg);
    else
        snprintf(aim, sizeof aim, "heading error RMS %.2f deg (max %.1f), cross-track RMS %.3f m",
                 sum->heading_error_rms_deg, sum->heading_error_max_deg, sum->crosstrack_rms_m);
    if (r && swim_report_get(r, "solve_us_median", -1) > 0)
        snprintf(solve, sizeof solve, "; solve median %.0f us, %.0f fallbacks",
                 swim_report_get(r, "solve_us_median", 0), swim_report_get(r, "fallbacks", 0));
    if (p && swim_report_get(p, "realtime_factor", -1) > 0)
        snprintf(board, sizeof board, "; the board at %.0f x real time, its busiest tick %.1f %% "
                                      "of its period",
                 swim_report_get(p, "realtime_factor", 0),
                 100 * swim_report_get(p, "firmware_max_tick_load", 0));
    fprintf(stderr,
            "%s: %s, %d/%d %s in %.1f s (nominal %.1f s, lower bound %.1f s), %d cycles; %s%s%s; "
            "outputs in %s\n",
            sum->scenario, why,
            planned ? sum->plan_steps_done : sum->waypoints_reached,
            planned ? sum->plan_steps_total : sum->waypoints_total,
            planned ? "plan steps" : "waypoints", sum->time_s, sum->nominal_time_s,
            sum->lower_bound_time_s, sum->cycles, aim, solve, board, dir);
}

int swim_run_outputs_finish(const swim_run_end *e)
{
    run_reports rep;
    swim_report_init(&rep.controller);
    swim_report_init(&rep.plant);
    if (e->run->ctrl)
        swim_controller_report(e->run->ctrl, &rep.controller);
    swim_plant_report(e->run->plant, &rep.plant);
    swim_run_summary sum;
    summarise(e->sc, e->rc, e->run, e->times, e->res, &rep, e->t_wall, &sum);
    write_plot(e->out[SWIM_OUT_PLOT].f, e->sc, e->sink, sum.controller);
    swim_error err;
    swim_outfile *all[16];
    for (int i = 0; i < e->n_out && i < 16; i++)
        all[i] = &e->out[i];
    if (swim_summary_write(e->out[SWIM_OUT_SUMMARY].f, e->out[SWIM_OUT_SUMMARY].path, &sum,
                           &err) != SWIM_OK ||
        swim_outfile_commit_all(all, e->n_out, &err) != SWIM_OK) {
        swim_cli_abort_outputs(e->out, e->n_out);
        return swim_cli_error(e->cmd, SWIM_EXIT_RUN, "%s (no output changed)", err.msg);
    }
    if (e->res->status != SWIM_OK)
        return swim_cli_error(e->cmd, SWIM_EXIT_RUN, "%s (outputs so far in %s)", sum.error,
                              e->dir);
    char why[300];
    why_stopped(e->res, &e->sc->run, e->run->ctrl, why, sizeof why);
    say_done(&sum, why, e->rc->planned, e->dir);
    return e->res->stop == SWIM_STOP_COMPLETED ? SWIM_EXIT_OK : SWIM_EXIT_INCOMPLETE;
}
