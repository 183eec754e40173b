/* Experiment design: which experiment to swim next. Each candidate of a
 * menu (gaits the servo allows, three lengths) is swum by the fitted robot
 * from rest in still water and tracked as the data were (their median
 * rate, their channels); its Jacobian adds J^T J to the information the
 * data hold, and the candidates are ranked by how far that shrinks the
 * determinant of the covariance (D-optimal design). */
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "swim_fit_problem.h"
#include "swim_gsl.h"
#include "swim_quantile.h"

static const double omega_share[] = {0.4, 0.65, 0.95}; /* of the servo's fastest gait */
static const int lengths[] = {6, 12, 24};                /* cycles, each a prefix of the last */
#define N_SHARES ((int)(sizeof omega_share / sizeof omega_share[0]))
#define N_LENGTHS ((int)(sizeof lengths / sizeof lengths[0]))

/* The data's median sampling interval and whether any track has theta. */
static double median_interval(const swim_fit_experiment *exp, int n_exp, int *theta)
{
    long n = 0;
    for (int e = 0; e < n_exp; e++)
        n += exp[e].track.n;
    double *dt = malloc(sizeof(double) * (size_t)(n > 0 ? n : 1)), m = 1.0 / 30;
    *theta = 0;
    if (!dt)
        return m;
    long k = 0;
    for (int e = 0; e < n_exp; e++)
        for (long i = 0; i < exp[e].track.n; i++) {
            *theta |= exp[e].track.point[i].has_theta;
            if (i > 0)
                dt[k++] = exp[e].track.point[i].t - exp[e].track.point[i - 1].t;
        }
    if (k > 0) {
        swim_sort_doubles(dt, k);
        double median = swim_quantile_sorted(dt, k, 0.5);
        m = median > 0 ? median : m;
    }
    free(dt);
    return m;
}

/* log det of the estimated keys' block of F (ma x ma); NAN when it is not
 * positive definite. inv (may be NULL) gets its inverse. */
static double log_det(const double F[SWIM_FIT_MAX_FREE][SWIM_FIT_MAX_FREE], const int *active,
                      int ma, double inv[SWIM_FIT_MAX_FREE][SWIM_FIT_MAX_FREE])
{
    gsl_matrix *A = gsl_matrix_alloc((size_t)ma, (size_t)ma);
    if (!A)
        return NAN;
    /* scaled to unit diagonal, so that keys of very different units do
     * not defeat the factorisation; the scale's log comes back below */
    double d[SWIM_FIT_MAX_FREE], ld = 0;
    for (int i = 0; i < ma; i++) {
        d[i] = sqrt(F[active[i]][active[i]]);
        if (!(d[i] > 0)) {
            gsl_matrix_free(A);
            return NAN;
        }
        ld += 2 * log(d[i]);
    }
    for (int i = 0; i < ma; i++)
        for (int j = 0; j < ma; j++)
            gsl_matrix_set(A, (size_t)i, (size_t)j, F[active[i]][active[j]] / (d[i] * d[j]));
    double out = NAN;
    if (gsl_linalg_cholesky_decomp1(A) == GSL_SUCCESS) {
        out = ld;
        for (int i = 0; i < ma; i++)
            out += 2 * log(gsl_matrix_get(A, (size_t)i, (size_t)i));
        if (inv && gsl_linalg_cholesky_invert(A) == GSL_SUCCESS)
            for (int i = 0; i < ma; i++)
                for (int j = 0; j < ma; j++)
                    inv[i][j] = gsl_matrix_get(A, (size_t)i, (size_t)j) / (d[i] * d[j]);
    }
    gsl_matrix_free(A);
    return out;
}

typedef struct {
    const swim_fit_settings *set;       /* the fit's, offsets of other experiments cut */
    const swim_fit_result *r;
    const int *active;
    int ma;
    double rate_dt;
    int theta;
    double log_det_now;                 /* of the data's information, the ratios' base */
} design;

/* The candidate experiment of one gait at its longest length, tracked at
 * the data's rate. */
