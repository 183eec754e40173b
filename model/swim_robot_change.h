/* A robot that changes as it swims: a flap that wears, a servo arm that
 * slips, a body that takes on water. Each change sets one of the robot's
 * keys (swim_robot_keys) to a new value from its time on; the simulation
 * stops its integrator there, as at a step of the current, and goes on
 * with the new coefficients and the outer body's velocities unchanged. */
#ifndef SWIM_ROBOT_CHANGE_H
#define SWIM_ROBOT_CHANGE_H

#include <stddef.h>

#include "swim_params.h"

#define SWIM_ROBOT_MAX_CHANGES 32

typedef struct {
    double t;               /* s */
    const swim_key *key;    /* of swim_robot_keys */
    double value;           /* SI */
} swim_robot_change;

typedef struct {
    int n;
    swim_robot_change change[SWIM_ROBOT_MAX_CHANGES]; /* in time order */
} swim_robot_changes;

/* "T KEY VALUE" (KEY in its own unit: flap_open_deg in degrees) appended;
 * SWIM_ERR_INVALID and why: not that form, a key that cannot change while
 * swimming (flap_open_time changes the model's state), a value out of the
 * key's range, out of time order, or the table full. */
swim_status swim_robot_change_parse(swim_robot_changes *c, const char *text, char *why,
                                    size_t why_size);

/* The robot with every change up to and including time t applied; how
 * many those are. */
int swim_robot_changed_at(const swim_robot_changes *c, double t, swim_robot *r);

/* The change's value into the robot. */
void swim_robot_change_apply(const swim_robot_change *c, swim_robot *r);

#endif
