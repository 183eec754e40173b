/* DATA.csv: what a tracker saw of one experiment (docs/calibration.md):
 * a header naming t, x, y and optionally theta and phi in any order, then one row
 * per sample; t in s from the start of the gait, strictly increasing (a
 * pose before 0: the robot at rest at its start, up to a minute); an
 * empty cell is a missing sample; lines starting with '#' are comments. */
#ifndef SWIM_TRACK_IO_H
#define SWIM_TRACK_IO_H

#include "swim_fit.h"
#include "swim_ini.h"

#define SWIM_TRACK_MAX_SAMPLES 5000000
/* s: how long before t = 0 a pose may be (the robot at rest at the
 * experiment's start, which a free start_pose fits) */
#define SWIM_TRACK_REST_MAX 60.0

/* Reads path; a t after t_end (s; the gait's end) is refused, the message
 * naming what ends there (end_what). On failure err says file:line and
 * out is empty. */
swim_status swim_track_read(const char *path, double t_end, const char *end_what,
                            swim_track *out, swim_error *err);
/* The same for text in memory (tests, fuzzing); name is used in messages. */
swim_status swim_track_parse(const char *name, const char *text, size_t size, double t_end,
                             const char *end_what, swim_track *out, swim_error *err);

#endif
