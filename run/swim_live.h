/* From a scenario to a live robot's parts (swim drive) and to the virtual
 * tank's (swim tank): the one place both take them from. */
#ifndef SWIM_LIVE_H
#define SWIM_LIVE_H

#include "swim_live_robot.h"
#include "swim_runner.h"
#include "swim_tank.h"

/* The robot: [link], [drive], [tracker], [tank], the identity its board
 * must have (the scenario's robot and servo, and its table when
 * [controller] table names one), the reference stream, the start heading
 * ([initial], for a tracker without theta). SWIM_ERR_INVALID and err for
 * what is missing ([link] port, [tracker] source) or wrong (a table). */
swim_status swim_run_live_config(const swim_scenario *sc, swim_live_config *c,
                                  swim_error *err);

/* The controller of gait mode: the scenario's kind, which must be the
 * host's (kind = firmware is mode = reference). NULL in reference mode. */
swim_status swim_run_drive_controller(const swim_scenario *sc, const swim_ctrl_config *cc,
                                      swim_controller **out, swim_error *err);

/* The tank: the board (the program, the plant it moves, the servo, the
 * faults), its tracker, [run] max_time, the sensor of [disturbance], the
 * start; link_path and the UDP target are the caller's. The program is
 * checked to be one for the ATmega328P (SWIM_ERR_INVALID and err). */
swim_status swim_run_tank_config(const swim_scenario *sc, swim_tank_config *c, swim_error *err);

#endif
