/* A fleet's guidance: the formation's reference point along the
 * waypoints, each robot's slot, and the course each robot is given.
 *
 *   reference  moves along the legs (from the robots' centroid through
 *              every waypoint) at [fleet] speed over ground, slower while
 *              a robot lags behind its slot; at a waypoint with hold=T it
 *              stays T s. The formation's heading follows the leg's,
 *              turning no faster than its outer slot can follow.
 *   slots      at the start and at every waypoint that names a new
 *              formation, the robots are assigned to its slots by the
 *              least total distance (swim_assign.h, Hungarian); until
 *              every robot is within half the separation of its slot, or
 *              [fleet] settle_time has passed, the fleet is in transition.
 *   a robot's  velocity over ground: its slot's, plus its gap to the slot
 *   course     over pursuit_time; then the velocity the neighbours leave
 *              it: candidate velocities scored by how far they are from
 *              that one and how soon they would bring the robot within
 *              the separation of a neighbour (reciprocal velocity
 *              obstacles, each robot taking half the avoidance, with the
 *              neighbours' last tracked velocities), neighbours found in
 *              a grid of cells so that the cost is linear in the robots.
 *              The goal is that velocity's course, its line through the
 *              robot, and the speed through the water it takes in the
 *              robot's estimated current (the MPC crabs and slows to it).
 *
 * The guide knows only what a live fleet knows: the tracked poses and the
 * robots' own estimates of the water. */
#ifndef SWIM_FLEET_GUIDE_H
#define SWIM_FLEET_GUIDE_H

#include "swim_formation.h"
#include "swim_goal.h"

typedef struct swim_fleet_guide swim_fleet_guide;

/* What a robot can swim: through the water, at most top and at least
 * slowest (its slowest straight gait), m/s. */
typedef struct {
    double top, slowest;
} swim_fleet_speeds;

/* separation m; speed the reference's m/s over ground (both resolved from
 * their defaults by the caller). NULL out of memory or when the fleet has
 * no robot. */
swim_fleet_guide *swim_fleet_guide_new(const swim_fleet_settings *f, const swim_waypoints *w,
                                       double separation, double speed,
                                       swim_fleet_speeds speeds);
void swim_fleet_guide_free(swim_fleet_guide *g);

/* Robot i tracked at (x, y) at t s (x or y NAN: lost, the last pose moved
 * on at its velocity). */
void swim_fleet_guide_seen(swim_fleet_guide *g, int i, double t, double x, double y);

/* The course of robot i deciding at t (not before the last call's t) at
 * its tracked pose, with its estimate of the current there (m/s): 1 when
 * the fleet's course is done (every waypoint reached, its hold served,
 * the fleet settled), else 0 with the goal and the waypoint aimed at
 * (0-based). */
int swim_fleet_guide_goal(swim_fleet_guide *g, int i, double t, double current_x,
                          double current_y, swim_goal *goal, int *target);

/* Robot i's slot in the tank now, and its index in the formation. */
swim_point swim_fleet_guide_slot(const swim_fleet_guide *g, int i, int *slot);
/* The reference point now, and the formation's heading (rad). */
swim_point swim_fleet_guide_reference(const swim_fleet_guide *g, double *heading);

typedef struct {
    int formation;          /* index into [fleet]'s formations */
    int transition;         /* 1: the fleet is moving between formations */
    int holding;            /* 1: on station at a waypoint with hold=T */
    int changes;            /* formation changes (assignments after the first) */
    int waypoint;           /* the waypoint the reference is bound for, 0-based; n when done */
    int done;
} swim_fleet_state;
void swim_fleet_guide_state(const swim_fleet_guide *g, swim_fleet_state *s);

#endif