static swim_status score_gait_track(const design *d, const swim_robot *fitted,
                                    double amplitude, double w1, double w2,
                                    swim_fit_experiment *x)
{
    memset(x, 0, sizeof *x);
    x->name = "candidate";
    x->gait.amplitude = amplitude;
    swim_gait_add(&x->gait, w1, w2, lengths[N_LENGTHS - 1]);
    double end = swim_gait_duration(&x->gait);
    long n = (long)floor(end / d->rate_dt) + 1;
    x->track.point = calloc((size_t)n, sizeof *x->track.point);
    if (!x->track.point)
        return SWIM_ERR_NOMEM;
    x->track.n = n;
    for (long k = 0; k < n; k++) {
        swim_track_point *p = &x->track.point[k];
        p->t = fmin(k * d->rate_dt, end);
        p->has_x = p->has_y = 1;
        p->has_theta = (unsigned char)d->theta;
    }
    /* the track is the fitted robot's own swim, so that each residual is
     * near zero and a heading's difference never wraps */
    swim_sample *own = malloc(sizeof *own * (size_t)n);
    /* the candidate is experiment 0 of its own problem: the shared offset,
     * no other experiment's (swim_fit_suggest moved those off it) */
    double offset = swim_fit_result_offset(d->set, d->r, 0);
    swim_fit_extras ex;
    swim_fit_result_extras(d->set, d->r, &ex);
    swim_status st = own ? swim_fit_predict_with(fitted, amplitude, &d->set->sim, &ex, x,
                                                 &x->start, offset, own)
                         : SWIM_ERR_NOMEM;
    for (long k = 0; st == SWIM_OK && k < n; k++) {
        x->track.point[k].x = own[k].x;
        x->track.point[k].y = own[k].y;
        x->track.point[k].theta = own[k].theta;
    }
    free(own);
    return st;
}

/* Each length's candidate from the candidate's Jacobian J (its rows in
 * time order): the information grows row by row, each length taking it
 * where its rows end, a prefix of the next length's. */
static void score_lengths(const design *d, const swim_fit_experiment *x, const gsl_matrix *J,
                          const double slope[SWIM_FIT_MAX_FREE], double w1, double w2,
                          swim_fit_candidate *out)
{
    double period = swim_gait_period(w1, w2);
    double F[SWIM_FIT_MAX_FREE][SWIM_FIT_MAX_FREE];
    memcpy(F, d->r->information, sizeof F);
    size_t i = 0, rows = 3 * (size_t)x->track.n;
    for (int L = 0; L < N_LENGTHS; L++) {
        swim_fit_candidate *c = &out[L];
        memset(c, 0, sizeof *c);
        c->omega1 = w1;
        c->omega2 = w2;
        c->cycles = lengths[L];
        c->duration_s = lengths[L] * period;
        for (; i < rows && x->track.point[i / 3].t <=
                               c->duration_s + swim_track_end_slack(c->duration_s); i++)
            for (int a = 0; a < d->ma; a++)
                for (int b = 0; b < d->ma; b++) {
                    int ja = d->active[a], jb = d->active[b];
                    F[ja][jb] += gsl_matrix_get(J, i, (size_t)ja) / slope[ja] *
                                 gsl_matrix_get(J, i, (size_t)jb) / slope[jb];
                }
        double inv[SWIM_FIT_MAX_FREE][SWIM_FIT_MAX_FREE];
        double then = log_det(F, d->active, d->ma, inv);
        c->det_ratio = exp(d->log_det_now - then);
        c->stderr_shrink = exp((d->log_det_now - then) / (2.0 * d->ma));
        for (int j = 0; j < d->set->n_free; j++)
            c->stderr_[j] = NAN;
        for (int a = 0; a < d->ma; a++)
            c->stderr_[d->active[a]] = sqrt(inv[a][a] * d->r->chi2_reduced);
    }
}

/* The candidates of one gait: its Jacobian over the longest length, each
 * length's rows a prefix of it. */
