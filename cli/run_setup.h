/* From a scenario to a closed loop: the loop's configuration, the
 * controller of its [controller] kind and, for kind = table, the table
 * file it names. The one place cmd_run and cmd_campaign take these from. */
#ifndef SWIM_RUN_SETUP_H
#define SWIM_RUN_SETUP_H

#include "swim_scenario.h"

/* Plant, servo amplitude, integrator settings, start pose, [run] and the
 * sensor; no observer. */
void swim_cli_loop_config(const swim_scenario *sc, swim_loop_config *cfg);

/* The controller's configuration: the scenario's settings and what the
 * run made (the map, its inverse, a table; any may be NULL). */
void swim_cli_ctrl_config(const swim_scenario *sc, const swim_map *map,
                          const swim_turn_table *turns, const swim_table_values *table,
                          swim_ctrl_config *out);

/* For kind = table: loads [controller] table (checked against the
 * scenario's robot and servo) into a new *out (free it); for other kinds
 * *out = NULL. Prints the error line and returns an exit code. */
int swim_cli_load_table(const char *cmd, const swim_scenario *sc, swim_table_values **out);

/* The time figures of a course: nominal (the polyline at the map's
 * still-water top speed; a plan: its forward cycles and one cycle per
 * turn at the cruise gait)
 * and a true lower bound (the route's certified shortest path over the
 * plant's speed bound plus the current's speed; a plan: its forward cycles
 * and one cycle per turn, at the shortest period). route may be NULL for a
 * plan. */
swim_status swim_cli_time_figures(const swim_scenario *sc, const swim_route *route,
                                  const swim_turn_table *turns, double *nominal, double *lower);

/* The controller of kind type (the scenario's unless given); prints the
 * error line and returns an exit code. */
int swim_cli_controller(const char *cmd, const swim_controller_type *type,
                        const swim_ctrl_config *cfg, swim_controller **out);

#endif
