/* What a board did, kept for its plot: the phi its pulses commanded (a
 * bounded, evenly thinned series, as swim_trace keeps samples), the times
 * of the frames rejected and lost, and the load of each cycle's busiest
 * tick. Fed by the plant's events (swim_plant_event). */
#ifndef SWIM_BOARD_TRACE_H
#define SWIM_BOARD_TRACE_H

#include "swim_plant.h"

#define SWIM_BOARD_TRACE_CAP 4096

typedef struct {
    double t, v;
} swim_board_point;

/* A series thinned as it grows: every 2nd point kept when full. */
typedef struct {
    swim_board_point p[SWIM_BOARD_TRACE_CAP];
    int n;
    long stride, seen;
} swim_board_series;

typedef struct {
    swim_board_series phi;      /* rad, commanded by the pulses */
    swim_board_series load;     /* share of a tick, each cycle's busiest */
    swim_board_series rejected; /* times (v: 0) */
    swim_board_series lost;
    int any;                    /* a board told something */
} swim_board_trace;

void swim_board_trace_init(swim_board_trace *t);
/* Keeps what the plot shows of an event (warnings are not kept). */
void swim_board_trace_add(swim_board_trace *t, const swim_plant_event *e);

#endif
