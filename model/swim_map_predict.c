/* The one-cycle predictor on the map: a cycle from a start, and the next
 * start from what was measured. */
#include "swim_map.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "swim_geom.h"
void swim_map_start_rest(double x, double y, double heading, swim_map_start *s)
{
    s->theta_start = heading;
    s->h0 = 0.0;
    s->x = x;
    s->y = y;
}

/* One cycle from `now` on the table: the cycle-mean heading and the start
 * of the next cycle. */
void swim_map_step(const swim_map *map, const swim_map_start *now, double w1,
                   double w2, double *heading_mean, swim_map_start *next)
{
    double v[SWIM_TR_NFIELDS];
    swim_map_transient_all(map, w1, w2, now->h0, v, NULL, NULL, NULL);
    double hm = now->theta_start + v[SWIM_TR_OFFSET];
    double f = v[SWIM_TR_DFORWARD], l = v[SWIM_TR_DLATERAL];
    swim_map_start s;
    s.theta_start = now->theta_start + v[SWIM_TR_DTHETA];
    s.h0 = v[SWIM_TR_HEND];
    double dx, dy;
    swim_from_heading_frame(hm, f, l, &dx, &dy);
    s.x = now->x + dx;
    s.y = now->y + dy;
    *heading_mean = hm;
    *next = s;
}

void swim_map_correct(const swim_map *map, double h0, double w1, double w2,
                      double heading_mean, double x, double y,
                      swim_map_start *next)
{
    double v[SWIM_TR_NFIELDS];
    swim_map_transient_all(map, w1, w2, h0, v, NULL, NULL, NULL);
    next->theta_start = heading_mean - v[SWIM_TR_OFFSET] + v[SWIM_TR_DTHETA];
    next->h0 = v[SWIM_TR_HEND];
    next->x = x;
    next->y = y;
}
