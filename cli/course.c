/* The planner's route or plan as the closed loop's course. */
#include "course.h"

#include <math.h>

int swim_course_from_route(void *user, double x, double y, double heading, double *ref,
                           swim_line *leg, int *target)
{
    (void)heading;
    swim_route *r = user;
    swim_point p = {x, y}, a, b;
    swim_route_update(r, p);
    swim_route_leg(r, &a, &b);
    double len = hypot(b.x - a.x, b.y - a.y);
    leg->ax = a.x;
    leg->ay = a.y;
    leg->ux = (b.x - a.x) / len;
    leg->uy = (b.y - a.y) / len;
    *target = swim_route_target(r);
    if (swim_route_done(r))
        return 1;
    *ref = swim_route_reference(r, p);
    return 0;
}

int swim_course_from_plan(void *user, double x, double y, double heading, double *ref,
                          swim_line *leg, int *target)
{
    swim_plan *p = user;
    swim_point at = {x, y}, from;
    double ux, uy;
    if (swim_plan_next(p, at, heading, ref, &from, &ux, &uy))
        return 1;
    *leg = (swim_line){from.x, from.y, ux, uy};
    *target = swim_plan_steps_done(p);
    return 0;
}
