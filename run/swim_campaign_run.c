/* A campaign's variant, swum with every kind on the full model. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "swim_campaign.h"
#include "swim_quantile.h"
#include "swim_session.h"
#include "swim_table_gen.h"

/* Variant v with kind k as a scenario of its own: the campaign's, with the
 * variant's waypoints, plant, water, sensor and time limit (three times
 * its course at the top speed, and a minute), no gait schedule, no hold,
 * and the MPC without its time budget (reproducible: its evaluations
 * bound it). */
static swim_status variant_scenario(const swim_campaign_parts *p, const swim_variant *v, int k,
                                    swim_scenario *vs)
{
    *vs = *p->sc;
    const swim_controller_type *t = swim_campaign_kind(k);
    vs->kind = swim_names_find(&swim_run_kinds, t->name);
    vs->controller = t;
    vs->gait_given = 0;
    swim_ctrl_mpc_settings *mpc = swim_ctrl_settings_of(&vs->ctrl, &swim_ctrl_mpc);
    mpc->mpc.max_time = 0;
    memcpy(vs->waypoints.point, v->wp, sizeof v->wp[0] * (size_t)v->n_wp);
    vs->waypoints.n = v->n_wp;
    vs->plant.lift_coeff *= v->lift_scale;
    vs->plant.drag_coeff *= v->drag_scale;
    vs->plant.inertia_total *= v->inertia_scale;
    vs->plant.flap_open_time = v->flap_open_time;
    vs->sim.sample_dt = 0;
    vs->sim.current_x = v->current_x;
    vs->sim.current_y = v->current_y;
    vs->sim.water = v->water;
    vs->sensor.heading_noise = v->heading_noise;
    vs->sensor.heading_bias = 0;
    vs->sensor.seed = (long)v->seed;
    swim_route route;
    swim_point start = {vs->initial.x, vs->initial.y};
    swim_status st = swim_route_init(&route, &vs->waypoints.settings, start, v->wp, v->n_wp);
    vs->run.max_time = 3 * (swim_route_length(&route) / p->turns->top_speed) + 60;
    vs->run.hold_cycles = 0;
    return vs->kind ? st : SWIM_ERR_INVALID;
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

/* Variant v with kind k into row: a session on the variant's scenario,
 * with the campaign's parts and no outputs. */
static swim_status swim_kind(const swim_campaign_parts *p, const swim_variant *v, int k,
                             swim_campaign_row *row)
{
    swim_scenario *vs = malloc(sizeof *vs);
    if (!vs)
        return SWIM_ERR_NOMEM;
    swim_status st = variant_scenario(p, v, k, vs);
    current_errors errors = {0};
    swim_session_parts given = {p->map, p->turns, p->table};
    swim_session_options o = {.given = &given, .on_cycle = note_current, .user = &errors};
    swim_session *s = NULL;
    swim_session_end end = SWIM_SESSION_ERROR;
    if (st == SWIM_OK && (end = swim_session_open(vs, &o, &s)) == SWIM_SESSION_OK)
        end = swim_session_swim(s);
    const swim_session_result *r = s ? swim_session_result_of(s) : NULL;
    if (st == SWIM_OK && (end == SWIM_SESSION_REFUSED || end == SWIM_SESSION_ERROR))
        st = end == SWIM_SESSION_REFUSED ? SWIM_ERR_INVALID : SWIM_ERR_NOMEM;
    if (st == SWIM_OK) {
        swim_status loop = r->loop.status;
        row->current_error_mps = median_of(&errors);
        row->variant = v->index;
        row->kind = k;
        row->seed = v->seed;
        row->completed = r->loop.completed && loop == SWIM_OK;
        row->stop = loop == SWIM_OK ? r->loop.stop : SWIM_STOP_FAILED;
        row->waypoints_reached = r->waypoints_reached;
        row->waypoints_total = v->n_wp;
        row->heading_error_rms_deg = r->loop.heading_rms * 180 / M_PI;
        row->crosstrack_rms_m = r->loop.cross_rms;
        row->time_s = r->loop.time;
        row->nominal_time_s = r->nominal_time;
        row->lower_bound_time_s = r->lower_bound_time;
    }
    free(errors.err);
    swim_session_free(s);
    free(vs);
    return st;
}

long swim_campaign_swim_shard(const swim_campaign_parts *p, unsigned long seed, long first,
                              long step, long count, swim_campaign_row *rows,
                              void (*progress)(void *user, long done, long count), void *user)
{
    swim_point start = {p->sc->initial.x, p->sc->initial.y};
    long done = 0, failed = 0;
#pragma omp parallel for schedule(dynamic)
    for (long j = 0; j < count; j++) {
        swim_variant v;
        swim_variant_draw(seed, (int)(first + j * step), start, p->turns->top_speed, &v);
        if (swim_campaign_swim(p, &v, rows + j * SWIM_CAMPAIGN_KINDS) != SWIM_OK) {
#pragma omp atomic
            failed++;
        }
#pragma omp critical(swim_campaign_progress)
        {
            done++;
            if (progress)
                progress(user, done, count);
        }
    }
    return failed;
}

swim_status swim_campaign_table(const swim_scenario *sc, const swim_map *map,
                                const swim_turn_table *turns, swim_table_values *values)
{
    swim_table *t = malloc(sizeof *t);
    int bad;
    double bad_value, top = sc->servo.max_rate / sc->servo.amplitude;
    swim_status st = t ? swim_table_generate(map, turns, &swim_scenario_mpc(sc)->mpc, 33, 9, t)
                       : SWIM_ERR_NOMEM;
    if (st == SWIM_OK)
        st = swim_table_quantise(t, SWIM_TABLE_Q15, map->grid.omega_min, top, values, &bad,
                                 &bad_value);
    free(t);
    return st;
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
