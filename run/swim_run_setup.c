/* A scenario's closed loop: its settings, its robot, its table. */
#include "swim_run_setup.h"

#include <math.h>
#include <stdlib.h>

#include "swim_table_io.h"

void swim_run_loop_config(const swim_scenario *sc, swim_loop_config *cfg)
{
    *cfg = (swim_loop_config){0};
    cfg->start = sc->initial;
    cfg->set = sc->run;
}

void swim_run_model_config(const swim_scenario *sc, swim_model_config *cfg)
{
    *cfg = (swim_model_config){0};
    cfg->robot = sc->plant;
    cfg->amplitude = sc->servo.amplitude;
    cfg->sim = sc->sim;
    cfg->sim.robot_changes = sc->plant_changes;
}

void swim_run_ctrl_config(const swim_scenario *sc, const swim_map *map,
                          const swim_turn_table *turns, const swim_table_values *table,
                          swim_ctrl_config *out)
{
    *out = (swim_ctrl_config){0};
    out->map = map;
    out->turns = turns;
    out->schedule = sc->gait_given ? &sc->gait : NULL;
    out->table = table;
}

void swim_run_blame(swim_error *err, const char *where, const char *key)
{
    char why[SWIM_ERR_MSG];
    snprintf(why, sizeof why, "%s", err->msg);
    swim_error_set(err, where, "controller", key, "%s", why);
}

swim_status swim_run_load_table(const swim_scenario *sc, swim_table_values **out,
                                swim_error *err)
{
    *out = NULL;
    if (sc->controller != &swim_ctrl_table)
        return SWIM_OK;
    if (!sc->table_path[0]) {
        swim_error_set(err, sc->path, "controller", "kind",
                       "kind = table needs table = path/to/swim_table.h (or its .csv)");
        return SWIM_ERR_INVALID;
    }
    swim_table_values *t = malloc(sizeof *t);
    if (!t) {
        swim_error_set(err, sc->path, NULL, NULL, "out of memory");
        return SWIM_ERR_NOMEM;
    }
    swim_status st = swim_table_load(sc->table_path, &sc->robot, &sc->servo, t, err);
    if (st != SWIM_OK) {
        if (st != SWIM_ERR_NOMEM)
            swim_run_blame(err, sc->table_where, "table");
        free(t);
        return st == SWIM_ERR_NOMEM ? st : SWIM_ERR_INVALID;
    }
    *out = t;
    return SWIM_OK;
}

swim_status swim_run_time_figures(const swim_scenario *sc, const swim_route *route,
                                  const swim_turn_table *turns, double *nominal, double *lower)
{
    double top = sc->servo.max_rate / sc->servo.amplitude;
    if (!route) {
        int forward = swim_plan_forward_cycles(&sc->plan), turns_n = sc->plan.n;
        for (int i = 0; i < sc->plan.n; i++)
            turns_n -= sc->plan.step[i].kind == SWIM_STEP_FORWARD;
        /* every forward cycle and at least one cycle a turn */
        *nominal = (forward + turns_n) * swim_gait_period(turns->cruise, turns->cruise);
        *lower = (forward + turns_n) * swim_gait_period(top, top);
        return SWIM_OK;
    }
    *nominal = swim_route_length(route) / turns->top_speed;
    double speed;
    swim_status st = swim_steady_speed_bound(&sc->plant, &sc->servo, &sc->steady, &speed);
    if (st != SWIM_OK)
        return st;
    *lower = swim_route_min_length(route) / (speed + hypot(sc->sim.current_x, sc->sim.current_y));
    return SWIM_OK;
}
