/* The planner's route or plan as the closed loop's course. */
#include "swim_course.h"

#include <math.h>

int swim_course_from_route(void *user, double x, double y, double heading, swim_goal *goal,
                           int *target)
{
    (void)heading;
    swim_route *r = user;
    swim_point p = {x, y};
    swim_route_update(r, p);
    *target = swim_route_target(r);
    if (swim_route_done(r))
        return 1;
    swim_route_goal(r, p, goal);
    return 0;
}

int swim_course_from_plan(void *user, double x, double y, double heading, swim_goal *goal,
                          int *target)
{
    swim_plan *p = user;
    swim_point at = {x, y}, from;
    double ref, ux, uy;
    if (swim_plan_next(p, at, heading, &ref, &from, &ux, &uy))
        return 1;
    *goal = swim_goal_plain(ref, (swim_line){from.x, from.y, ux, uy});
    *target = swim_plan_steps_done(p);
    return 0;
}

int swim_course_peek_route(const void *user, double x, double y, double heading,
                           swim_goal *goal, int *target)
{
    swim_route copy = *(const swim_route *)user;
    return swim_course_from_route(&copy, x, y, heading, goal, target);
}

int swim_course_peek_plan(const void *user, double x, double y, double heading, swim_goal *goal,
                          int *target)
{
    swim_plan copy = *(const swim_plan *)user;
    return swim_course_from_plan(&copy, x, y, heading, goal, target);
}

void swim_course_pass_route(void *user, double x, double y)
{
    swim_point p = {x, y};
    swim_route_update(user, p);
}
