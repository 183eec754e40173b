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

/* A closed-loop run: the path against the course's legs, with the
 * waypoints (acceptance circles) and where each was reached, the
 * cycle-mean heading's arrows and the current where the robot met it
 * (scaled in m/s), its start and end; heading and reference (wrapped when
 * they would run away), the heading error, the cross-track and omega1,
 * omega2 against time; the current, true and estimated, against time.
 * Per-cycle arrays have n_cycles entries. A board's run (board not NULL)
 * adds a row: the phi its pulses commanded against the phi the servo
 * reached over a few cycles, its heading less the true one with the
 * frames rejected and lost, and each cycle's busiest tick. */
typedef struct {
    const swim_trace *trace;
    const double *wp_x, *wp_y;
    int n_wp;
    const double *leg_x, *leg_y;            /* the course: start, then the waypoints */
    int n_leg;
    const double *reached_x, *reached_y;    /* where each waypoint reached was passed */
    int n_reached;
    int tracked;                            /* the heading is a tracker's, not the truth */
    double acceptance_radius;
    const double *t, *heading, *reference, *omega1, *omega2; /* per cycle */
    const double *measured;                 /* per cycle: the heading measured */
    const double *x, *y, *current_x, *current_y; /* per cycle, at its end: the water's
                                             * current drawn on the path (may be NULL) */
    const double *cross;                    /* per cycle: the cross-track error, m (may be NULL) */
    const double *est_current_x, *est_current_y; /* per cycle: the estimate (NAN: none) */
    int n_cycles;
    const swim_board_trace *board;          /* may be NULL */
} swim_run_plot;

void swim_plot_run(FILE *f, const swim_run_plot *p, const char *title);

#endif
