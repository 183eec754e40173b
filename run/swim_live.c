/* A live robot's and a virtual tank's parts from a scenario. */
#include "swim_live.h"

#include <stdio.h>
#include <string.h>

#include "swim_elf.h"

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

swim_status swim_run_drive_controller(const swim_scenario *sc, const swim_ctrl_config *cc,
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
    char why[600];
    swim_status st = swim_controller_new(sc->controller, cc,
                                         swim_scenario_ctrl_settings(sc, sc->controller), out,
                                         why, sizeof why);
    if (st != SWIM_OK)
        swim_error_set(err, sc->path, NULL, NULL, "[controller] kind = %s: %s",
                       sc->controller->name, why);
    return st;
}

swim_status swim_run_tank_config(const swim_scenario *sc, swim_tank_config *c, swim_error *err)
{
    swim_tank_config_default(c);
    if (!sc->firmware_path[0]) {
        swim_error_set(err, sc->path, "controller", "firmware", "is not given: the Uno program "
                       "the tank runs (make firmware)");
        return SWIM_ERR_INVALID;
    }
    if (swim_run_check_program(sc, err) != SWIM_OK)
        return SWIM_ERR_INVALID;
    swim_run_board_config(sc, NULL, &c->board);
    c->board.link_corruption = 0; /* the tank's link is the pseudo-terminal itself */
    c->tracker = sc->tank_tracker;
    c->frame_scale = sc->tracker.units == SWIM_UNITS_MM ? 1e-3 : 1;
    c->frame_origin_x = sc->tracker.origin_x;
    c->frame_origin_y = sc->tracker.origin_y;
    c->frame_rotation = sc->tracker.rotation;
    /* the drive's max_time counts from its swim, after the connection */
    c->max_time = sc->run.max_time + 60;
    c->sensor_bias = sc->sensor.heading_bias;
    c->sensor_noise = sc->sensor.heading_noise;
    c->seed = sc->sensor.seed;
    c->start = sc->initial;
    return SWIM_OK;
}
