/* For the tests: the route's length bound after a given number of the
 * primal solver's iterations per smoothing level (swim_route_min_length
 * runs 3000). Fewer iterations give a looser bound, never a false one. */
#ifndef SWIM_ROUTE_BOUND_H
#define SWIM_ROUTE_BOUND_H

#include "swim_route.h"

double swim_route_min_length_iterations(const swim_route *r, int iterations);

#endif
