/* A measured phi through the full model: through its samples alone, or
 * with the servo's path between them. */
#include <gsl/gsl_interp.h>
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdlib.h>

#include "swim_quantile.h"
#include "swim_servo_model.h"

#define TINY 1e-9 /* s: shorter moves are not integrated */

/* A measured phi between its samples: Steffen's monotone cubic through
 * them (no overshoot between two samples, its slope continuous), swum as
 * straight moves of at most FOLLOW_STEP: a phi_dot that only jumps at the
 * samples would flip the flaps where the robot did not. */
#define FOLLOW_STEP 0.002 /* s: a lobe's curve off its chords by under 1e-4 rad */

swim_status swim_sim_follow_measured(swim_sim *sim, const double *t, const double *phi,
                                     long n, double offset, double t_end,
                                     const swim_observer *obs)
{
    /* the robot at rest at t = 0 is the first knot: phi = 0 there */
    double *kt = malloc(sizeof(double) * (size_t)(n + 1)), *kp = malloc(sizeof(double) * (size_t)(n + 1));
    if (!kt || !kp) {
        free(kt);
        free(kp);
        return SWIM_ERR_NOMEM;
    }
    long m = 0;
    kt[m] = 0;
    kp[m++] = 0;
    for (long k = 0; k < n; k++)
        if (isfinite(phi[k]) && t[k] > kt[m - 1] + TINY) {
            kt[m] = t[k];
            kp[m++] = phi[k] + offset;
        }
    gsl_interp *in = m >= 3 ? gsl_interp_alloc(gsl_interp_steffen, (size_t)m) : NULL;
    gsl_interp_accel *acc = in ? gsl_interp_accel_alloc() : NULL;
    if (in && acc)
        gsl_interp_init(in, kt, kp, (size_t)m);
    swim_status st = (m >= 3 && !(in && acc)) ? SWIM_ERR_NOMEM : SWIM_OK;
    double t0 = 0, phi0 = 0, last = kt[m - 1];
    while (st == SWIM_OK && t0 < t_end - TINY) {
        double t1 = fmin(t_end, t0 + FOLLOW_STEP), p1;
        if (t1 >= last)
            p1 = kp[m - 1]; /* held after the last sample */
        else if (in)
            p1 = gsl_interp_eval(in, kt, kp, t1, acc);
        else
            p1 = kp[0] + (kp[1] - kp[0]) * t1 / kt[1];
        st = swim_sim_follow(sim, t1, phi0, (p1 - phi0) / (t1 - t0), obs);
        t0 = t1;
        phi0 = p1;
    }
    gsl_interp_accel_free(acc);
    gsl_interp_free(in);
    free(kt);
    free(kp);
    return st;
}

/* v at x, straight between the points (t increasing, held past the last);
 * *at walks on with x increasing. */
static double straight_between(const double *t, const double *v, long n, long *at, double x)
{
    while (*at + 1 < n && t[*at + 1] <= x)
        (*at)++;
    if (*at + 1 >= n)
        return v[n - 1];
    double f = (x - t[*at]) / (t[*at + 1] - t[*at]);
    return v[*at] + f * (v[*at + 1] - v[*at]);
}

/* phi where the servo's path puts it at t. */
static double on_path(const swim_servo_path *c, long *at, double t)
{
    return straight_between(c->t, c->phi, c->n, at, t);
}

/* White noise's spread from the robust spread of its second differences:
 * their median |d2| is 0.6745 sqrt(6) sigma. NAN with under 10 values. */
static double noise_of(const double *c, long m)
{
    if (m < 10)
        return NAN;
    double *d2 = malloc(sizeof(double) * (size_t)m);
    if (!d2)
        return NAN;
    long k = 0;
    for (long s = 1; s + 1 < m; s++)
        d2[k++] = fabs(c[s - 1] - 2 * c[s] + c[s + 1]);
    swim_sort_doubles(d2, k);
    double sigma = swim_quantile_sorted(d2, k, 0.5) / (0.6745 * sqrt(6.0));
    free(d2);
    return sigma;
}

