/* A session's end: its summary, its plot, its outputs committed together,
 * and the one line that says how it went. */
#include <math.h>
#include <stdio.h>
#include <sys/resource.h>

#include "swim_plot.h"
#include "swim_session_state.h"
#include "swim_summary.h"

/* What the controller and the plant say of themselves. */
typedef struct {
    swim_report controller, plant;
} run_reports;

/* What summary.json says of the run. */
static void summarise(const swim_session *s, const run_reports *rep, double t_wall,
                      swim_run_summary *sum)
{
    const swim_scenario *sc = s->sc;
    const swim_session_course *rc = &s->course;
    const swim_runner *run = &s->run;
    const swim_loop_result *res = &s->result.loop;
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
    sum->nominal_time_s = s->result.nominal_time;
    sum->lower_bound_time_s = s->result.lower_bound_time;
    sum->controller_report = run->ctrl ? &rep->controller : NULL;
    sum->plant_report = &rep->plant;
    sum->wall_s = t_wall;
    struct rusage ru;
    sum->max_rss_kb = getrusage(RUSAGE_SELF, &ru) == 0 ? ru.ru_maxrss : -1;
}

/* The title's result: how the run ended, in a few words. */
static void plot_result(const swim_run_summary *sum, int planned, char *buf, size_t size)
{
    snprintf(buf, size, "%s, %d/%d %s in %.1f s, cross-track RMS %.0f mm, heading error RMS %.1f deg",
             sum->completed ? "completed" : sum->stop_reason,
             planned ? sum->plan_steps_done : sum->waypoints_reached,
             planned ? sum->plan_steps_total : sum->waypoints_total,
             planned ? "steps" : "waypoints", sum->time_s, 1000 * sum->crosstrack_rms_m,
             sum->heading_error_rms_deg);
}

static void write_plot(FILE *f, const swim_session *s, const swim_run_summary *sum)
{
    const swim_scenario *sc = s->sc;
    const swim_run_sink *sink = &s->sink;
    const swim_route *route = &s->course.route;
    int planned = s->course.planned;
    double wx[SWIM_ROUTE_MAX], wy[SWIM_ROUTE_MAX], lx[SWIM_ROUTE_MAX + 1], ly[SWIM_ROUTE_MAX + 1],
        rx[SWIM_ROUTE_MAX], ry[SWIM_ROUTE_MAX];
    for (int i = 0; i < sc->waypoints.n; i++) {
        wx[i] = sc->waypoints.point[i].x;
        wy[i] = sc->waypoints.point[i].y;
    }
    int n_leg = planned ? 0 : route->n + 1, n_reached = planned ? 0 : swim_route_reached(route);
    for (int i = 0; i < n_leg; i++) {
        lx[i] = route->wp[i].x;
        ly[i] = route->wp[i].y;
    }
    for (int i = 0; i < n_reached; i++) {
        rx[i] = route->passed_at[i].x;
        ry[i] = route->passed_at[i].y;
    }
    swim_run_plot rp = {.trace = sink->trace,
                        .wp_x = wx,
                        .wp_y = wy,
                        .n_wp = sc->waypoints.n,
                        .leg_x = lx,
                        .leg_y = ly,
                        .n_leg = n_leg,
                        .reached_x = rx,
                        .reached_y = ry,
                        .n_reached = n_reached,
                        .tracked = sink->tracked,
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
                        .est_current_x = sink->col[SWIM_COL_EST_CX],
                        .est_current_y = sink->col[SWIM_COL_EST_CY],
                        .cross = sink->col[SWIM_COL_CROSS],
                        .n_cycles = sink->n,
                        .board = sink->board};
    char title[1600], result[300];
    plot_result(sum, planned, result, sizeof result);
    snprintf(title, sizeof title, "swim %s %s (%s): %s", s->o.cmd, sc->path, sum->controller,
             result);
    swim_plot_run(f, &rp, title);
}

/* Displacements or headings noisier than [estimator] position_sigma or
 * heading_sigma_deg say (a tracker, a sensor, or a map unlike the
 * robot): the user is told the figure and the key. */
