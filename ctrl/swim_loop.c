/* The closed loop: course, controller, one cycle of the plant, its measurement. */
#include "swim_loop.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>


void swim_loop_settings_default(swim_loop_settings *s)
{
    s->max_time = 600;
    s->hold_cycles = 0;
    s->progress_window = 60;
    s->progress_min = 0.05;
}

#define LOOP(f) offsetof(swim_loop_settings, f)
static const swim_key run_keys[] = {
    SWIM_KEY_R("max_time", LOOP(max_time), 1.0, 1e-3, 1e6, 0, "s",
               "no cycle starts at or after it (the last ends within a cycle of it)"),
    SWIM_KEY_I("hold_cycles", LOOP(hold_cycles), 0, 1000000, "cycles", "cycles swum after the course"),
    SWIM_KEY_R("progress_window", LOOP(progress_window), 1.0, 0, 1e6, 0,
               "s", "s without progress towards the waypoint (its circle or finish line) before "
               "the run stops (0: never)"),
    SWIM_KEY_R("progress_min", LOOP(progress_min), 1.0, 0, 1e3, 0,
               "m", "m closer to reaching the waypoint that count as progress"),
};
const swim_key_table swim_run_keys = SWIM_KEY_TABLE(run_keys);

SWIM_SECTION_DEFAULTS(run, swim_loop_settings_default)
/* the key table's ranges are its checks */
const swim_section_part swim_run_part = {"run", &swim_run_keys, NULL, 0, run_defaults, NULL};

/* The run in progress. */
typedef struct {
    const swim_loop_config *cfg;
    swim_plant *plant;
    swim_controller *ctrl;          /* NULL: the plant decides */
    const swim_course *course;
    swim_loop_result *out;
    swim_loop_tally tally;
    swim_loop_progress progress;
    swim_plant_guide guide;
    double x, y, measured;          /* measured: NAN before the first cycle */
    double x_meas, y_meas;          /* the tracker's pose of the last cycle (NAN: lost) */
    double last_heading;            /* for the guide: the start's, then the measured */
    int hold_left, done, target;
    swim_goal goal;
    double pending[2];              /* a plant with a lead: the gait committed to */
    int have_pending;
} loop;

/* The guide a streaming plant asks: the legs the robot has reached passed,
 * then the course's peek from where the robot is now, with the last
 * measured heading. */
static int guide_reference(void *user, double x, double y, double *heading_ref)
{
    const loop *L = user;
    swim_goal g;
    int target;
    if (!L->done && L->course->pass)
        L->course->pass(L->course->user, x, y);
    if (L->done || !L->course->peek ||
        L->course->peek(L->course->user, x, y, L->last_heading, &g, &target))
        return 0;
    *heading_ref = g.heading_ref;
    return 1;
}

/* The course's next goal; done when it has none (the last is held). */
static void next_goal(loop *L)
{
    swim_goal next;
    if (L->done)
        return;
    if (L->course->next(L->course->user, L->x, L->y, L->measured, &next, &L->target))
        L->done = 1;
    else
        L->goal = next;
}

/* The record of a cycle swum with the loop's goal. */
static void record(const loop *L, int k, const swim_plant_cycle *c, const swim_ctrl_decision *d,
                   swim_loop_cycle *rec)
{
    rec->k = k;
    rec->weight = c->cycles > 0 ? c->cycles : 1;
    rec->t = c->t;
    rec->x = c->x;
    rec->y = c->y;
    rec->x_meas = L->x_meas;
    rec->y_meas = L->y_meas;
    rec->current_x = c->current_x;
    rec->current_y = c->current_y;
    rec->heading_meas = c->heading_meas;
    rec->heading_ref = c->heading_ref;
    rec->heading_true = c->heading_true;
    rec->heading_err = swim_wrap_angle(c->heading_ref - c->heading_true);
    rec->cross = swim_cross_track(&L->goal.leg, c->x, c->y);
    rec->omega1 = c->omega1;
    rec->omega2 = c->omega2;
    rec->target = L->target;
    rec->solve_us = L->ctrl ? d->solve_us : 0;
    rec->status = L->done ? "hold" : L->ctrl ? d->status : c->status;
    rec->estimating = L->ctrl && swim_controller_estimate(L->ctrl, &rec->estimate);
    if (!rec->estimating)
        swim_estimate_neutral(&rec->estimate);
}

