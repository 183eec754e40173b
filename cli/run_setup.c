/* A scenario's closed loop: its configuration, its controller, its table. */
#include "run_setup.h"

#include <math.h>
#include <stdlib.h>

#include "cli_common.h"
#include "swim_table_io.h"

void swim_cli_loop_config(const swim_scenario *sc, swim_loop_config *cfg)
{
    *cfg = (swim_loop_config){0};
    cfg->plant = sc->plant;
    cfg->amplitude = sc->servo.amplitude;
    cfg->sim = sc->sim;
    cfg->start = sc->initial;
    cfg->set = sc->run;
}

void swim_cli_ctrl_config(const swim_scenario *sc, const swim_map *map,
                          const swim_turn_table *turns, const swim_table_values *table,
                          swim_ctrl_config *out)
{
    *out = (swim_ctrl_config){0};
    out->map = map;
    out->turns = turns;
    out->mpc = sc->mpc;
    out->estimator = sc->estimator;
    out->pid = sc->pid;
    out->schedule = sc->gait_given ? &sc->gait : NULL;
    out->table = table;
}

int swim_cli_load_table(const char *cmd, const swim_scenario *sc, swim_table_values **out)
{
    *out = NULL;
    if (sc->controller != &swim_ctrl_table)
        return SWIM_EXIT_OK;
    if (!sc->table_path[0])
        return swim_cli_error(cmd, SWIM_EXIT_USAGE,
                              "%s: [controller] kind = table needs table = path/to/swim_table.h "
                              "(or its .csv)", sc->path);
    swim_table_values *t = malloc(sizeof *t);
    if (!t)
        return swim_cli_error(cmd, SWIM_EXIT_RUN, "out of memory");
    swim_error err;
    if (swim_table_load(sc->table_path, &sc->robot, &sc->servo, t, &err) != SWIM_OK) {
        free(t);
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s", err.msg);
    }
    *out = t;
    return SWIM_EXIT_OK;
}

swim_status swim_cli_time_figures(const swim_scenario *sc, const swim_route *route,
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

int swim_cli_controller(const char *cmd, const swim_controller_type *type,
                        const swim_ctrl_config *cfg, swim_controller **out)
{
    char why[300];
    swim_status st = swim_controller_new(type, cfg, out, why, sizeof why);
    if (st != SWIM_OK)
        return swim_cli_error(cmd, st == SWIM_ERR_NOMEM ? SWIM_EXIT_RUN : SWIM_EXIT_USAGE,
                              "[controller] kind = %s: %s", type->name, why);
    return SWIM_EXIT_OK;
}
