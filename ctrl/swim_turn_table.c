/* The map's inverse tabulated: the fastest gait for each heading change. */
#include "swim_turn_table.h"

#include <math.h>

swim_status swim_turn_table_build(swim_turn_table *t, const swim_map *map)
{
    double w1, w2, got;
    swim_status st;
    /* the extremes: asking for more than any gait can do gives the most */
    if ((st = swim_map_gait_for_turn(map, -10.0, &w1, &w2, &t->turn_min)) != SWIM_OK ||
        (st = swim_map_gait_for_turn(map, 10.0, &w1, &w2, &t->turn_max)) != SWIM_OK)
        return st;
    for (int k = 0; k < SWIM_TURN_TABLE_SIZE; k++) {
        double want = t->turn_min + (t->turn_max - t->turn_min) * k / (SWIM_TURN_TABLE_SIZE - 1);
        if ((st = swim_map_gait_for_turn(map, want, &t->omega1[k], &t->omega2[k], &got)) != SWIM_OK)
            return st;
    }
    if ((st = swim_map_gait_for_turn(map, 0.0, &w1, &w2, &got)) != SWIM_OK)
        return st;
    t->cruise = 0.5 * (w1 + w2);
    t->top_speed = swim_map_eval(map, SWIM_MAP_DFORWARD, w1, w2, NULL, NULL) /
                   swim_map_eval(map, SWIM_MAP_PERIOD, w1, w2, NULL, NULL);
    return SWIM_OK;
}

void swim_turn_table_gait(const swim_turn_table *t, double turn, double *w1, double *w2)
{
    int k;
    double f;
    swim_grid_cell((turn - t->turn_min) / (t->turn_max - t->turn_min) * (SWIM_TURN_TABLE_SIZE - 1),
                   SWIM_TURN_TABLE_SIZE, &k, &f);
    *w1 = (1 - f) * t->omega1[k] + f * t->omega1[k + 1];
    *w2 = (1 - f) * t->omega2[k] + f * t->omega2[k + 1];
}
