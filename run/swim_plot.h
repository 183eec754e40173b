/* The figures the commands write: a trajectory (path with heading arrows,
 * the paper's Fig. 3a/5a, and the configuration x, y, theta, phi against
 * time, Fig. 5c) and a parameter sweep. */
#ifndef SWIM_PLOT_H
#define SWIM_PLOT_H

#include <stdio.h>

#include "swim_board_trace.h"
#include "swim_trace.h"

void swim_plot_trajectory(FILE *f, const swim_trace *trace, const char *title);

/* n rows of m series against x; names[j] labels series j. */
void swim_plot_sweep(FILE *f, const char *title, const char *xlabel,
                     const double *x, int n, const double *const *series,
                     const char *const *names, int m);

/* A closed-loop run: the path with waypoints (acceptance circles), the
 * cycle-mean heading's arrows and the current where the robot met it, its
 * start and end; heading and reference, the heading error and the
 * cross-track against time; heading and reference against time; omega1, omega2
 * against time. Per-cycle arrays have n_cycles entries. A board's run
 * (board not NULL) adds a row: the phi its pulses commanded with the
 * frames rejected and lost marked on the time axis, its measured cycle
 * means beside the true ones, and each cycle's busiest tick. */
typedef struct {
    const swim_trace *trace;
    const double *wp_x, *wp_y;
    int n_wp;
    double acceptance_radius;
    const double *t, *heading, *reference, *omega1, *omega2; /* per cycle */
    const double *measured;                 /* per cycle: the heading measured */
    const double *x, *y, *current_x, *current_y; /* per cycle, at its end: the water's
                                             * current drawn on the path (may be NULL) */
    const double *cross;                    /* per cycle: the cross-track error, m (may be NULL) */
    int n_cycles;
    const swim_board_trace *board;          /* may be NULL */
} swim_run_plot;

void swim_plot_run(FILE *f, const swim_run_plot *p, const char *title);

#endif