/* The correction, a straight line between knots fitted to the samples by
 * least squares: a tracked phi's noise, differentiated between two
 * samples, would be a phi_dot the servo never had (0.5 deg at 100 Hz is
 * 1.2 rad/s), and a phi_dot that wavers near a lobe's end flips the flaps
 * where the robot did not; what the servo's path misses (its lag, a
 * marker's drift, a clock's offset) is slow beside that. The knots are as
 * far apart as the samples' noise needs for each to be within KNOT_NOISE
 * (a straight-line spline's knot has about 4 sigma^2 / samples of
 * variance): measured on the virtual tank, knots 2 mrad noisy moved the
 * fitted lift by 2 to 4 % with a misfit, 4 mrad by 12 %. */
#define MIN_KNOT_SPACING 0.1 /* s: a lobe's offset of 30 mrad followed to 2 mrad */
#define MAX_KNOT_SPACING 5.0 /* s: beyond, the record alone is as good */
#define KNOT_NOISE 1e-3      /* rad */
#define REST_WEIGHT 10.0  /* the robot at rest at t = 0: the correction is 0 there */
#define GAP_WEIGHT 1e-3   /* neighbouring knots alike: a knot with no sample has a value */

typedef struct {
    double *t, *c;
    long n;
} knots;

/* Adds one sample's weight w at t (s from the first knot) and value c. */
static void add_sample(gsl_vector *diag, gsl_vector *off, gsl_vector *rhs, long nk, double h,
                       double t, double c, double w)
{
    long j = (long)floor(t / h);
    if (j >= nk - 1)
        j = nk - 2;
    double f = t / h - (double)j;
    f = fmin(fmax(f, 0), 1);
    *gsl_vector_ptr(diag, (size_t)j) += w * (1 - f) * (1 - f);
    *gsl_vector_ptr(diag, (size_t)j + 1) += w * f * f;
    *gsl_vector_ptr(off, (size_t)j) += w * f * (1 - f);
    *gsl_vector_ptr(rhs, (size_t)j) += w * (1 - f) * c;
    *gsl_vector_ptr(rhs, (size_t)j + 1) += w * f * c;
}

/* How far apart the knots are for the samples' corrections (t increasing). */
static double knot_spacing(const double *t, const double *c, long m)
{
    double sigma = noise_of(c, m), span = m > 1 ? t[m - 1] - t[0] : 0;
    if (!(sigma > 0) || !(span > 0))
        return MIN_KNOT_SPACING;
    double rate = (double)(m - 1) / span, h = 4 * sigma * sigma / (rate * KNOT_NOISE * KNOT_NOISE);
    return fmin(fmax(h, MIN_KNOT_SPACING), MAX_KNOT_SPACING);
}

/* The correction's knots from the samples' corrections (t increasing). */
static swim_status fit_knots(const double *t, const double *c, long m, knots *k)
{
    double h = knot_spacing(t, c, m);
    long nk = (long)ceil((m ? t[m - 1] : 0) / h) + 2;
    gsl_vector *diag = gsl_vector_calloc((size_t)nk), *off = gsl_vector_calloc((size_t)nk - 1),
               *rhs = gsl_vector_calloc((size_t)nk), *sol = gsl_vector_alloc((size_t)nk);
    k->t = malloc(sizeof(double) * (size_t)nk);
    k->c = malloc(sizeof(double) * (size_t)nk);
    k->n = nk;
    swim_status st = diag && off && rhs && sol && k->t && k->c ? SWIM_OK : SWIM_ERR_NOMEM;
    if (st == SWIM_OK) {
        add_sample(diag, off, rhs, nk, h, 0, 0, REST_WEIGHT);
        for (long s = 0; s < m; s++)
            add_sample(diag, off, rhs, nk, h, t[s], c[s], 1);
        for (long j = 0; j + 1 < nk; j++) {
            *gsl_vector_ptr(diag, (size_t)j) += GAP_WEIGHT;
            *gsl_vector_ptr(diag, (size_t)j + 1) += GAP_WEIGHT;
            *gsl_vector_ptr(off, (size_t)j) -= GAP_WEIGHT;
        }
        if (gsl_linalg_solve_symm_tridiag(diag, off, rhs, sol) != GSL_SUCCESS)
            st = SWIM_ERR_NONFINITE;
        for (long j = 0; st == SWIM_OK && j < nk; j++) {
            k->t[j] = (double)j * h;
            k->c[j] = gsl_vector_get(sol, (size_t)j);
        }
    }
    gsl_vector_free(diag);
    gsl_vector_free(off);
    gsl_vector_free(rhs);
    gsl_vector_free(sol);
    return st;
}

