/* The current over a tank as several robots measured it: each robot's
 * estimate of the current where it was, fitted by weighted least squares
 * to a uniform part and a gradient,
 *
 *   c(p) = c0 + G (p - p0),
 *
 * the form of the water the model swims in (swim_water.h, without its
 * gust). Each sample weighs by its own variance; the gradient has a prior
 * of zero with gradient_sigma (1/s), so that a fleet in a line, which
 * says nothing of the gradient across it, is read as uniform there; only
 * the samples of the last `memory` s count, so a current that changes is
 * followed. The fit's covariance gives the field's standard deviation
 * anywhere. GSL's weighted linear least squares (gsl_multifit_wlinear). */
#ifndef SWIM_WATER_FIELD_H
#define SWIM_WATER_FIELD_H

#include "swim_status.h"

typedef struct {
    double t;               /* s */
    double x, y;            /* m: where the robot was */
    double cx, cy;          /* m/s: its estimate of the current there */
    double sigma;           /* m/s: its standard deviation, per axis */
} swim_field_sample;

#define SWIM_FIELD_PARAMS 6     /* c0x, c0y, dux/dx, dux/dy, duy/dx, duy/dy */

typedef struct {
    swim_field_sample *s;
    long n, cap;
    double x0, y0;          /* p0 */
    double memory;          /* s */
    double gradient_sigma;  /* 1/s */
    double theta[SWIM_FIELD_PARAMS];
    double cov[SWIM_FIELD_PARAMS * SWIM_FIELD_PARAMS];
    int fitted;             /* 0 until a fit with samples */
    long used;              /* samples in the last fit */
} swim_water_field;

void swim_water_field_init(swim_water_field *f, double x0, double y0, double memory,
                           double gradient_sigma);
void swim_water_field_free(swim_water_field *f);
/* SWIM_ERR_NOMEM, or SWIM_ERR_INVALID for a sample not finite or of
 * sigma <= 0. */
swim_status swim_water_field_add(swim_water_field *f, const swim_field_sample *s);
/* The fit to the samples of (t - memory, t]; SWIM_ERR_NOMEM or
 * SWIM_ERR_NONFINITE (GSL found no fit), the last fit kept. Without samples the field is
 * still unknown (swim_water_field_at's sigma INFINITY). */
swim_status swim_water_field_fit(swim_water_field *f, double t);
/* The water changed for the whole fleet (most robots saw a step): the
 * samples before t are forgotten, and the field is unknown until the
 * next fit takes new ones. */
void swim_water_field_forget_before(swim_water_field *f, double t);

/* The field at (x, y): the current (m/s) and its standard deviation per
 * axis (INFINITY before a fit). */
void swim_water_field_at(const swim_water_field *f, double x, double y, double *cx, double *cy,
                         double *sigma);

#endif