static void warn_noisy_tracker(const swim_session *s)
{
    swim_estimate e;
    const swim_estimator_settings *es = &swim_scenario_mpc(s->sc)->estimator;
    if (!s->run.ctrl || !swim_controller_estimate(s->run.ctrl, &e))
        return;
    const char *took = es->tune_noise ? "the estimator took the noise it measured" :
                                        "tune_noise = false: the estimator kept the scenario's";
    if (e.displacement_sigma > 2 * es->position_sigma)
        swim_voice_say(&s->o.voice, SWIM_SAY_WARNING,
                       "%s: a cycle's displacement was %.0f mm noisy, where [estimator] "
                       "position_sigma says %.0f mm (%s): the tracker, or the map's error, is "
                       "noisier than the scenario says; with a noisy tracker set "
                       "position_sigma = %.3f",
                       s->sc->path, 1000 * e.displacement_sigma, 1000 * es->position_sigma, took,
                       e.displacement_sigma);
    double deg = 180 / M_PI;
    if (e.heading_noise > 2 * es->heading_sigma)
        swim_voice_say(&s->o.voice, SWIM_SAY_WARNING,
                       "%s: a cycle's mean heading was %.1f deg noisy, where [estimator] "
                       "heading_sigma_deg says %.1f deg (%s): set heading_sigma_deg = %.1f",
                       s->sc->path, deg * e.heading_noise, deg * es->heading_sigma, took,
                       deg * e.heading_noise);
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
static void say_done(const swim_voice *voice, const swim_run_summary *sum, const char *why,
                     int planned, const char *dir)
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
    swim_voice_say(voice, SWIM_SAY_DONE,
            "%s: %s, %d/%d %s in %.1f s (nominal %.1f s, lower bound %.1f s), %d cycles; %s%s%s; "
            "outputs in %s",
            sum->scenario, why,
            planned ? sum->plan_steps_done : sum->waypoints_reached,
            planned ? sum->plan_steps_total : sum->waypoints_total,
            planned ? "plan steps" : "waypoints", sum->time_s, sum->nominal_time_s,
            sum->lower_bound_time_s, sum->cycles, aim, solve, board, dir);
}

swim_session_end swim_session_finish(swim_session *s, double wall_s)
{
    run_reports rep;
    swim_report_init(&rep.controller);
    swim_report_init(&rep.plant);
    if (s->run.ctrl)
        swim_controller_report(s->run.ctrl, &rep.controller);
    swim_plant_report(s->run.plant, &rep.plant);
    swim_run_summary sum;
    summarise(s, &rep, wall_s, &sum);
    write_plot(s->out[SWIM_OUT_PLOT].f, s, &sum);
    swim_outfile *all[SWIM_OUT_MAX];
    for (int i = 0; i < s->n_out; i++)
        all[i] = &s->out[i];
    swim_error err;
    if (swim_summary_write(s->out[SWIM_OUT_SUMMARY].f, s->out[SWIM_OUT_SUMMARY].path, &sum,
                           &err) != SWIM_OK ||
        swim_outfile_commit_all(all, s->n_out, &err) != SWIM_OK) {
        swim_outfiles_abort(s->out, s->n_out);
        swim_error_text(&s->why, "%.1500s (no output changed)", err.msg);
        return SWIM_SESSION_ERROR;
    }
    const swim_loop_result *res = &s->result.loop;
    if (res->status != SWIM_OK) {
        swim_error_text(&s->why, "%.1000s (outputs so far in %.500s)", sum.error, s->o.dir);
        return SWIM_SESSION_FAILED;
    }
    char why[300];
    why_stopped(res, &s->sc->run, s->run.ctrl, why, sizeof why);
    say_done(&s->o.voice, &sum, why, s->course.planned, s->o.dir);
    warn_noisy_tracker(s);
    return res->stop == SWIM_STOP_COMPLETED ? SWIM_SESSION_OK : SWIM_SESSION_INCOMPLETE;
}
