/* What a run with a board keeps beyond its outputs, for swim fit: the
 * poses (track.csv, a DATA.csv: the tracker's, or the model's in swim
 * run), the pulses the board sent (servo.csv, its record replayed) and
 * the experiment (experiment.ini: from rest at the start, the gaits as
 * the board reported them and the record's figures), and a live drive's
 * line a cycle. Its hooks wrap the run's sink (swim_run_sink.h). */
#ifndef SWIM_DRIVE_LOG_H
#define SWIM_DRIVE_LOG_H

#include <stdio.h>

#include "swim_live_robot.h"
#include "swim_run_sink.h"
#include "swim_scenario.h"
#include "swim_servo_record.h"

typedef struct {
    swim_run_sink *sink;
    const swim_voice *voice;    /* the line a cycle (NULL: none) */
    double (*pose)[5];          /* t from the swim's start, x, y, theta, phi (NAN: none) */
    int has_phi;                /* some pose had a phi */
    int keep;                   /* the poses and gaits are kept (a plant with a board) */
    int keep_phi;               /* and a pose's phi (a tracker's: the model's is not seen) */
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

/* What is known of the experiment beyond the log. */
typedef struct {
    const char *command;            /* "swim drive", "swim run" */
    swim_pose start;                /* at rest there at t = 0 */
    const swim_servo_replay *replay;/* the board's pulses (NULL: none could be replayed) */
    double epoch;                   /* the loop's t = 0 on the replay's clock */
    double latency;                 /* s, the tracker's median (NAN: not known) */
    long guessed_mixed;             /* without a replay: cycles that began with the gait
                                     * before theirs, as the decision's timing implies */
} swim_experiment_facts;

/* The experiment's t = 0 on the loop's clock and its length (s): the
 * replay's, or the first cycle's end less its period and the gaits'. */
void swim_drive_log_span(const swim_drive_log *d, const swim_experiment_facts *x,
                         double *start, double *length);
/* DATA.csv: the poses of the experiment's span, t from its start (as swim
 * fit swims it); a phi column when the tracker gave one. */
void swim_drive_log_write_track(FILE *f, const swim_drive_log *d,
                                const swim_experiment_facts *x);
/* servo.csv: the replay's pulses. */
void swim_drive_log_write_servo(FILE *f, const swim_servo_replay *p);
/* The experiment: from rest at the start, each run of equal gaits one
 * segment, and [record] (the pulses' file and how exact they are). */
void swim_drive_log_write_experiment(FILE *f, const swim_scenario *sc, const swim_drive_log *d,
                                     const swim_experiment_facts *x);
/* Cycles whose gait the board began with the one before (gait mode,
 * decided as each cycle starts): their first lobes mix the two. */
long swim_drive_log_mixed(const swim_scenario *sc, const swim_live_found *found,
                          const swim_drive_log *d);

#endif
