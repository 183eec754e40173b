/* The map's inverse as a lookup: for a wanted heading change per cycle,
 * the fastest gait that makes it (swim_map_gait_for_turn), tabulated once
 * over the reachable range and interpolated linearly. The baselines use
 * it; the MPC falls back to it. */
#ifndef SWIM_TURN_TABLE_H
#define SWIM_TURN_TABLE_H

#include "swim_map.h"

#define SWIM_TURN_TABLE_SIZE 121

typedef struct {
    double turn_min, turn_max;      /* reachable heading change, rad/cycle */
    double omega1[SWIM_TURN_TABLE_SIZE], omega2[SWIM_TURN_TABLE_SIZE];
    double cruise;                  /* the fastest straight gait's omega */
    double top_speed;               /* m/s, dforward / period at the cruise gait */
} swim_turn_table;

swim_status swim_turn_table_build(swim_turn_table *t, const swim_map *map);

/* The gait for a heading change per cycle, clamped to the reachable range. */
void swim_turn_table_gait(const swim_turn_table *t, double turn, double *omega1,
                          double *omega2);

#endif