/* What the plant measured of the cycle's end; a pose lost leaves the
 * guidance on the last one it was given. */
static void track(loop *L, const swim_plant_cycle *c)
{
    L->x_meas = c->x_meas;
    L->y_meas = c->y_meas;
    if (isfinite(c->x_meas) && isfinite(c->y_meas)) {
        L->x = c->x_meas;
        L->y = c->y_meas;
    }
}

/* One cycle: the decision (the controller's, or the plant's own), the
 * plant's cycle, the measurement given back, the tallies and the row. */
static swim_status one_cycle(loop *L, int k)
{
    swim_plant_command cmd = {0};
    cmd.heading_ref = L->goal.heading_ref;
    cmd.guide = &L->guide;
    swim_ctrl_decision d = {0};
    swim_status st;
    if (L->ctrl && swim_plant_type_of(L->plant)->lead) {
        if (!L->have_pending) { /* the first cycle: the robot is at rest, idle */
            if ((st = swim_controller_decide(L->ctrl, &L->goal, &d)) != SWIM_OK)
                return st;
            L->pending[0] = d.omega1;
            L->pending[1] = d.omega2;
            L->have_pending = 1;
        }
        cmd.omega1 = L->pending[0];
        cmd.omega2 = L->pending[1];
        if ((st = swim_controller_decide_after(L->ctrl, &L->goal, cmd.omega1, cmd.omega2,
                                               &d)) != SWIM_OK)
            return st;
        cmd.next1 = L->pending[0] = d.omega1;
        cmd.next2 = L->pending[1] = d.omega2;
    } else if (L->ctrl) {
        if ((st = swim_controller_decide(L->ctrl, &L->goal, &d)) != SWIM_OK)
            return st;
        cmd.omega1 = d.omega1;
        cmd.omega2 = d.omega2;
    }
    swim_plant_cycle c;
    c.x_seen = c.y_seen = c.current_x = c.current_y = NAN;
    c.x_meas = c.y_meas = c.sensor_bias = c.pose_age = c.pose_noise = NAN;
    if ((st = swim_plant_advance(L->plant, &cmd, &c)) != SWIM_OK)
        return st;
    track(L, &c);
    L->measured = c.heading_meas; /* NAN: its report was lost */
    if (isfinite(c.heading_meas))
        L->last_heading = c.heading_meas;
    if (L->ctrl) {
        double age = isfinite(c.pose_age) ? c.pose_age : 0;
        swim_ctrl_measurement m = {c.heading_meas, L->x_meas,    L->y_meas,    c.current_x,
                                   c.current_y,    c.sensor_bias, age, c.pose_noise};
        swim_controller_observe(L->ctrl, &m);
    }
    swim_loop_cycle rec;
    record(L, k, &c, &d, &rec);
    if (!L->done)
        swim_loop_tally_cycle(&L->tally, &rec, L->out);
    if (L->cfg->on_cycle && L->cfg->on_cycle(L->cfg->user, &rec))
        return SWIM_ERR_STOPPED;
    return SWIM_OK;
}

