/* The cycle-averaged map as a CSV file.
 *
 *   # swimctl cycle-averaged map, format 1
 *   # robot.mass = 1.03            every parameter the map was made from
 *   ...
 *   omega1,omega2,period,dtheta,dforward,dlateral,speed,offset,rocking,
 *   peak_rate,effort,residual,cycles,converged,h0,u0,v0,a0
 *   (points^2 rows, omega1 slow, SI units and radians)
 *   # checksum fnv1a64 = 0123456789abcdef
 *
 * The checksum covers every byte before its line: a truncated or edited
 * file is refused, and so is a map made with other robot or servo
 * parameters than the scenario's, or one with a point that did not
 * converge. */
#ifndef SWIM_MAP_IO_H
#define SWIM_MAP_IO_H

#include <stdint.h>

#include "swim_ini.h"
#include "swim_map.h"
#include "swim_outfile.h"

/* A hash of every parameter a map depends on: the key of a map cache. */
uint64_t swim_map_params_hash(const swim_robot *robot, double amplitude,
                              double max_rate, const swim_map_grid *grid,
                              const swim_steady_settings *steady);

/* The checksum the file of this map has (firmware tables record it). */
uint64_t swim_map_checksum(const swim_map *map);

/* Into an output opened by the caller (committed with the command's others). */
swim_status swim_map_write_to(swim_outfile *of, const swim_map *map, swim_error *err);
/* To path, whole or not at all. */
swim_status swim_map_write(const char *path, const swim_map *map, swim_error *err);

/* Loads the map at path only if it is a regular file (never blocking on
 * a FIFO) made with exactly these parameters (every header line a map of
 * them would have): the map cache's entries. Anything else is an error
 * that says what, and the file is left alone. */
swim_status swim_map_load_exact(const char *path, const swim_robot *robot, const swim_servo *servo,
                                const swim_map_grid *grid, const swim_steady_settings *steady,
                                swim_map *map, swim_error *err);

/* Loads and checks against the robot and servo the caller will use
 * (either may be NULL to skip that check); the interpolant is ready. */
swim_status swim_map_load(const char *path, const swim_robot *robot,
                          const swim_servo *servo, swim_map *map,
                          swim_error *err);

/* The same from text in memory (tests, fuzzing); name is used in messages. */
swim_status swim_map_parse(const char *name, const char *text, size_t size,
                           const swim_robot *robot, const swim_servo *servo,
                           swim_map *map, swim_error *err);

#endif