/* The correction at t, straight between knots. */
static double correction(const knots *k, long *at, double t)
{
    return straight_between(k->t, k->c, k->n, at, t);
}

/* Swims the servo's path plus the correction, straight between every
 * corner of the one and every knot of the other. */
static swim_status follow_corrected(swim_sim *sim, const swim_servo_path *c, const knots *k,
                                    double t_end, const swim_observer *obs)
{
    long i = 0, j = 0, ci = 0, cj = 0;
    double t0 = 0, phi0 = 0;
    swim_status st = SWIM_OK;
    while (st == SWIM_OK && t0 < t_end - TINY) {
        while (i < c->n && c->t[i] <= t0 + TINY)
            i++;
        while (j < k->n && k->t[j] <= t0 + TINY)
            j++;
        double t1 = t_end;
        if (i < c->n)
            t1 = fmin(t1, c->t[i]);
        if (j < k->n)
            t1 = fmin(t1, k->t[j]);
        double p1 = on_path(c, &ci, t1) + correction(k, &cj, t1);
        st = swim_sim_follow(sim, t1, phi0, (p1 - phi0) / (t1 - t0), obs);
        t0 = t1;
        phi0 = p1;
    }
    return st;
}

/* The samples (finite, in [0, t_end], t increasing) and where each puts
 * phi (plus offset) off the servo's path through the pulses: its corners
 * in *path, the m samples' instants and corrections in *ct, *c. */
static swim_status corrections(double max_rate, double max_width, const swim_servo_pulse *pulse,
                               long n_pulse, const double *t, const double *phi, long n,
                               double offset, double t_end, swim_servo_path *path, double **ct,
                               double **c, long *m)
{
    *ct = malloc(sizeof(double) * (size_t)(n + 1));
    *c = malloc(sizeof(double) * (size_t)(n + 1));
    *m = 0;
    swim_status st = *ct && *c ? swim_servo_model_path(max_rate, max_width, pulse, n_pulse, t_end,
                                                       path)
                               : SWIM_ERR_NOMEM;
    if (st != SWIM_OK) {
        *path = (swim_servo_path){0};
        return st;
    }
    long at = 0;
    for (long s = 0; s < n; s++)
        if (isfinite(phi[s]) && t[s] >= 0 && t[s] <= t_end && (*m == 0 || t[s] > (*ct)[*m - 1])) {
            (*ct)[*m] = t[s];
            (*c)[(*m)++] = phi[s] + offset - on_path(path, &at, t[s]);
        }
    return SWIM_OK;
}

swim_status swim_sim_follow_shaped(swim_sim *sim, double max_rate, double max_width,
                                   const swim_servo_pulse *pulse, long n_pulse, const double *t,
                                   const double *phi, long n, double offset, double t_end,
                                   const swim_observer *obs)
{
    swim_servo_path path;
    double *ct, *c;
    long m;
    knots k = {0};
    swim_status st = corrections(max_rate, max_width, pulse, n_pulse, t, phi, n, offset, t_end,
                                 &path, &ct, &c, &m);
    if (st == SWIM_OK)
        st = fit_knots(ct, c, m, &k);
    if (st == SWIM_OK)
        st = follow_corrected(sim, &path, &k, t_end, obs);
    swim_servo_path_free(&path);
    free(ct);
    free(c);
    free(k.t);
    free(k.c);
    return st;
}

double swim_phi_knot_spacing(double max_rate, double max_width, const swim_servo_pulse *pulse,
                             long n_pulse, const double *t, const double *phi, long n,
                             double *noise)
{
    *noise = NAN;
    double t_end = 0;
    for (long s = 0; s < n; s++)
        if (isfinite(phi[s]))
            t_end = fmax(t_end, t[s]);
    swim_servo_path path = {0};
    double *ct = NULL, *c = NULL, h = NAN;
    long m;
    if (n >= 10 && corrections(max_rate, max_width, pulse, n_pulse, t, phi, n, 0, t_end, &path,
                               &ct, &c, &m) == SWIM_OK) {
        *noise = noise_of(c, m);
        h = knot_spacing(ct, c, m);
    }
    swim_servo_path_free(&path);
    free(ct);
    free(c);
    return h;
}