/* How it ended, the plant stopped, the figures. */
static void finish(loop *L, swim_status st)
{
    swim_loop_result *out = L->out;
    if (out->completed && out->stop == SWIM_STOP_MAX_TIME)
        out->stop = SWIM_STOP_COMPLETED; /* max_time came during the hold */
    if (st != SWIM_OK) {
        swim_stop_reason reason;
        const char *why = swim_plant_failure(L->plant, &reason);
        out->stop = st == SWIM_ERR_STOPPED ? SWIM_STOP_FAILED : reason;
        if (why && st != SWIM_ERR_STOPPED)
            snprintf(out->failure, sizeof out->failure, "%s", why);
        /* a plant that stops a cycle at max_time (a live robot) ends the
         * run as max_time does, not as a fault */
        if (st != SWIM_ERR_STOPPED && reason == SWIM_STOP_MAX_TIME)
            st = SWIM_OK;
    }
    out->status = st;
    out->time = swim_plant_time(L->plant);
    out->target = L->target;
    out->distance = L->done ? NAN : L->goal.distance;
    swim_plant_stop(L->plant);
    swim_loop_tally_finish(&L->tally, out);
}

struct swim_loop {
    loop L;
    int k;
    swim_status st;
    int over;
};

swim_loop *swim_loop_begin(const swim_loop_config *cfg, swim_plant *plant, swim_controller *ctrl,
                           const swim_course *course, swim_loop_result *out)
{
    memset(out, 0, sizeof *out);
    swim_loop *run = calloc(1, sizeof *run);
    if (!run)
        return NULL;
    loop *L = &run->L;
    *L = (loop){.cfg = cfg, .plant = plant, .ctrl = ctrl, .course = course, .out = out};
    L->progress = (swim_loop_progress){-1, INFINITY, 0};
    L->guide = (swim_plant_guide){guide_reference, L};
    L->x = cfg->start.x;
    L->y = cfg->start.y;
    L->measured = NAN; /* no cycle swum yet */
    L->last_heading = cfg->start.theta;
    L->hold_left = cfg->set.hold_cycles;
    L->goal = swim_goal_plain(cfg->start.theta, swim_line_along(L->x, L->y, cfg->start.theta));
    if (ctrl)
        swim_controller_reset(ctrl, cfg->start);
    run->st = (ctrl != NULL) == !swim_plant_type_of(plant)->decides
                  ? swim_plant_start(plant, cfg->start)
                  : SWIM_ERR_INVALID;
    out->stop = SWIM_STOP_MAX_TIME;
    run->over = run->st != SWIM_OK;
    return run;
}

/* The run ends before this cycle: 0, as swim_loop_step returns then. */
static int over(swim_loop *run)
{
    run->over = 1;
    return 0;
}

int swim_loop_step(swim_loop *run)
{
    loop *L = &run->L;
    const swim_loop_settings *s = &L->cfg->set;
    swim_loop_result *out = L->out;
    if (run->over)
        return 0;
    int was_done = L->done;
    next_goal(L);
    if (L->done && !was_done)
        out->completed = 1;
    if (L->done && L->hold_left-- <= 0) {
        out->stop = SWIM_STOP_COMPLETED;
        return over(run);
    }
    double t = swim_plant_time(L->plant);
    if (t >= s->max_time)
        return over(run);
    if (!L->done && swim_loop_stalled(&L->progress, s, &L->goal, L->target, L->x, L->y, t, out)) {
        out->stop = SWIM_STOP_NO_PROGRESS;
        return over(run);
    }
    run->st = one_cycle(L, run->k++);
    run->over = run->st != SWIM_OK;
    return !run->over;
}

void swim_loop_halt(swim_loop *run, swim_stop_reason why)
{
    if (run->over)
        return;
    run->L.out->stop = why;
    run->over = 1;
}

double swim_loop_time(const swim_loop *run)
{
    return swim_plant_time(run->L.plant);
}

swim_status swim_loop_end(swim_loop *run)
{
    swim_status st = run->st;
    finish(&run->L, st);
    free(run);
    return st;
}

swim_status swim_loop_run(const swim_loop_config *cfg, swim_plant *plant, swim_controller *ctrl,
                          const swim_course *course, swim_loop_result *out)
{
    swim_loop *run = swim_loop_begin(cfg, plant, ctrl, course, out);
    if (!run) {
        out->status = SWIM_ERR_NOMEM;
        return SWIM_ERR_NOMEM;
    }
    while (swim_loop_step(run))
        ;
    return swim_loop_end(run);
}
