/* The water the robot swims in: the current where and when it is.
 *
 *   current(x, y, t) = U(t) + G (x, y) + g(t)
 *
 * U(t) the uniform part: (current_x, current_y) until the first change,
 * then each change's (vx, vy) from its time on (steps: the integrator
 * stops at each and restarts, as at a breakpoint of the gait); G the
 * gradient [dux/dx dux/dy; duy/dx duy/dy] (1/s: a shear, a strain, a
 * vortex about the origin); g(t) a gust, an Ornstein-Uhlenbeck process of
 * sigma m/s per axis and correlation time tau, drawn (seeded) on a grid of
 * tau / 10 and a Catmull-Rom spline through its nodes, so that the
 * right-hand side stays continuous with its slope and the integrator's
 * error control holds.
 *
 * The current moves the robot through its drag, as a uniform current does
 * (the drag acts on the velocity through the water at the robot's centre);
 * a shear's torque on the body is not modelled. */
#ifndef SWIM_WATER_H
#define SWIM_WATER_H

#include <stddef.h>

#include "swim_rng.h"
#include "swim_status.h"

#define SWIM_WATER_MAX_CHANGES 32

typedef struct {
    double t;               /* s */
    double vx, vy;          /* m/s: the uniform part from t on */
} swim_current_change;

/* What varies; all zero: the uniform, steady current of current_x, current_y. */
typedef struct {
    int n_changes;
    swim_current_change change[SWIM_WATER_MAX_CHANGES]; /* in increasing t */
    double gradient[4];     /* dux/dx, dux/dy, duy/dx, duy/dy, 1/s */
    double gust_sigma;      /* m/s per axis */
    double gust_tau;        /* s */
    unsigned long long seed;/* of the gust */
} swim_water;

/* 1 when the water varies in time or space (else the constant current). */
int swim_water_varies(const swim_water *w);

/* The gust's nodes, drawn as far as they are needed. */
typedef struct {
    double dt;              /* s between nodes */
    double *gx, *gy;        /* m/s */
    long n, cap;
    swim_rng rng;           /* kept here, so that the draws go on where they stopped */
    double decay, kick;     /* exp(-dt / tau), sigma sqrt(1 - decay^2) */
} swim_gust;

/* No gust when sigma is 0. */
swim_status swim_gust_init(swim_gust *g, const swim_water *w);
void swim_gust_free(swim_gust *g);
/* Draws the nodes up to t_end (s); SWIM_ERR_NOMEM. */
swim_status swim_gust_cover(swim_gust *g, double t_end);
/* The gust at t (s) within what is covered (the last node beyond it). */
void swim_gust_at(const swim_gust *g, double t, double *gx, double *gy);

/* The part of the current that varies in space or time (swim_water
 * above), in the units of whoever swims in it (the model's integration
 * units, or SI with t_unit = v_unit = 1): NULL in the right-hand side's
 * context for the uniform, steady current. */
typedef struct {
    double gradient[4];     /* dux/dx, dux/dy, duy/dx, duy/dy */
    const swim_gust *gust;  /* NULL: none */
    double t_unit, v_unit;  /* the gust's nodes are SI */
} swim_flow;

/* The part of the current at time t and position (x, y) that varies
 * (integration units), added to (cx, cy). */
static inline void swim_flow_add(const swim_flow *f, double t, double x, double y, double *cx,
                                 double *cy)
{
    *cx += f->gradient[0] * x + f->gradient[1] * y;
    *cy += f->gradient[2] * x + f->gradient[3] * y;
    if (f->gust) {
        double gx, gy;
        swim_gust_at(f->gust, t * f->t_unit, &gx, &gy);
        *cx += gx / f->v_unit;
        *cy += gy / f->v_unit;
    }
}

/* The current at (x, y) m at t s, m/s: the uniform part in force then
 * (base_x, base_y before the first change), the gradient's and the gust's
 * (g covered to t; NULL: none). What the plant swims in, for a caller
 * that compares an estimate with it (a fleet's field). */
void swim_water_at(const swim_water *w, double base_x, double base_y, const swim_gust *g,
                   double t, double x, double y, double *cx, double *cy);

/* A change to add in time order; SWIM_ERR_INVALID when the table is
 * full or t is not after the last change's. */
swim_status swim_water_add_change(swim_water *w, double t, double vx, double vy);

#endif
