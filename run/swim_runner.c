/* The plants by name, and a scenario's plant and controller. */
#include "swim_runner.h"

#include <stdio.h>
#include <string.h>

#include "swim_run_setup.h"
#include "swim_sitl.h"

static swim_status make_model(const swim_scenario *sc, const swim_observer *obs,
                              swim_plant **out, swim_error *err)
{
    swim_model_config m;
    swim_run_model_config(sc, &m);
    if (obs)
        m.observer = *obs;
    swim_status st = swim_plant_model_new(&m, out);
    if (st != SWIM_OK)
        swim_error_set(err, sc->path, NULL, NULL, "out of memory");
    return st;
}

/* kind = firmware: the program, checked to be one for the board. */
static swim_status make_board(const swim_scenario *sc, const swim_observer *obs,
                              swim_plant **out, swim_error *err)
{
    char why[1200];
    if (!sc->firmware_path[0]) {
        swim_error_set(err, sc->path, NULL, NULL,
                       "[controller] kind = firmware needs firmware = path/to/program.elf");
        return SWIM_ERR_INVALID;
    }
    if (swim_sitl_check_program(sc->firmware_path, why, sizeof why) != SWIM_OK) {
        swim_error_set(err, sc->path, "controller", "firmware", "%s", why);
        return SWIM_ERR_INVALID;
    }
    swim_sitl_config c;
    swim_sitl_config_default(&c);
    c.elf = sc->firmware_path;
    swim_run_model_config(sc, &c.model);
    if (obs)
        c.model.observer = *obs;
    c.max_rate = sc->servo.max_rate;
    c.link_corruption = sc->link_corruption;
    c.reference_interval = 1 / sc->reference_hz;
    c.seed = sc->run.seed;
    swim_status st = swim_sitl_new(&c, out);
    if (st != SWIM_OK)
        swim_error_set(err, sc->path, NULL, NULL, "out of memory");
    return st;
}

static const swim_plant_maker makers[] = {{"model", make_model}, {"board", make_board}};
const swim_names swim_plant_makers = SWIM_NAMES(makers);

swim_status swim_runner_make(const swim_scenario *sc, const swim_ctrl_config *cc,
                             const swim_observer *obs, swim_runner *out, swim_error *err)
{
    *out = (swim_runner){NULL, NULL};
    const swim_plant_maker *m = swim_names_find(&swim_plant_makers, sc->kind->plant);
    if (!m) {
        swim_error_set(err, sc->path, "controller", "kind", "no plant '%s'", sc->kind->plant);
        return SWIM_ERR_INVALID;
    }
    if (sc->controller) {
        char why[600];
        swim_status st = swim_controller_new(sc->controller, cc,
                                             swim_scenario_ctrl_settings(sc, sc->controller),
                                             &out->ctrl, why, sizeof why);
        if (st != SWIM_OK) {
            swim_error_set(err, sc->path, NULL, NULL, "[controller] kind = %s: %s",
                           sc->controller->name, why);
            return st;
        }
    }
    swim_status st = m->make(sc, obs, &out->plant, err);
    if (st != SWIM_OK)
        swim_runner_free(out);
    return st;
}

void swim_runner_free(swim_runner *r)
{
    swim_controller_free(r->ctrl);
    swim_plant_free(r->plant);
    *r = (swim_runner){NULL, NULL};
}
