/* The first cycles from rest, through the full model of the map's robot.
 *
 * The map knows steady cycles. A robot swims the first cycle of a run from
 * rest, still in the ground's frame, so it covers about 70 % of a steady
 * cycle's distance, and a current moves it by only about half the period
 * times the current (the drag takes a cycle to bring it up to the water's
 * speed; quadratic drag makes that share depend on the current); after a
 * change of gait the next cycle is off the map's steady one too. The
 * belief takes the first cycles as measurements of the current, with
 * their prediction from the full model at the current it estimates. */
#ifndef SWIM_REST_CYCLE_H
#define SWIM_REST_CYCLE_H

#include "swim_map.h"

#define SWIM_REST_CYCLES 2

typedef struct {
    const swim_map *map;        /* its robot and servo amplitude */
    int n;                      /* the cycles swum from rest, 1 .. SWIM_REST_CYCLES */
    double omega1[SWIM_REST_CYCLES], omega2[SWIM_REST_CYCLES]; /* their gaits */
    double heading;             /* rad: the heading at rest */
    double age;                 /* s: the last pose is this old at its cycle's end */
} swim_rest_cycle;

/* The last cycle's displacement (m, world frame: from the end of the one
 * before, or from rest, to its end less the age) and its cycle-mean
 * heading (rad), swum from rest in a uniform current (m/s); SWIM_OK or
 * the model's failure. */
swim_status swim_rest_cycle_displacement(const swim_rest_cycle *rc, double current_x,
                                         double current_y, double *dx, double *dy,
                                         double *heading_mean);

#endif
