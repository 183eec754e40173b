/* The estimator's noise, as it measures it (ctrl/swim_est_noise.c):
 * private to the estimator. */
#ifndef SWIM_EST_NOISE_H
#define SWIM_EST_NOISE_H

#include "swim_estimator.h"

/* A cycle's innovation (heading, rad; x, y, m: the model's alone, before
 * the poses' errors) into the measured noise. */
void swim_est_measure_noise(swim_estimator *e, const swim_est_measurement *m, const double r[3]);
/* The tracker's noise on one pose (m) that the state carries; 0: none known. */
double swim_est_pose_noise(const swim_estimator *e);
/* A measured heading's noise the filter takes (rad): heading_sigma, or the
 * measured one when over twice it (tune_noise). */
double swim_est_heading_sigma(const swim_estimator *e);
/* 1 once the noise is known: not tuned, measured, or told at rest. */
int swim_est_noise_known(const swim_estimator *e);

#endif
