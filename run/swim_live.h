/* A live robot's checks before its port is opened (swim drive) and the
 * virtual tank's parts (swim tank), from a scenario. */
#ifndef SWIM_LIVE_H
#define SWIM_LIVE_H

#include "swim_runner.h"
#include "swim_tank.h"
#include "swim_voice.h"

/* What can be checked before the port is opened (the Uno resets then):
 * the robot's configuration (swim_run_live_config), and unless dry_run
 * the course, the fence ([tank]: needed to move the robot), the outputs
 * names[0..n) in dir, the program's identity when [controller] firmware
 * names it. [initial] outside the fence is a note, the simulation's keys
 * the scenario gives a warning (through voice). SWIM_ERR_INVALID and err
 * for a refusal, SWIM_ERR_NOMEM. */
swim_status swim_run_live_preflight(const swim_scenario *sc, int dry_run, const char *dir,
                                    const char *const *names, int n, const swim_voice *voice,
                                    swim_error *err);

/* The tank: the board (the program, the plant it moves, the servo, the
 * faults), its tracker, [run] max_time, the sensor of [disturbance], the
 * start; link_path and the UDP target are the caller's. The program is
 * checked to be one for the ATmega328P (SWIM_ERR_INVALID and err). */
swim_status swim_run_tank_config(const swim_scenario *sc, swim_tank_config *c, swim_error *err);

#endif
