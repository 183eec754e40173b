/* The figures the commands write: a trajectory (path with heading arrows,
 * the paper's Fig. 3a/5a, and the configuration x, y, theta, phi against
 * time, Fig. 5c) and a parameter sweep. */
#ifndef SWIM_PLOT_H
#define SWIM_PLOT_H

#include <stdio.h>
#include "swim_trace.h"

void swim_plot_trajectory(FILE *f, const swim_trace *trace, const char *title);

/* n rows of m series against x; names[j] labels series j. */
void swim_plot_sweep(FILE *f, const char *title, const char *xlabel,
                     const double *x, int n, const double *const *series,
                     const char *const *names, int m);

#endif
