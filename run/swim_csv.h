/* The trajectory CSV of `simulate` and `run` (docs/outputs.md). */
#ifndef SWIM_CSV_H
#define SWIM_CSV_H

#include <stdio.h>
#include "swim_sim.h"

void swim_csv_trajectory_header(FILE *f);
void swim_csv_trajectory_row(FILE *f, const swim_sample *s);
/* A tracker's sample in the same columns: t, x, y and theta (empty when
 * the tracker gives none), the columns it cannot see empty. */
void swim_csv_tracked_row(FILE *f, const swim_sample *s);

#endif
