/* The plants by name, and a scenario's plant and controller. */
#include "swim_runner.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "swim_fingerprint.h"
#include "swim_link.h"
#include "swim_run_setup.h"
#include "swim_sitl.h"
#include "swim_table_io.h"

static swim_status check_board_program(const swim_scenario *sc, uint64_t *identity,
                                       int *check_table, swim_error *err);

static swim_status make_model(const swim_scenario *sc, const swim_ctrl_config *cc,
                              const swim_runner_hooks *hooks, swim_plant **out, swim_error *err)
{
    (void)cc;
    swim_model_config m;
    swim_run_model_config(sc, &m);
    if (hooks)
        m.observer = hooks->samples;
    swim_status st = swim_plant_model_new(&m, out);
    if (st != SWIM_OK)
        swim_error_set(err, sc->path, NULL, NULL, "out of memory");
    return st;
}

swim_status swim_runner_identity(const swim_scenario *sc, uint64_t *identity, int *check_table,
                                 swim_error *err)
{
    uint32_t table = 0;
    *check_table = sc->table_path[0] != 0;
    if (*check_table) {
        swim_table_values *v = malloc(sizeof *v);
        swim_status st = v ? swim_table_load(sc->table_path, &sc->robot, &sc->servo, v, err)
                           : SWIM_ERR_NOMEM;
        if (st == SWIM_OK)
            table = swim_fingerprint_table(v);
        else if (st != SWIM_ERR_NOMEM)
            swim_run_blame(err, sc->table_where, "table");
        free(v);
        if (st != SWIM_OK)
            return st == SWIM_ERR_NOMEM ? st : SWIM_ERR_INVALID;
    }
    *identity = swim_identity_make(
        swim_fingerprint_robot(&sc->robot, sc->servo.amplitude, sc->servo.max_rate), table);
    return SWIM_OK;
}

swim_status swim_run_check_program(const swim_scenario *sc, swim_error *err)
{
    uint64_t identity;
    int check_table;
    return check_board_program(sc, &identity, &check_table, err);
}

/* The program: one for the ATmega328P, with the scenario's identity. */
static swim_status check_board_program(const swim_scenario *sc, uint64_t *identity,
                                       int *check_table, swim_error *err)
{
    char why[1200];
    swim_program prog;
    if (!sc->firmware_path[0]) {
        swim_error_set(err, sc->path, NULL, NULL,
                       "[controller] kind = firmware needs firmware = path/to/program.elf");
        return SWIM_ERR_INVALID;
    }
    if (swim_sitl_check_program(sc->firmware_path, &prog, why, sizeof why) != SWIM_OK) {
        swim_error_set(err, sc->firmware_where, "controller", "firmware", "%s", why);
        return SWIM_ERR_INVALID;
    }
    if (!prog.has_identity) {
        swim_error_set(err, sc->firmware_where, "controller", "firmware", "%s keeps no swim_identity: "
                       "not a program make firmware builds", sc->firmware_path);
        return SWIM_ERR_INVALID;
    }
    if (prog.link_version != SWIM_LINK_VERSION) {
        char was[64] = "v2 or older (it keeps no swim_link_version)";
        if (prog.link_version)
            snprintf(was, sizeof was, "v%d", prog.link_version);
        swim_error_set(err, sc->firmware_where, "controller", "firmware", "%s speaks link %s; "
                       "this swimctl speaks v%d: build it again with make firmware SCENARIO=%s",
                       sc->firmware_path, was, SWIM_LINK_VERSION, sc->path);
        return SWIM_ERR_INVALID;
    }
    swim_status st = swim_runner_identity(sc, identity, check_table, err);
    if (st != SWIM_OK)
        return st;
    int robot_ok = swim_identity_robot_part(prog.identity) == swim_identity_robot_part(*identity);
    int table_ok = swim_identity_table_part(prog.identity) == swim_identity_table_part(*identity);
    if (!robot_ok || (*check_table && !table_ok)) {
        char was[64], want[64];
        swim_identity_text(prog.identity, was, sizeof was);
        if (*check_table)
            swim_identity_text(*identity, want, sizeof want);
        else /* no table named: only the robot part is the scenario's */
            snprintf(want, sizeof want, "robot %08x",
                     (unsigned)swim_identity_robot_part(*identity));
        swim_error_set(err, sc->firmware_where, "controller", "firmware", "%s was made for another %s "
                       "(it is %s; the scenario's is %s): build it for this scenario with "
                       "make firmware SCENARIO=%s", sc->firmware_path,
                       robot_ok ? "table" : "robot", was, want, sc->path);
        return SWIM_ERR_INVALID;
    }
    return SWIM_OK;
}

