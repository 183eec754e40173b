/* A tracker's samples: freeing them, and how fast they say the robot swam
 * and turned. */
#include <math.h>
#include <stdlib.h>

#include "swim_fit.h"
#include "swim_quantile.h"

void swim_track_free(swim_track *t)
{
    free(t->point);
    t->point = NULL;
    t->n = 0;
}

/* The median of the speeds over spans of at least a second (the noise of
 * a few samples, a dropped frame, do not count), from the samples with
 * both x and y. */
double swim_track_typical_speed(const swim_track *t)
{
    long n = 0;
    double *speed = malloc(sizeof(double) * (size_t)(t->n > 0 ? t->n : 1));
    if (!speed)
        return NAN;
    long from = -1;
    for (long k = 0; k < t->n; k++) {
        const swim_track_point *p = &t->point[k];
        if (!p->has_x || !p->has_y)
            continue;
        if (from < 0) {
            from = k;
            continue;
        }
        const swim_track_point *q = &t->point[from];
        if (p->t - q->t >= 1.0) {
            speed[n++] = hypot(p->x - q->x, p->y - q->y) / (p->t - q->t);
            from = k;
        }
    }
    swim_sort_doubles(speed, n);
    double m = swim_quantile_sorted(speed, n, 0.5);
    free(speed);
    return m;
}

double swim_track_typical_turn_rate(const swim_track *t)
{
    long n = 0;
    double *rate = malloc(sizeof(double) * (size_t)(t->n > 0 ? t->n : 1));
    if (!rate)
        return NAN;
    long from = -1;
    for (long k = 0; k < t->n; k++) {
        const swim_track_point *p = &t->point[k];
        if (!p->has_theta)
            continue;
        if (from >= 0 && p->t - t->point[from].t >= 0.1) {
            rate[n++] = fabs(p->theta - t->point[from].theta) / (p->t - t->point[from].t);
            from = k;
        } else if (from < 0) {
            from = k;
        }
    }
    swim_sort_doubles(rate, n);
    double m = swim_quantile_sorted(rate, n, 0.5);
    free(rate);
    return m;
}
