/* Plane geometry in the model's convention, shared by every layer.
 *
 * Headings: theta = 0 swims towards world +Y and counter-clockwise is
 * positive, so a heading's unit direction is (-sin theta, cos theta) and
 * a direction (dx, dy) has the heading atan2(-dx, dy). A displacement
 * "forward" runs along a heading; "lateral" runs to its right (the body's
 * +x axis). Cross-track errors are positive to the left of a line. */
#ifndef SWIM_GEOM_H
#define SWIM_GEOM_H

#include <math.h>

typedef struct {
    double x, y;
} swim_point;

/* A straight line: a point on it and its unit direction. */
typedef struct {
    double ax, ay;
    double ux, uy;
} swim_line;

/* The angle in [-pi, pi]. */
static inline double swim_wrap_angle(double a)
{
    return remainder(a, 2 * M_PI);
}

static inline double swim_heading_of(double dx, double dy)
{
    return atan2(-dx, dy);
}

static inline void swim_heading_dir(double heading, double *ux, double *uy)
{
    *ux = -sin(heading);
    *uy = cos(heading);
}

/* The line through (x, y) along the heading. */
static inline swim_line swim_line_along(double x, double y, double heading)
{
    swim_line l = {x, y, -sin(heading), cos(heading)};
    return l;
}

/* Signed distance of (x, y) from the line, positive to its left. */
static inline double swim_cross_track(const swim_line *l, double x, double y)
{
    return -(x - l->ax) * l->uy + (y - l->ay) * l->ux;
}

/* Forward and lateral parts of a displacement, in the frame of the heading. */
static inline void swim_to_heading_frame(double heading, double dx, double dy, double *forward,
                                         double *lateral)
{
    double s = sin(heading), c = cos(heading);
    *forward = -s * dx + c * dy;
    *lateral = c * dx + s * dy;
}

/* The world displacement of forward and lateral parts along the heading. */
static inline void swim_from_heading_frame(double heading, double forward, double lateral,
                                           double *dx, double *dy)
{
    double s = sin(heading), c = cos(heading);
    *dx = -s * forward + c * lateral;
    *dy = c * forward + s * lateral;
}

/* The noise on a position (m, per axis) from n >= 2 poses of a robot at
 * rest: their scatter about their mean, both axes pooled. */
static inline double swim_rest_scatter(const double *x, const double *y, long n)
{
    if (n < 2)
        return NAN;
    double mx = 0, my = 0, ss = 0;
    for (long k = 0; k < n; k++) {
        mx += x[k] / (double)n;
        my += y[k] / (double)n;
    }
    for (long k = 0; k < n; k++)
        ss += (x[k] - mx) * (x[k] - mx) + (y[k] - my) * (y[k] - my);
    return sqrt(ss / (2.0 * (double)(n - 1)));
}

#endif
