/* From a scenario to the parts of a closed loop: the loop's settings, the
 * simulated robot's, the controller's shared parts, the table a kind =
 * table run names, and the course's time figures. The one place swim run,
 * swim campaign, the benchmarks and the tests take these from. Errors come
 * back as a status and one line in err; nothing here prints. */
#ifndef SWIM_RUN_SETUP_H
#define SWIM_RUN_SETUP_H

#include "swim_scenario.h"

/* The start pose, [run] and the sensor; no on_cycle. */
void swim_run_loop_config(const swim_scenario *sc, swim_loop_config *cfg);

/* The simulated robot: [robot] changed by [plant], the servo amplitude,
 * the integrator and the current; no observer. */
void swim_run_model_config(const swim_scenario *sc, swim_model_config *cfg);

/* The controller's shared parts: what the run made (the map, its inverse,
 * a table; any may be NULL) and the scenario's [gait] schedule. */
void swim_run_ctrl_config(const swim_scenario *sc, const swim_map *map,
                          const swim_turn_table *turns, const swim_table_values *table,
                          swim_ctrl_config *out);

/* For kind = table: loads [controller] table (checked against the
 * scenario's robot and servo) into a new *out (free it); for other kinds
 * *out = NULL. SWIM_ERR_INVALID for a missing key or a bad file. */
/* An error about a file the scenario names (its table, its firmware) said
 * where the scenario named it: "scen.ini:7: [controller] table: ...". */
void swim_run_blame(swim_error *err, const char *where, const char *key);

swim_status swim_run_load_table(const swim_scenario *sc, swim_table_values **out,
                                swim_error *err);

/* The time figures of a course: nominal (the polyline at the map's
 * still-water top speed; a plan: its forward cycles and one cycle per
 * turn at the cruise gait) and a true lower bound (the route's certified
 * shortest path over the plant's speed bound plus the current's speed; a
 * plan: its forward cycles and one cycle per turn, at the shortest
 * period). route may be NULL for a plan. */
swim_status swim_run_time_figures(const swim_scenario *sc, const swim_route *route,
                                  const swim_turn_table *turns, double *nominal, double *lower);

#endif
