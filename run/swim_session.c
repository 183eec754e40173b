/* A closed loop from a scenario to its outputs: the parts, the swim. */
#include "swim_session.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "swim_live.h"
#include "swim_map_cache.h"
#include "swim_run_setup.h"
#include "swim_session_state.h"

static const char *const out_names[SWIM_OUT_MAX] = {"trajectory.csv", "cycles.csv",
                                                    "summary.json",   "plot.svg",
                                                    "track.csv",      "experiment.ini",
                                                    "servo.csv"};

static double wall_clock(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

__attribute__((format(printf, 3, 4)))
static swim_session_end ended(swim_session *s, swim_session_end end, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(s->why.msg, sizeof s->why.msg, fmt, ap);
    va_end(ap);
    return end;
}

/* A refusal or a failure of the parts, as its status says. */
static swim_session_end failed_with(swim_session *s, swim_status st, const swim_error *err)
{
    return ended(s, st == SWIM_ERR_INVALID ? SWIM_SESSION_REFUSED : SWIM_SESSION_ERROR, "%s",
                 err->msg);
}

static swim_session_end integration_failed(swim_session *s, swim_status st)
{
    return ended(s, SWIM_SESSION_ERROR, "integration failed at t = 0 s: %s",
                 swim_status_string(st));
}

/* ---- the parts ---------------------------------------------------------- */

static void map_note(void *user, const char *text)
{
    swim_voice_say(user, SWIM_SAY_NOTE, "%s", text);
}

static void map_progress(void *user, const char *stage, int done, int total)
{
    const swim_voice *v = user;
    v->progress(v->user, stage, done, total);
}

static swim_session_end obtain_map(swim_session *s)
{
    const swim_voice *v = &s->o.voice;
    swim_map_cache_hooks hooks = {map_note, v->progress ? map_progress : NULL, (void *)v};
    swim_error err;
    swim_status st = swim_map_obtain(s->sc, s->o.map_path, &hooks, &s->own_map, &err);
    if (st == SWIM_OK) {
        s->have_map = 1;
        s->map = &s->own_map;
        return SWIM_SESSION_OK;
    }
    if (st == SWIM_ERR_STEP_UNDERFLOW || st == SWIM_ERR_NONFINITE || st == SWIM_ERR_CHATTER)
        return integration_failed(s, st);
    return failed_with(s, st, &err);
}

/* What can be checked before anything is made: a live robot's fence,
 * outputs and program before its port opens; a course to swim. */
static swim_session_end check_first(swim_session *s)
{
    swim_error err;
    if (s->live) {
        swim_status st = swim_run_live_preflight(s->sc, s->o.dry_run, s->o.dir, out_names,
                                                 SWIM_OUT_MAX, &s->o.voice, &err);
        return st == SWIM_OK ? SWIM_SESSION_OK : failed_with(s, st, &err);
    }
    if (!s->o.course && (s->sc->fleet.n > 0 || s->sc->waypoints.n_named > 0))
        return ended(s, SWIM_SESSION_REFUSED, "%s: a fleet's scenario ([fleet] robots, a "
                     "waypoint's formation or hold) is swum by swim fleet", s->sc->path);
    if (s->sc->waypoints.n < 1 && s->sc->plan.n < 1)
        return ended(s, SWIM_SESSION_REFUSED, "%s: [waypoints] needs at least one 'wp = x y' "
                     "line (or give a [plan] of steps)", s->sc->path);
    return SWIM_SESSION_OK;
}

/* The table, the map and its inverse: given, or made. */
static swim_session_end make_parts(swim_session *s)
{
    const swim_session_parts *g = s->o.given;
    if (g) {
        s->map = g->map;
        s->turns = g->turns;
        s->table = g->table;
        s->wall0 = wall_clock();
    } else {
        swim_error err;
        swim_status st = swim_run_load_table(s->sc, &s->own_table, &err);
        if (st != SWIM_OK)
            return failed_with(s, st, &err);
        s->table = s->own_table;
        s->wall0 = wall_clock();
        swim_session_end end = obtain_map(s);
        if (end != SWIM_SESSION_OK)
            return end;
    }
    if (s->o.dir && !(s->have_sink = swim_run_sink_make(&s->sink, &s->o.voice, s->live)))
        return ended(s, SWIM_SESSION_ERROR, "out of memory");
    if (!g) {
        swim_status st = swim_turn_table_build(&s->own_turns, s->map);
        if (st != SWIM_OK)
            return integration_failed(s, st);
        s->turns = &s->own_turns;
    }
    return SWIM_SESSION_OK;
}

/* One scenario is run under every kind (campaigns, the regression): the
 * board's faults are not refused elsewhere, but said to be unused. */
static void warn_unused_faults(const swim_session *s)
{
    const swim_scenario *sc = s->sc;
    char keys[600];
    if (swim_scenario_given(sc, "tracker", &swim_tank_tracker_keys, NULL, keys, sizeof keys))
        swim_voice_say(&s->o.voice, SWIM_SAY_WARNING, "[tracker] %s: the virtual tank's (swim "
                       "tank); swim run's tracker is [disturbance] position_noise, "
                       "position_latency and position_drop", keys);
    if (swim_plant_type_of(swim_plant_base(s->run.plant)) == &swim_plant_board)
        return;
    if (swim_faults_any(&sc->faults) || sc->damage.link_corruption > 0)
        swim_voice_say(&s->o.voice, SWIM_SAY_WARNING, "[faults] and link_corruption act on the "
                       "board in the loop only (kind = firmware); kind = %s swims without them",
                       sc->kind->name);
}

/* The controller and the plant, the outputs' hooks on them. */
static swim_session_end make_runner(swim_session *s)
{
    swim_run_ctrl_config(s->sc, s->map, s->turns, s->table, &s->cc);
    swim_runner_hooks hooks = {{0}, {0}, s->o.interrupted};
    if (s->have_sink) {
        swim_drive_log_init(&s->log, &s->sink, s->o.quiet || !s->live ? NULL : &s->o.voice);
        hooks.samples = (swim_observer){.on_sample = swim_drive_log_sample, .user = &s->log};
        hooks.events = (swim_plant_events){swim_run_sink_event, &s->sink};
    }
    swim_error err;
    swim_status st = swim_runner_make(s->sc, s->maker, &s->cc, &hooks, &s->run, &err);
    if (st != SWIM_OK)
        return failed_with(s, st, &err);
    double epoch;
    s->recorded = s->have_sink && swim_plant_record(s->run.plant, &epoch) != NULL;
    s->log.keep = s->recorded;
    s->log.keep_phi = s->live;
    if (!s->live)
        warn_unused_faults(s);
    return SWIM_SESSION_OK;
}

swim_session_end swim_session_open(swim_scenario *sc, const swim_session_options *o,
                                   swim_session **out)
{
    swim_session *s = *out = calloc(1, sizeof *s);
    if (!s)
        return SWIM_SESSION_ERROR;
    s->sc = sc;
    s->o = *o;
    s->maker = swim_runner_maker(sc, o->plant);
    s->live = s->maker && !s->maker->simulated;
    swim_session_end end = check_first(s);
    if (end == SWIM_SESSION_OK)
        end = make_parts(s);
    if (end == SWIM_SESSION_OK)
        end = make_runner(s);
    return end;
}

/* ---- the swim ------------------------------------------------------------ */

static swim_status course_of(swim_scenario *sc, swim_session_course *rc)
{
    swim_point start = {sc->initial.x, sc->initial.y};
    rc->planned = sc->waypoints.n == 0;
    if (rc->planned) {
        swim_plan_start(&sc->plan, start, sc->initial.theta);
        rc->course = (swim_course){swim_course_from_plan, &sc->plan, swim_course_peek_plan, NULL};
        return SWIM_OK;
    }
    swim_status st = swim_route_init(&rc->route, &sc->waypoints.settings, start,
                                     sc->waypoints.point, sc->waypoints.n);
    /* the MPC's estimator learns the current: no integral beside it */
    swim_route_hold_integral(&rc->route, swim_ctrl_compensates_current(&sc->ctrl, sc->controller));
    rc->course = (swim_course){swim_course_from_route, &rc->route, swim_course_peek_route,
                               swim_course_pass_route};
    return st;
}

/* Each cycle to the outputs (a live robot's log first), then the caller's. */
static int session_cycle(void *user, const swim_loop_cycle *c)
{
    swim_session *s = user;
    int stop = 0;
    if (s->have_sink)
        stop = swim_drive_log_cycle(&s->log, c);
    if (!stop && s->o.on_cycle)
        stop = s->o.on_cycle(s->o.user, c);
    return stop;
}

/* How a swim without outputs ended. */
static swim_session_end end_of(const swim_loop_result *r)
{
    if (r->status == SWIM_ERR_NOMEM)
        return SWIM_SESSION_ERROR;
    if (r->status != SWIM_OK)
        return SWIM_SESSION_FAILED;
    return r->completed ? SWIM_SESSION_OK : SWIM_SESSION_INCOMPLETE;
}

/* A board's experiment for swim fit, beside the outputs: its pulses
 * replayed from its record when they can be. */
static void write_experiment(swim_session *s)
{
    const swim_live_found *found = swim_session_found(s);
    swim_experiment_facts x = {s->live ? "swim drive" : "swim run",
                               found ? found->start : s->sc->initial, NULL, 0, NAN,
                               found ? swim_drive_log_mixed(s->sc, found, &s->log) : 0};
    swim_pose_stats ps;
    if (swim_live_pose_stats(s->run.plant, &ps) && ps.age_known)
        x.latency = ps.age_p50;
    else if (!s->live)
        x.latency = 0; /* the model's own samples */
    swim_servo_replay replay;
    const swim_servo_record *rec = swim_plant_record(s->run.plant, &x.epoch);
    swim_status st = swim_servo_record_replay(rec, &replay);
    if (st == SWIM_OK)
        x.replay = &replay;
    swim_drive_log_write_track(s->out[SWIM_OUT_TRACK].f, &s->log, &x);
    swim_drive_log_write_experiment(s->out[SWIM_OUT_EXPERIMENT].f, s->sc, &s->log, &x);
    if (x.replay)
        swim_drive_log_write_servo(s->out[SWIM_OUT_SERVO].f, &replay);
    else
        fprintf(s->out[SWIM_OUT_SERVO].f, "# no record of the servo: %s\nt,width_us,phi\n",
                st == SWIM_ERR_NOMEM ? "out of memory" : replay.why);
    if (!x.replay && !s->o.quiet)
        swim_voice_say(&s->o.voice, SWIM_SAY_WARNING, "no record of the servo in "
                       "experiment.ini: %s; swim fit swims ideal lobes",
                       st == SWIM_ERR_NOMEM ? "out of memory" : replay.why);
    if (!s->o.quiet && x.replay && (replay.lost || replay.missed))
        swim_voice_say(&s->o.voice, SWIM_SAY_NOTE, "note: experiment.ini: %ld cycles' reports "
                       "lost and %ld pulses late: swim fit swims those cycles only roughly",
                       replay.lost, replay.missed);
    else if (!s->o.quiet && !x.replay && x.guessed_mixed)
        swim_voice_say(&s->o.voice, SWIM_SAY_NOTE, "note: experiment.ini: %ld of %ld cycles "
                       "changed gait a tick or two after they began (decide = at_start); for a "
                       "swim fit experiment, drive with -s drive.decide=ahead", x.guessed_mixed,
                       s->log.n_gait);
    if (x.replay)
        swim_servo_replay_free(&replay);
}

/* Water faster than the robot swims, or a course it could not swim in ten
 * times [run] max_time even at its top speed: most likely a unit mistaken
 * (a current in cm/s, waypoints in cm), said before the swim. */
static void warn_beyond_robot(const swim_session *s)
{
    const swim_scenario *sc = s->sc;
    const swim_sim_settings *w = &sc->sim;
    double top = s->turns->top_speed, c = hypot(w->current_x, w->current_y);
    for (int i = 0; i < w->water.n_changes; i++)
        c = fmax(c, hypot(w->water.change[i].vx, w->water.change[i].vy));
    if (!s->live && top > 0 && c > top) /* a live robot's water is the tank's */
        swim_voice_say(&s->o.voice, SWIM_SAY_WARNING, "[disturbance] a current of %.3g m/s is "
                       "%.3g times the robot's top speed, %.3g m/s: no course against it can be "
                       "swum (the current is in m/s: 2 cm/s is 0.02)", c, c / top, top);
    double lb = s->result.lower_bound_time, max = sc->run.max_time;
    if (!s->course.planned && isfinite(lb) && max > 0 && lb > 10 * max)
        swim_voice_say(&s->o.voice, SWIM_SAY_WARNING, "[waypoints] the course is %.4g m long: "
                       "even at its top speed (%.3g m/s) the robot needs %.4g s, over [run] "
                       "max_time (%.4g s); wp are in m", swim_route_length(&s->course.route), top,
                       lb, max);
}

/* The outputs open and the course laid from the start (a live robot's:
 * where the tracker has it). */
static swim_session_end lay_course(swim_session *s)
{
    swim_scenario *sc = s->sc;
    swim_error err;
    s->n_out = !s->o.dir ? 0 : s->recorded ? SWIM_OUT_MAX : SWIM_OUT_TRACK;
    if (s->n_out && swim_outfiles_open(s->o.dir, out_names, s->n_out, s->out, &err) != SWIM_OK) {
        s->n_out = 0;
        return ended(s, SWIM_SESSION_REFUSED, "%s", err.msg);
    }
    if (s->have_sink)
        swim_run_sink_begin(&s->sink, &s->out[SWIM_OUT_TRAJ], &s->out[SWIM_OUT_CYCLES]);
    if (s->live && s->o.course) /* a fleet's robot may have waited for the others */
        swim_live_rest_again(s->run.plant);
    const swim_live_found *found = swim_session_found(s);
    if (found)
        sc->initial = found->start;
    swim_status st = course_of(sc, &s->course);
    if (s->o.course)
        s->course.course = *s->o.course;
    if (st == SWIM_OK)
        st = swim_run_time_figures(sc, s->course.planned ? NULL : &s->course.route, s->turns,
                                   &s->result.nominal_time, &s->result.lower_bound_time);
    if (st != SWIM_OK) {
        swim_outfiles_abort(s->out, s->n_out);
        return integration_failed(s, st);
    }
    if (!s->o.quiet)
        warn_beyond_robot(s);
    return SWIM_SESSION_OK;
}

swim_session_end swim_session_begin(swim_session *s)
{
    if (s->o.dry_run || s->swum)
        return ended(s, SWIM_SESSION_ERROR, "a session swims once, and a dry run never");
    s->swum = 1;
    swim_session_end end = lay_course(s);
    if (end != SWIM_SESSION_OK)
        return end;
    swim_run_loop_config(s->sc, &s->loop_cfg);
    s->loop_cfg.on_cycle = session_cycle;
    s->loop_cfg.user = s;
    s->loop = swim_loop_begin(&s->loop_cfg, s->run.plant, s->run.ctrl, &s->course.course,
                              &s->result.loop);
    if (!s->loop) {
        swim_outfiles_abort(s->out, s->n_out);
        s->n_out = 0;
        return ended(s, SWIM_SESSION_ERROR, "out of memory");
    }
    return SWIM_SESSION_OK;
}

int swim_session_step(swim_session *s)
{
    return s->loop && swim_loop_step(s->loop);
}

void swim_session_halt(swim_session *s, swim_stop_reason why)
{
    if (s->loop)
        swim_loop_halt(s->loop, why);
}

double swim_session_time(const swim_session *s)
{
    return s->loop ? swim_loop_time(s->loop) : INFINITY;
}

void swim_session_parts_of(const swim_session *s, swim_session_parts *out)
{
    *out = (swim_session_parts){s->map, s->turns, s->table};
}

swim_controller *swim_session_controller(swim_session *s)
{
    return s->run.ctrl;
}

swim_session_end swim_session_swim(swim_session *s)
{
    swim_session_end end = swim_session_begin(s);
    if (end != SWIM_SESSION_OK)
        return end;
    while (swim_session_step(s))
        ;
    return swim_session_finish_swim(s);
}

swim_session_end swim_session_finish_swim(swim_session *s)
{
    if (!s->loop)
        return ended(s, SWIM_SESSION_ERROR, "a session finishes a swim it began");
    swim_loop_result *res = &s->result.loop;
    swim_status st = swim_loop_end(s->loop);
    s->loop = NULL;
    s->result.waypoints_reached = s->course.planned ? 0 : swim_route_reached(&s->course.route);
    if (!s->n_out)
        return end_of(res);
    if (st == SWIM_ERR_STOPPED || s->sink.oom || s->log.oom) { /* nothing half-written is kept */
        swim_outfiles_abort(s->out, s->n_out);
        return ended(s, SWIM_SESSION_ERROR, "%s", s->sink.write_error.msg[0]
                                                      ? s->sink.write_error.msg
                                                  : s->log.oom ? "out of memory recording the run"
                                                               : "out of memory recording the "
                                                                 "cycles");
    }
    /* The model failing is an outcome of the run: what was swum is kept
     * and the summary says how it ended. */
    if (st != SWIM_OK && !res->failure[0])
        snprintf(res->failure, sizeof res->failure, "the model failed at t = %.6g s: %s",
                 res->time, swim_status_string(st));
    if (s->recorded)
        write_experiment(s);
    return swim_session_finish(s, wall_clock() - s->wall0);
}

/* ---- what it tells ---------------------------------------------------------- */

const char *swim_session_why(const swim_session *s)
{
    return s ? s->why.msg : "out of memory";
}

const swim_session_result *swim_session_result_of(const swim_session *s)
{
    return &s->result;
}

swim_plant *swim_session_plant(swim_session *s)
{
    return s->run.plant;
}

const swim_live_found *swim_session_found(const swim_session *s)
{
    return s->live && s->run.plant ? swim_live_found_of(s->run.plant) : NULL;
}

void swim_session_free(swim_session *s)
{
    if (!s)
        return;
    if (s->loop) /* begun and not finished: the plant stopped */
        swim_loop_end(s->loop);
    swim_runner_free(&s->run);
    swim_outfiles_abort(s->out, s->n_out);
    if (s->have_sink)
        swim_run_sink_free(&s->sink);
    swim_drive_log_free(&s->log);
    if (s->have_map)
        swim_map_free(&s->own_map);
    free(s->own_table);
    free(s);
}
