/* A campaign's variant, swum with every kind on the full model. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "swim_campaign.h"
#include "swim_course.h"
#include "swim_quantile.h"
#include "swim_run_setup.h"

/* The loop and robot of variant v: the scenario's, with the variant's
 * plant, current and sensor, no samples. */
static void variant_setup(const swim_scenario *sc, const swim_variant *v, double nominal,
                          swim_loop_config *cfg, swim_model_config *model,
                          swim_sensor_settings *sensor)
{
    swim_run_loop_config(sc, cfg);
    swim_run_model_config(sc, model);
    model->robot.lift_coeff *= v->lift_scale;
    model->robot.drag_coeff *= v->drag_scale;
    model->robot.inertia_total *= v->inertia_scale;
    model->robot.flap_open_time = v->flap_open_time;
    model->sim.sample_dt = 0;
    model->sim.current_x = v->current_x;
    model->sim.current_y = v->current_y;
    model->sim.water = v->water;
    *sensor = sc->sensor;
    sensor->heading_noise = v->heading_noise;
    sensor->heading_bias = 0;
    sensor->seed = (long)v->seed;
    cfg->set.max_time = 3 * nominal + 60;
    cfg->set.hold_cycles = 0;
}

/* Kind k's controller: the scenario's settings, the MPC without its time
 * budget (reproducible: the evaluations bound it), open on the cruise gait. */
static swim_status variant_controller(const swim_campaign_parts *p, int k,
                                      swim_controller **out)
{
    const swim_controller_type *t = swim_campaign_kind(k);
    swim_ctrl_config cc;
    swim_run_ctrl_config(p->sc, p->map, p->turns, p->table, &cc);
    cc.schedule = NULL;
    swim_ctrl_mpc_settings mpc = *swim_scenario_mpc(p->sc);
    mpc.mpc.max_time = 0;
    const void *settings = t == &swim_ctrl_mpc ? &mpc : swim_scenario_ctrl_settings(p->sc, t);
    char why[300];
    return swim_controller_new(t, &cc, settings, out, why, sizeof why);
}

/* The estimator's current error over a run, cycle by cycle. */
typedef struct {
    double *err;
    int n, cap;
} current_errors;

static int note_current(void *user, const swim_loop_cycle *c)
{
    current_errors *e = user;
    if (!c->estimating || !isfinite(c->current_x) || !isfinite(c->current_y))
        return 0;
    if (e->n == e->cap) {
        int cap = e->cap ? 2 * e->cap : 256;
        double *grown = realloc(e->err, sizeof(double) * (size_t)cap);
        if (!grown)
            return 0; /* the figure from the cycles so far */
        e->err = grown;
        e->cap = cap;
    }
    e->err[e->n++] = hypot(c->estimate.current_x - c->current_x,
                           c->estimate.current_y - c->current_y);
    return 0;
}

static double median_of(current_errors *e)
{
    swim_sort_doubles(e->err, e->n);
    return swim_quantile_sorted(e->err, e->n, 0.5);
}

/* Variant v with kind k into row. */
static swim_status swim_kind(const swim_campaign_parts *p, const swim_variant *v, int k,
                             swim_campaign_row *row)
{
    const swim_scenario *sc = p->sc;
    swim_route route;
    swim_point start = {sc->initial.x, sc->initial.y};
    swim_status st = swim_route_init(&route, &sc->waypoints.settings, start, v->wp, v->n_wp);
    if (st != SWIM_OK)
        return st;
    swim_route_hold_integral(&route, swim_ctrl_compensates_current(&sc->ctrl, swim_campaign_kind(k)));
    swim_course course = {swim_course_from_route, &route, swim_course_peek_route,
                          swim_course_pass_route};
    double nominal = swim_route_length(&route) / p->turns->top_speed, speed;
    swim_loop_config cfg;
    swim_model_config model;
    swim_sensor_settings sensor;
    variant_setup(sc, v, nominal, &cfg, &model, &sensor);
    if ((st = swim_steady_speed_bound(&model.robot, &sc->servo, &sc->steady, &speed)) != SWIM_OK)
        return st;
    swim_controller *ctrl;
    if ((st = variant_controller(p, k, &ctrl)) != SWIM_OK)
        return st;
    swim_plant *model_plant, *plant;
    if ((st = swim_plant_model_new(&model, &model_plant)) != SWIM_OK ||
        (st = swim_plant_sensed_new(model_plant, &sensor, &plant)) != SWIM_OK) {
        swim_controller_free(ctrl);
        return st;
    }
    current_errors errors = {0};
    cfg.on_cycle = note_current;
    cfg.user = &errors;
    swim_loop_result r;
    st = swim_loop_run(&cfg, plant, ctrl, &course, &r);
    row->current_error_mps = median_of(&errors);
    free(errors.err);
    swim_plant_free(plant);
    swim_controller_free(ctrl);
    if (st == SWIM_ERR_NOMEM)
        return st;
    row->variant = v->index;
    row->kind = k;
    row->seed = v->seed;
    row->completed = r.completed && st == SWIM_OK;
    row->stop = st == SWIM_OK ? r.stop : SWIM_STOP_FAILED;
    row->waypoints_reached = swim_route_reached(&route);
    row->waypoints_total = v->n_wp;
    row->heading_error_rms_deg = r.heading_rms * 180 / M_PI;
    row->crosstrack_rms_m = r.cross_rms;
    row->time_s = r.time;
    row->nominal_time_s = nominal;
    row->lower_bound_time_s =
        swim_route_min_length(&route) / (speed + hypot(v->current_x, v->current_y));
    return SWIM_OK;
}

swim_status swim_campaign_swim(const swim_campaign_parts *p, const swim_variant *v,
                               swim_campaign_row rows[SWIM_CAMPAIGN_KINDS])
{
    for (int k = 0; k < SWIM_CAMPAIGN_KINDS; k++) {
        swim_status st = swim_kind(p, v, k, &rows[k]);
        if (st != SWIM_OK)
            return st;
    }
    return SWIM_OK;
}
