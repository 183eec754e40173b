/* The assignment of least total cost (robots to slots): the Hungarian
 * method with potentials (Kuhn-Munkres, O(n^3)), exact for any finite
 * costs. Written here because none of the Debian libraries the project
 * uses has it (GSL has no assignment solver; NLopt and the others are
 * not combinatorial). */
#ifndef SWIM_ASSIGN_H
#define SWIM_ASSIGN_H

#include "swim_status.h"

/* cost: n x n, row-major (cost[i * n + j]: row i given column j). On
 * success to_col[i] is row i's column, a permutation of the least total
 * cost; SWIM_ERR_NOMEM, or SWIM_ERR_INVALID for a non-finite cost. */
swim_status swim_assign(const double *cost, int n, int *to_col);

#endif
