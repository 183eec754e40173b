/* What a live drive keeps beyond a run's outputs, for swim fit: the
 * tracker's poses (track.csv, a DATA.csv) and the gaits the board
 * reported, from rest at the tracked start (experiment.ini), and its line
 * a cycle. Its hooks wrap the run's sink (swim_run_sink.h). */
#ifndef SWIM_DRIVE_LOG_H
#define SWIM_DRIVE_LOG_H

#include <stdio.h>

#include "swim_live_robot.h"
#include "swim_run_sink.h"
#include "swim_scenario.h"

typedef struct {
    swim_run_sink *sink;
    const swim_voice *voice;    /* the line a cycle (NULL: none) */
    double (*pose)[4];          /* t from the swim's start, x, y, theta (NAN: none) */
    long n_pose, cap_pose;
    double (*gait)[2];          /* each cycle's, as the board reported it */
    long n_gait, cap_gait, lost;
    double end_t;               /* the last cycle's end */
    double start_t;             /* the first cycle's start (its end less its period) */
    double gait_s;              /* the gaits' periods, summed */
    int oom;
} swim_drive_log;

void swim_drive_log_init(swim_drive_log *d, swim_run_sink *sink, const swim_voice *voice);
void swim_drive_log_free(swim_drive_log *d);

/* The hooks, each the sink's first (the cycle's: nonzero, a write failed). */
void swim_drive_log_sample(void *user, const swim_sample *s);
int swim_drive_log_cycle(void *user, const swim_loop_cycle *c);

/* DATA.csv: the poses from the first cycle's start to the gaits' end, t
 * from that start (as swim fit swims the experiment). */
void swim_drive_log_write_track(FILE *f, const swim_drive_log *d);
/* The experiment: from rest at the tracked start, each run of equal gaits
 * one segment. */
void swim_drive_log_write_experiment(FILE *f, const swim_scenario *sc,
                                     const swim_live_found *found, const swim_drive_log *d);
/* Cycles whose gait the board began with the one before (gait mode,
 * decided as each cycle starts): their first lobes mix the two. */
long swim_drive_log_mixed(const swim_scenario *sc, const swim_live_found *found,
                          const swim_drive_log *d);

#endif