static swim_status score_gait(const design *d, const swim_robot *fitted, double amplitude,
                              double w1, double w2, swim_fit_candidate *out)
{
    swim_fit_experiment x;
    swim_status st = score_gait_track(d, fitted, amplitude, w1, w2, &x);
    swim_fit_problem p = {0};
    if (st == SWIM_OK)
        st = swim_fit_problem_init(&p, fitted, amplitude, d->set, &x, 1);
    gsl_matrix *J = st == SWIM_OK ? gsl_matrix_alloc(p.n_res, (size_t)d->set->n_free) : NULL;
    if (st == SWIM_OK && !J)
        st = SWIM_ERR_NOMEM;
    if (st == SWIM_OK) {
        double u[SWIM_FIT_MAX_FREE], slope[SWIM_FIT_MAX_FREE];
        for (int j = 0; j < d->set->n_free; j++)
            u[j] = swim_fit_coordinate(&p, j, d->r->value[j]);
        swim_fit_jacobian(&p, u, J);
        if (p.failed)
            st = SWIM_ERR_NONFINITE;
        for (int j = 0; j < d->set->n_free; j++)
            slope[j] = swim_fit_slope(&p, j, u[j]);
        if (st == SWIM_OK)
            score_lengths(d, &x, J, slope, w1, w2, out);
    }
    gsl_matrix_free(J);
    swim_fit_problem_free(&p);
    swim_track_free(&x.track);
    return st;
}

static int by_ratio(const void *a, const void *b)
{
    const swim_fit_candidate *x = a, *y = b;
    double p = isfinite(x->det_ratio) ? x->det_ratio : INFINITY;
    double q = isfinite(y->det_ratio) ? y->det_ratio : INFINITY;
    return (p > q) - (p < q);
}

int swim_fit_suggest_count(void)
{
    return N_SHARES * N_SHARES * N_LENGTHS;
}

swim_status swim_fit_suggest(const swim_robot *fitted, const swim_servo *servo,
                             const swim_fit_settings *set, const swim_fit_experiment *exp,
                             int n_exp, const swim_fit_result *r, swim_fit_candidate *out,
                             int *n_out, char *msg, size_t msg_size)
{
    *n_out = 0;
    int active[SWIM_FIT_MAX_FREE], ma = 0;
    for (int j = 0; j < set->n_free; j++)
        if (r->held[j] == SWIM_FIT_ESTIMATED)
            active[ma++] = j;
    if (ma == 0) {
        snprintf(msg, msg_size, "no key was estimated: nothing to design for");
        return SWIM_ERR_INVALID;
    }
    double now = log_det(r->information, active, ma, NULL);
    if (!isfinite(now)) {
        snprintf(msg, msg_size, "the fit's information is singular (a rank-deficient fit): "
                                "hold the keys its warning names, then ask again");
        return SWIM_ERR_INVALID;
    }
    /* a new experiment has its own clock and start: it tells nothing of
     * the others' offsets and starts, only of an offset all share */
    swim_fit_settings s = *set;
    for (int j = 0; j < s.n_free; j++)
        if (!s.key[j] && s.offset_of[j] >= 0)
            s.offset_of[j] = n_exp + 1;
    design d = {&s, r, active, ma, 0, 0, now};
    d.rate_dt = median_interval(exp, n_exp, &d.theta);
    double wmax = servo->max_rate / servo->amplitude;
    swim_status st = SWIM_OK;
    swim_gsl_enter();
    for (int a = 0; a < N_SHARES && st == SWIM_OK; a++)
        for (int b = 0; b < N_SHARES && st == SWIM_OK; b++) {
            double w1 = round(10 * omega_share[a] * wmax) / 10;
            double w2 = round(10 * omega_share[b] * wmax) / 10;
            st = score_gait(&d, fitted, servo->amplitude, w1, w2, out + *n_out);
            if (st == SWIM_OK)
                *n_out += N_LENGTHS;
        }
    swim_gsl_leave();
    if (st != SWIM_OK) {
        snprintf(msg, msg_size, "the fitted robot cannot swim a candidate experiment (%s)",
                 swim_status_string(st));
        return st;
    }
    qsort(out, (size_t)*n_out, sizeof *out, by_ratio);
    return SWIM_OK;
}
