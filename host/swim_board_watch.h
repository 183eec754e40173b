/* What the host watches of a board that decides (the board in the loop,
 * a live robot's): each cycle it reports, against what the robot was seen
 * to do. A board can say it swims a gait while its servo is stuck or held
 * hard over, or report headings from a sensor that has stopped; only an
 * independent view says so:
 *
 *   servo    the robot's rocking (the outer body's theta: half its range
 *            over the cycle less the cycle's net change of it, as the
 *            tracker or the simulation sees it)
 *            against the map's for the gait the board reports, and (where
 *            the pulses are seen) the phi the pulses command against the
 *            gait's amplitude: less than rocking_share of the map's
 *            rocking, or a command range below half the gait's, for
 *            mismatch_cycles cycles in a row: servo_mismatch;
 *   sensor   the board's own samples' range against the robot's: below
 *            sensor_share of it (while the robot rocks by more than
 *            min_rocking) for sensor_cycles cycles in a row: sensor_fault.
 *
 * A cycle in which the board was idle is not judged. */
#ifndef SWIM_BOARD_WATCH_H
#define SWIM_BOARD_WATCH_H

#include <stddef.h>

#include "swim_map.h"
#include "swim_plant.h"

typedef struct {
    const swim_map *map;        /* the rocking a gait makes (NULL: the check is not made) */
    double amplitude;           /* rad, the servo's A */
    int mismatch_cycles;        /* 3 */
    int sensor_cycles;          /* 5 */
    double rocking_share;       /* 0.4 */
    double sensor_share;        /* 0.25 */
    double min_rocking;         /* rad: 2 deg */
} swim_watch_settings;

void swim_watch_settings_default(swim_watch_settings *s, const swim_map *map, double amplitude);

/* A cycle as the board reported it and as the robot was seen. */
typedef struct {
    int swimming;               /* the board was not idle */
    double omega1, omega2;      /* the gait it reports */
    double board_range;         /* rad: its samples' greatest less least */
    double seen_range;          /* rad: the robot's theta's range over the cycle less its
                                 * net change (its rocking, twice; NAN: unseen) */
    double command_range;       /* rad: the phi its pulses commanded (NAN: unseen) */
} swim_watch_cycle;

typedef struct {
    swim_watch_settings set;
    int servo_run, sensor_run;  /* cycles in a row that looked wrong */
} swim_board_watch;

void swim_watch_init(swim_board_watch *w, const swim_watch_settings *s);
/* SWIM_STOP_COMPLETED when nothing is wrong (yet); else the fault's stop
 * reason, and why says what was seen. */
swim_stop_reason swim_watch_cycle_seen(swim_board_watch *w, const swim_watch_cycle *c, char *why,
                                       size_t why_size);

#endif
