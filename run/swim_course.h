/* The planner's route as the closed loop's course (swim_course): the glue
 * between planner/ and ctrl/, which do not know each other. */
#ifndef SWIM_COURSE_H
#define SWIM_COURSE_H

#include "swim_loop.h"
#include "swim_plan.h"
#include "swim_route.h"

/* Callbacks for swim_course.next: user is a swim_route, or a swim_plan. */
int swim_course_from_route(void *route, double x, double y, double heading, swim_goal *goal,
                           int *target);
int swim_course_from_plan(void *plan, double x, double y, double heading, swim_goal *goal,
                          int *target);
/* The same, for swim_course.peek: on a copy, the course itself untouched. */
int swim_course_peek_route(const void *route, double x, double y, double heading,
                           swim_goal *goal, int *target);
int swim_course_peek_plan(const void *plan, double x, double y, double heading, swim_goal *goal,
                          int *target);
/* For swim_course.pass: the route's waypoints reached at (x, y) passed. */
void swim_course_pass_route(void *route, double x, double y);

#endif
