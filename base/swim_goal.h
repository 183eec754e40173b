/* What the course asks of the next cycle: made by the planner, pursued by
 * the controllers. A leg is a line from one waypoint to the next; the
 * route switches to the next leg inside accept_radius of the waypoint or
 * past its finish line (the normal to the leg through it). A controller
 * that looks ahead (the MPC) also sees the legs that follow. */
#ifndef SWIM_GOAL_H
#define SWIM_GOAL_H

#include "swim_geom.h"

#define SWIM_GOAL_AHEAD 3   /* legs after the current one, at most */

typedef struct {
    double heading_ref;     /* rad: the reference heading (line of sight) */
    swim_line leg;          /* the line cross-track errors are measured from */
    swim_point waypoint;    /* where this leg ends */
    double accept_radius;   /* m */
    double distance;        /* to the waypoint, m; NAN: the course has none */
    int n_ahead;            /* legs that follow */
    swim_line ahead[SWIM_GOAL_AHEAD];       /* each from its start, along it */
    double ahead_length[SWIM_GOAL_AHEAD];   /* m */
    /* m/s through the water the course asks for (a fleet's robot keeping
     * its slot); 0: the cruise gait's, as fast as the robot swims */
    double speed;
    /* 1: heading_ref is already the heading through the water that makes
     * the course good in the current (a fleet's robot, whose course is
     * ill-defined when it is nearly still over ground): the controller
     * adds no crab of its own */
    int crabbed;
} swim_goal;

/* How far a robot at (x, y), distance from the goal's waypoint, is from
 * reaching it: to its acceptance circle or to its finish line, whichever
 * is nearer (<= 0: reached). */
static inline double swim_goal_left(const swim_goal *g, double x, double y, double distance)
{
    double along = (g->waypoint.x - x) * g->leg.ux + (g->waypoint.y - y) * g->leg.uy;
    return fmin(distance - g->accept_radius, along);
}

/* The same from the goal's own distance, 0 when reached. */
static inline double swim_goal_to_go(const swim_goal *g, double x, double y)
{
    return fmax(0, swim_goal_left(g, x, y, g->distance));
}

/* A goal with a reference and a line only (no legs ahead, no distance). */
static inline swim_goal swim_goal_plain(double heading_ref, swim_line leg)
{
    swim_goal g = {heading_ref, leg, {0, 0}, 0, NAN, 0, {{0, 0, 0, 1}}, {0}, 0, 0};
    return g;
}

#endif