void swim_run_board_config(const swim_scenario *sc, const swim_map *map, swim_sitl_config *c)
{
    swim_sitl_config_default(c);
    c->elf = sc->firmware_path;
    swim_run_model_config(sc, &c->model);
    c->max_rate = sc->servo.max_rate;
    c->link_corruption = sc->damage.link_corruption;
    c->reference_interval = 1 / sc->host.reference_hz;
    c->seed = sc->sensor.seed;
    c->faults = sc->faults;
    c->map = map;
}

/* kind = firmware: the program, checked to be one for the board and for
 * this scenario's robot (and table, when it names one). */
static swim_status make_board(const swim_scenario *sc, const swim_ctrl_config *cc,
                              const swim_runner_hooks *hooks, swim_plant **out, swim_error *err)
{
    swim_sitl_config c;
    swim_run_board_config(sc, cc->map, &c);
    swim_status st = check_board_program(sc, &c.identity, &c.check_table, err);
    if (st != SWIM_OK)
        return st;
    c.check_robot = 1;
    if (hooks) {
        c.model.observer = hooks->samples;
        c.events = hooks->events;
    }
    if ((st = swim_sitl_new(&c, out)) != SWIM_OK)
        swim_error_set(err, sc->path, NULL, NULL, "out of memory");
    return st;
}

swim_status swim_run_live_config(const swim_scenario *sc, swim_live_config *c,
                                 swim_error *err)
{
    memset(c, 0, sizeof *c);
    if (!sc->link.port[0]) {
        swim_error_set(err, sc->path, "link", "port", "is not given: the robot's serial port "
                       "(/dev/ttyACM0, or a virtual tank's --link)");
        return SWIM_ERR_INVALID;
    }
    if (sc->tracker.kind == SWIM_SOURCE_NONE) {
        swim_error_set(err, sc->path, "tracker", "source", "is not given: udp://HOST:PORT, a "
                       "FIFO, a file to replay or -");
        return SWIM_ERR_INVALID;
    }
    c->link = sc->link;
    c->drive = sc->drive;
    c->tracker = sc->tracker;
    c->tank = sc->tank;
    swim_host_link_settings_default(&c->host);
    int check_table = 0;
    swim_status st = swim_runner_identity(sc, &c->host.identity, &check_table, err);
    if (st != SWIM_OK)
        return st;
    c->host.check_robot = 1;
    c->host.check_table = check_table;
    c->reference_interval = 1 / sc->host.reference_hz;
    c->max_time = sc->run.max_time;
    c->start_heading = sc->initial.theta;
    return SWIM_OK;
}

/* A live robot: the tracker and the board on its port found and checked
 * (swim_live_connect); the user's flag stops it. */
