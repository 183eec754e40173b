#include "swim_route.h"

#include <math.h>

void swim_route_settings_default(swim_route_settings *s)
{
    s->acceptance_radius = 0.1;
    s->lookahead = 0.3;
    s->integral_gain = 0.0;
}

double swim_heading_of(double dx, double dy)
{
    return atan2(-dx, dy);
}

double swim_wrap_angle(double a)
{
    return remainder(a, 2 * M_PI);
}

int swim_route_init(swim_route *r, const swim_route_settings *s, swim_point start,
                    const swim_point *wp, int n)
{
    if (n < 1 || n > SWIM_ROUTE_MAX)
        return -1;
    r->set = *s;
    r->wp[0] = start;
    for (int i = 0; i < n; i++)
        r->wp[i + 1] = wp[i];
    r->n = n;
    r->leg = 1;
    r->integral = 0;
    for (int i = 0; i < n; i++)
        r->miss[i] = INFINITY;
    return 0;
}

double swim_route_worst_miss(const swim_route *r)
{
    double w = 0;
    for (int i = 0; i < swim_route_reached(r); i++)
        w = fmax(w, r->miss[i]);
    return w;
}

int swim_route_done(const swim_route *r)
{
    return r->leg > r->n;
}

int swim_route_reached(const swim_route *r)
{
    return r->leg - 1;
}

int swim_route_target(const swim_route *r)
{
    return (r->leg > r->n ? r->n : r->leg) - 1;
}

void swim_route_leg(const swim_route *r, swim_point *from, swim_point *to)
{
    int leg = r->leg > r->n ? r->n : r->leg;
    *from = r->wp[leg - 1];
    *to = r->wp[leg];
}

/* Unit vector of the current leg; a zero-length leg points nowhere in
 * particular, so it takes +y. */
static void leg_frame(const swim_route *r, swim_point *a, double *ux, double *uy,
                      double *len)
{
    swim_point b;
    swim_route_leg(r, a, &b);
    double dx = b.x - a->x, dy = b.y - a->y;
    *len = hypot(dx, dy);
    if (*len > 0) {
        *ux = dx / *len;
        *uy = dy / *len;
    } else {
        *ux = 0;
        *uy = 1;
    }
}

void swim_route_errors(const swim_route *r, swim_point p, double *cross, double *along)
{
    swim_point a;
    double ux, uy, len;
    leg_frame(r, &a, &ux, &uy, &len);
    double px = p.x - a.x, py = p.y - a.y;
    *along = px * ux + py * uy;
    *cross = -px * uy + py * ux; /* left of the direction of travel: + */
}

int swim_route_update(swim_route *r, swim_point p)
{
    int passed = 0;
    while (!swim_route_done(r)) {
        swim_point a = r->wp[r->leg - 1], b = r->wp[r->leg];
        double dx = b.x - a.x, dy = b.y - a.y;
        double to_b = hypot(p.x - b.x, p.y - b.y);
        r->miss[r->leg - 1] = fmin(r->miss[r->leg - 1], to_b);
        /* past the finish line: the projection beyond b */
        int past = (p.x - b.x) * dx + (p.y - b.y) * dy > 0;
        if (to_b > r->set.acceptance_radius && !past)
            break;
        r->leg++;
        r->integral = 0;
        passed++;
    }
    return passed;
}

double swim_route_reference(swim_route *r, swim_point p)
{
    swim_point a;
    double ux, uy, len;
    leg_frame(r, &a, &ux, &uy, &len);
    double leg_heading = swim_heading_of(ux, uy);
    if (swim_route_done(r))
        return leg_heading;
    double cross, along;
    swim_route_errors(r, p, &cross, &along);
    double lookahead = r->set.lookahead;
    double e = cross + r->set.integral_gain * r->integral;
    if (r->set.integral_gain > 0) {
        /* anti-windup: the integral alone never asks for more than 45 deg */
        r->integral += cross;
        double cap = lookahead / r->set.integral_gain;
        r->integral = fmax(-cap, fmin(cap, r->integral));
    }
    /* cross > 0 (left of the leg) asks for a turn to the right, which is a
     * negative change of theta */
    return swim_wrap_angle(leg_heading - atan2(e, lookahead));
}

double swim_route_length(const swim_route *r)
{
    double s = 0;
    for (int i = 1; i <= r->n; i++)
        s += hypot(r->wp[i].x - r->wp[i - 1].x, r->wp[i].y - r->wp[i - 1].y);
    return s;
}
