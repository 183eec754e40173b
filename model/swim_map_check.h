/* How well the map predicts the full model one cycle ahead, gait changes
 * and their transients included (swim_map_step and swim_map_correct
 * against swim_sim). */
#ifndef SWIM_MAP_CHECK_H
#define SWIM_MAP_CHECK_H

#include <stdint.h>

#include "swim_map.h"

typedef enum {
    SWIM_SEQ_RANDOM = 0,    /* every cycle an independent random gait */
    SWIM_SEQ_SMALL,         /* a random walk of small gait changes */
    SWIM_SEQ_JUMPS,         /* straight, then the strongest turn, and back */
    SWIM_SEQ_COUNT
} swim_sequence_kind;

extern const char *const swim_sequence_names[SWIM_SEQ_COUNT];

typedef struct {
    int cycles;             /* predictions compared */
    double heading_rms, heading_max;    /* rad */
    double position_rms, position_max;  /* m */
} swim_prediction_error;

/* Simulates `cycles` cycles of a sequence of the given kind from rest and
 * compares each cycle from the third on with the map's prediction
 * (swim_map_step) from what was measured of the cycle before
 * (swim_map_correct). sim carries the integrator tolerances. */
swim_status swim_map_check_sequence(const swim_map *map,
                                    const swim_sim_settings *sim,
                                    swim_sequence_kind kind, int cycles,
                                    uint64_t seed, swim_prediction_error *out);

/* The same with the steady cycles alone (no transient table): each cycle
 * predicted as a steady cycle of its gait, the offsets of the cycle before
 * and this one exchanged. For comparison: this is what the table fixes. */
swim_status swim_map_check_sequence_steady(const swim_map *map,
                                           const swim_sim_settings *sim,
                                           swim_sequence_kind kind, int cycles,
                                           uint64_t seed,
                                           swim_prediction_error *out);

#endif
