/* Waypoint following by line-of-sight guidance: geometry only.
 *
 * Leg i runs from waypoint i-1 (the start pose for i = 0) to waypoint i.
 * The reference heading points at the spot `lookahead` metres down the leg
 * from the robot's projection on it (Fossen's LOS), optionally with an
 * integral of the cross-track error for a steady current (integral LOS).
 * A leg is done when the robot is inside the acceptance radius of its
 * waypoint or past the waypoint's finish line (the normal to the leg
 * through it); after the last one the last leg's heading is held.
 *
 * Headings follow the model's convention (base/swim_geom.h). */
#ifndef SWIM_ROUTE_H
#define SWIM_ROUTE_H

#include "swim_geom.h"
#include "swim_goal.h"
#include "swim_keys.h"
#include "swim_section.h"

#define SWIM_ROUTE_MAX 256

typedef struct {
    double acceptance_radius;   /* m */
    double lookahead;           /* m, LOS lookahead distance */
    double integral_gain;       /* 1/m; 0 = plain LOS */
} swim_route_settings;

typedef struct {
    swim_route_settings set;
    swim_point wp[SWIM_ROUTE_MAX + 1];  /* wp[0] = start, then the waypoints */
    int n;                              /* waypoints, without the start */
    int leg;                            /* 1..n: the leg ends at wp[leg]; n + 1 when done */
    double integral;                    /* integral-LOS state, m */
    int integral_held;                  /* 1: the integral stays 0 (swim_route_hold_integral) */
    double miss[SWIM_ROUTE_MAX];        /* closest approach to each waypoint while aimed at */
    swim_point passed_at[SWIM_ROUTE_MAX]; /* where the robot was when it passed each one */
} swim_route;

void swim_route_settings_default(swim_route_settings *s);
/* [waypoints]: acceptance_radius, lookahead, integral_gain. */
extern const swim_key_table swim_route_keys;
swim_status swim_route_settings_validate(const swim_route_settings *s, const char **bad_key,
                                         char *why, size_t why_size);

#define SWIM_NAME_MAX 32
/* 1 when the n characters at s are a name a waypoint or a formation may
 * have: a letter, then letters, digits, '_' and '-', under SWIM_NAME_MAX. */
int swim_route_is_name(const char *s, size_t n);

/* [waypoints] as a scenario gives them: the route's settings and the
 * waypoints, in order (the scenario's part: wp = X Y [NAME] [hold=T],
 * repeatable). A fleet's waypoint may name the formation it is taken in
 * from there on and a time to hold station there (swim fleet); a single
 * robot's course has neither. */
typedef struct {
    swim_route_settings settings;
    swim_point point[SWIM_ROUTE_MAX];
    char formation[SWIM_ROUTE_MAX][SWIM_NAME_MAX]; /* "": the one before */
    double hold[SWIM_ROUTE_MAX];                   /* s; 0: none */
    int line[SWIM_ROUTE_MAX];                      /* in the file (0: an override) */
    int n;
    int n_named;            /* waypoints with a formation or a hold */
} swim_waypoints;
extern const swim_section_part swim_waypoints_part;

/* SWIM_ERR_INVALID for too many or zero waypoints. */
swim_status swim_route_init(swim_route *r, const swim_route_settings *s, swim_point start,
                            const swim_point *wp, int n);

/* Holds the integral at 0 for a controller that compensates the current
 * itself (the MPC with its estimator): the two would compensate one
 * current twice, the integral winding up while the estimate is learnt. */
void swim_route_hold_integral(swim_route *r, int held);

/* Advances past every leg whose waypoint the robot at p has reached;
 * returns how many it passed. */
int swim_route_update(swim_route *r, swim_point p);

int swim_route_done(const swim_route *r);
/* The largest closest approach over the waypoints reached so far, m: a
 * waypoint can be passed by its finish line far from it. */
double swim_route_worst_miss(const swim_route *r);
int swim_route_reached(const swim_route *r);     /* waypoints reached */
int swim_route_target(const swim_route *r);      /* index of the waypoint aimed at, 0-based */

/* The current leg (after the last: the last leg). */
void swim_route_leg(const swim_route *r, swim_point *from, swim_point *to);

/* Signed cross-track error (m, positive to the left of the leg) and the
 * along-track position of p on the current leg. */
void swim_route_errors(const swim_route *r, swim_point p, double *cross,
                       double *along);

/* The reference heading for a cycle starting at p. With integral LOS each
 * call adds the cross-track error to the integral (once a cycle). */
double swim_route_reference(swim_route *r, swim_point p);

/* The goal of a cycle starting at p: the reference heading (as
 * swim_route_reference, so once a cycle), the leg, the distance to its
 * waypoint, and the legs after it (up to SWIM_GOAL_AHEAD). */
void swim_route_goal(swim_route *r, swim_point p, swim_goal *goal);

/* Total length of the legs, m. */
double swim_route_length(const swim_route *r);

/* A lower bound on the length of any path that completes the route (the
 * switches are checked wherever the robot is, so a path may cut across
 * finish lines): certified by duality, swim_route_bound.c. */
double swim_route_min_length(const swim_route *r);

#endif