static swim_status make_robot(const swim_scenario *sc, const swim_ctrl_config *cc,
                              const swim_runner_hooks *hooks, swim_plant **out, swim_error *err)
{
    swim_live_config c;
    swim_status st = swim_run_live_config(sc, &c, err);
    if (st != SWIM_OK)
        return st;
    if (hooks) {
        c.samples = hooks->samples;
        c.events = hooks->events;
        c.interrupted = hooks->interrupted;
    }
    c.longest_cycle = 2 * M_PI / cc->map->grid.omega_min;
    swim_live_found found;
    char why[600];
    if ((st = swim_live_connect(&c, out, &found, why, sizeof why)) != SWIM_OK) {
        if (st == SWIM_ERR_INVALID && strstr(why, "was made for")) /* its identity: the fix */
            swim_error_text(err, "%s: build this scenario's program with make firmware "
                            "SCENARIO=%s and flash it (the virtual tank, swim tank %s, runs the "
                            "one make firmware keeps for its robot)", why, sc->path, sc->path);
        else
            swim_error_text(err, "%s", st == SWIM_ERR_NOMEM ? "out of memory" : why);
    }
    return st;
}

/* The controller of a live robot's gait mode: the scenario's kind, which
 * must be the host's (kind = firmware is mode = reference); none in
 * reference mode, where the board's table steers. */
static swim_status robot_controller(const swim_scenario *sc, const swim_ctrl_config *cc,
                                    swim_controller **out, swim_error *err);

static const swim_plant_maker makers[] = {
    {"model", make_model, NULL, 1},
    {"board", make_board, NULL, 1},
    {"robot", make_robot, robot_controller, 0},
};
const swim_names swim_plant_makers = SWIM_NAMES(makers);

const swim_plant_maker *swim_runner_maker(const swim_scenario *sc, const char *plant)
{
    return swim_names_find(&swim_plant_makers, plant ? plant : sc->kind->plant);
}

/* The run kind's controller, none when the plant decides. */
static swim_status kind_controller(const swim_scenario *sc, const swim_ctrl_config *cc,
                                   swim_controller **out, swim_error *err)
{
    *out = NULL;
    if (!sc->controller)
        return SWIM_OK;
    char why[600];
    swim_status st = swim_controller_new(sc->controller, cc,
                                         swim_scenario_ctrl_settings(sc, sc->controller), out,
                                         why, sizeof why);
    if (st != SWIM_OK)
        swim_error_set(err, sc->path, NULL, NULL, "[controller] kind = %s: %s",
                       sc->controller->name, why);
    return st;
}

static swim_status robot_controller(const swim_scenario *sc, const swim_ctrl_config *cc,
                                    swim_controller **out, swim_error *err)
{
    *out = NULL;
    if (sc->drive.mode == SWIM_DRIVE_REFERENCE)
        return SWIM_OK;
    if (!sc->controller) {
        swim_error_set(err, sc->path, "controller", "kind", "[drive] mode = gait is the host's "
                       "controller (kind = mpc, pid, open or table); kind = firmware, the "
                       "board's table, is [drive] mode = reference");
        return SWIM_ERR_INVALID;
    }
    return kind_controller(sc, cc, out, err);
}

swim_status swim_runner_make(const swim_scenario *sc, const swim_plant_maker *m,
                             const swim_ctrl_config *cc, const swim_runner_hooks *hooks,
                             swim_runner *out, swim_error *err)
{
    *out = (swim_runner){NULL, NULL};
    if (!m) {
        swim_error_set(err, sc->path, "controller", "kind", "no plant '%s'", sc->kind->plant);
        return SWIM_ERR_INVALID;
    }
    swim_status st = (m->controller ? m->controller : kind_controller)(sc, cc, &out->ctrl, err);
    if (st != SWIM_OK)
        return st;
    swim_plant *plant;
    st = m->make(sc, cc, hooks, &plant, err);
    if (st == SWIM_OK && !m->simulated)
        out->plant = plant;
    /* what a real robot's sensors would add, around the simulated one */
    else if (st == SWIM_OK &&
             (st = swim_plant_sensed_new(plant, &sc->sensor, &out->plant)) != SWIM_OK)
        swim_error_set(err, sc->path, NULL, NULL, "out of memory");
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
