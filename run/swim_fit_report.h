/* What swim fit writes: robot.ini (every robot key, the fitted ones at
 * their estimates) and fit.json (docs/calibration.md). */
#ifndef SWIM_FIT_REPORT_H
#define SWIM_FIT_REPORT_H

#include <stdio.h>

#include "swim_fit_file.h"

void swim_fit_write_robot(FILE *f, const swim_fit_config *cfg, const swim_fit_result *r);

swim_status swim_fit_write_json(FILE *f, const char *path, const swim_fit_config *cfg,
                                const swim_fit_result *r, double time_s, swim_error *err);

#endif
