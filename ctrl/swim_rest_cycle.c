/* The first cycles from rest, swum by the full model. */
#include "swim_rest_cycle.h"

#include <math.h>

#include "swim_sim.h"

/* The robot where the tracker saw it: at the two instants asked. */
typedef struct {
    double x[2], y[2];
    int seen;
} seen_at;

static void keep(void *user, const swim_sample *s)
{
    seen_at *p = user;
    if (p->seen < 2) {
        p->x[p->seen] = s->x;
        p->y[p->seen] = s->y;
        p->seen++;
    }
}

swim_status swim_rest_cycle_displacement(const swim_rest_cycle *rc, double current_x,
                                         double current_y, double *dx, double *dy,
                                         double *heading_mean)
{
    if (rc->n < 1 || rc->n > SWIM_REST_CYCLES || !(rc->age >= 0))
        return SWIM_ERR_INVALID;
    swim_sim_settings set;
    swim_sim_settings_default(&set);
    set.sample_dt = 0;
    set.current_x = current_x;
    set.current_y = current_y;
    swim_sim sim;
    swim_status st = swim_sim_init(&sim, &rc->map->robot, rc->map->amplitude, &set,
                                   (swim_pose){0, 0, rc->heading});
    /* the last cycle's two poses, each age before its end (the first at
     * rest when the age reaches back before the start) */
    double t_end = 0, t_before = 0;
    for (int k = 0; k < rc->n; k++) {
        t_before = t_end;
        t_end += swim_gait_period(rc->omega1[k], rc->omega2[k]);
    }
    double t[2] = {t_before - rc->age, t_end - rc->age};
    seen_at p = {{0, 0}, {0, 0}, 0};
    int skip = t[0] <= 0;   /* at rest: (0, 0) */
    if (skip)
        p.seen = 1;
    swim_observer obs = {keep, NULL, &p, NULL};
    if (st == SWIM_OK)
        swim_sim_sample_at(&sim, t + skip, 2 - skip);
    swim_cycle c = {0};
    for (int k = 0; k < rc->n && st == SWIM_OK; k++)
        st = swim_sim_cycle(&sim, rc->omega1[k], rc->omega2[k], &obs, &c);
    if (st == SWIM_OK && p.seen < 2) { /* the end itself: swim_sim_cycle samples before it */
        p.x[1] = c.state_end[SWIM_S_X];
        p.y[1] = c.state_end[SWIM_S_Y];
    }
    if (st == SWIM_OK) {
        *dx = p.x[1] - p.x[0];
        *dy = p.y[1] - p.y[0];
        *heading_mean = c.theta_mean;
    }
    swim_sim_free(&sim);
    return st;
}
