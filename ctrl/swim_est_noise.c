/* The estimator's measurement of its own noise: covariance matching on
 * the innovations (swim_estimator.h), and the tracker's noise told at
 * rest; what of it the filter takes. */
#include "swim_est_noise.h"

#include <math.h>
#include <string.h>

/* Noise measured over about NOISE_CYCLES cycles, after at least NOISE_MIN;
 * taken when over TUNE_FACTOR times what the scenario says. */
#define NOISE_CYCLES 30.0
#define NOISE_MIN 10
#define TUNE_FACTOR 2.0

double swim_estimator_displacement_sigma(const swim_estimator *e)
{
    /* a displacement holds two positions' noise */
    return e->diffs >= NOISE_MIN ? sqrt(2 * fmax(0, -(e->lag1[1] + e->lag2[1]))) : NAN;
}

double swim_estimator_heading_noise(const swim_estimator *e)
{
    return e->diffs >= NOISE_MIN ? sqrt(fmax(0, -(e->lag1[0] + e->lag2[0]))) : NAN;
}

void swim_estimator_tracker_noise(swim_estimator *e, double sigma)
{
    if (sigma > 0 && isfinite(sigma))
        e->rest_noise = sigma;
}

double swim_estimator_position_sigma(const swim_estimator *e)
{
    /* covariance matching: a noise over twice what the scenario says is
     * taken as measured (under that, a map's error that alternates less
     * than the test can tell would be taken too: light_drag's 11 mm); the
     * tracker's at rest, a displacement's sqrt 2 times it, from the start */
    const swim_estimator_settings *s = &e->set;
    double ps = s->position_sigma;
    if (!s->tune_noise)
        return ps;
    double rest = sqrt(2) * e->rest_noise;
    if (rest > TUNE_FACTOR * ps)
        ps = rest;
    double dm = e->diffs >= NOISE_MIN ? swim_estimator_displacement_sigma(e) : 0;
    return dm > TUNE_FACTOR * ps ? dm : ps;
}

/* A cycle's innovation into the measured noise: its products with the
 * last two (a lost pose starts the chain again). */
void swim_est_measure_noise(swim_estimator *e, const swim_est_measurement *m, const double r[3])
{
    if (!m->has_position) {
        e->have_last_r = 0;
        return;
    }
    if (e->have_last_r == 2) {
        const double *r1 = e->last_r[0], *r2 = e->last_r[1];
        double v1[2] = {r[0] * r1[0], 0.5 * (r[1] * r1[1] + r[2] * r1[2])};
        double v2[2] = {r[0] * r2[0], 0.5 * (r[1] * r2[1] + r[2] * r2[2])};
        double a = e->diffs < NOISE_CYCLES ? 1.0 / (double)(e->diffs + 1) : 1 / NOISE_CYCLES;
        for (int i = 0; i < 2; i++) {
            e->lag1[i] += a * (v1[i] - e->lag1[i]);
            e->lag2[i] += a * (v2[i] - e->lag2[i]);
        }
        e->diffs++;
    }
    memcpy(e->last_r[1], e->last_r[0], sizeof e->last_r[0]);
    memcpy(e->last_r[0], r, sizeof e->last_r[0]);
    if (e->have_last_r < 2)
        e->have_last_r++;
}

/* The tracker's noise on one pose (m) that the state carries, with
 * tune_noise: as measured at rest (the poses' own scatter, whatever its
 * size), or a displacement's measured from the innovations when taken
 * (over twice position_sigma), which is two poses'; 0: none known, a
 * displacement's noise all white. */
double swim_est_pose_noise(const swim_estimator *e)
{
    if (!e->set.tune_noise)
        return 0;
    if (e->rest_noise > 0)
        return e->rest_noise;
    double ps = swim_estimator_position_sigma(e);
    return ps > e->set.position_sigma ? ps / sqrt(2) : 0;
}

double swim_est_heading_sigma(const swim_estimator *e)
{
    const swim_estimator_settings *s = &e->set;
    double hs = s->heading_sigma;
    if (s->tune_noise && e->diffs >= NOISE_MIN) {
        double hm = swim_estimator_heading_noise(e);
        if (hm > TUNE_FACTOR * hs)
            hs = hm;
    }
    return hs;
}

int swim_est_noise_known(const swim_estimator *e)
{
    return !e->set.tune_noise || e->diffs >= NOISE_MIN || e->rest_noise > 0;
}
