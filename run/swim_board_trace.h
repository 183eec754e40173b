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

/* A few cycles at full resolution: a window of the phi commanded and
 * the phi the servo reached, for the hardest turn of the run. */
#define SWIM_BOARD_WINDOW_CAP 2048
#define SWIM_BOARD_WINDOW_CYCLES 3
typedef struct {
    swim_board_point p[SWIM_BOARD_WINDOW_CAP];
    int n;
} swim_board_window;

typedef struct {
    swim_board_window cmd, servo;           /* the last cycles', as they come */
    swim_board_window shown_cmd, shown_servo; /* the window the plot shows */
    double shown_from, shown_to;            /* its time span (to < from: none yet) */
    double shown_turn;                      /* its gait's asymmetry, |w1 - w2| / (w1 + w2) */
    double shown_omega1, shown_omega2;      /* the gait of its last cycle, rad/s */
    double ends[SWIM_BOARD_WINDOW_CYCLES];  /* the last cycles' end times */
    int cycles;
} swim_board_windows;

typedef struct {
    swim_board_series phi;      /* rad, commanded by the pulses */
    swim_board_series load;     /* share of a tick, each cycle's busiest */
    swim_board_series rejected; /* times (v: 0) */
    swim_board_series lost;
    int any;                    /* a board told something */
    swim_board_windows win;
} swim_board_trace;

void swim_board_trace_init(swim_board_trace *t);
/* Keeps what the plot shows of an event (warnings are not kept). */
void swim_board_trace_add(swim_board_trace *t, const swim_plant_event *e);
/* The servo's phi at time, as the plant swam it (the window's second line). */
void swim_board_trace_servo(swim_board_trace *t, double time, double phi);
/* A cycle ended at t_end with the gait (omega1, omega2): the window of the
 * last SWIM_BOARD_WINDOW_CYCLES cycles is shown if its turn is the
 * hardest yet. */
void swim_board_trace_cycle(swim_board_trace *t, double t_end, double omega1, double omega2);

#endif
