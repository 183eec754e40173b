/* At the optimum: which keys are held (at a bound, or unseen), the
 * covariance of the others, (J^T W J)^-1 scaled by the reduced chi-square,
 * from the SVD of their Jacobian with its columns scaled to unit length (so
 * that the rank check does not depend on the keys' units), the
 * correlations, and the fit's own checks: the rank, weak keys, the
 * chi-square against its distribution and residuals correlated in time
 * (docs/calibration.md). */
#include <gsl/gsl_cdf.h>
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "swim_fit_problem.h"
#include "swim_servo_model.h"

/* Below this ratio of the smallest to the largest singular value the data
 * see some combination of keys about a thousand times less than the best
 * seen one: its estimate is noise. */
#define RANK_RATIO 1e-3
/* a key takes part in the unseen combination above this share of it */
#define NULL_SHARE 0.25
/* a key known to worse than this share of its value is weakly seen */
#define WEAK_SHARE 0.25
/* the chi-square test's level: a fit this unlikely does not fit */
#define MISFIT_P 1e-3
/* residuals this correlated from one sample to the next are not noise;
 * below MIN_PAIRS pairs the estimate is itself noise */
#define LAG1_LIMIT 0.5
#define MIN_PAIRS 20
/* residuals far below their sigma (an exact track) say nothing of it */
#define LAG1_MIN_CHI2 0.01
/* s: a tracked phi so noisy that its correction to the record's servo
 * needs knots further apart than this no longer follows the gait, and
 * moved the fitted lift by up to 5 % on the virtual tank (docs/calibration.md) */
#define PHI_KNOTS_LIMIT 0.25

__attribute__((format(printf, 2, 3)))
static void warn(swim_fit_result *r, const char *fmt, ...)
{
    if (r->n_warnings >= SWIM_FIT_MAX_WARNINGS)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(r->warning[r->n_warnings++], sizeof r->warning[0], fmt, ap);
    va_end(ap);
}

/* ---- the residuals ----------------------------------------------------- */

typedef struct {
    double sum2, lag, lag_norm;
    long n, pairs;
} channel_sums;

/* One residual of a channel (nothing when missing); prev is the last
 * sample's, for the lag-1 sum. */
static void add_value(channel_sums *c, double r, int present, double *prev, int *has_prev)
{
    if (!present) {
        *has_prev = 0;
        return;
    }
    c->sum2 += r * r;
    c->n++;
    if (*has_prev) {
        c->lag += r * *prev;
        c->lag_norm += 0.5 * (r * r + *prev * *prev);
        c->pairs++;
    }
    *prev = r;
    *has_prev = 1;
}

static swim_fit_channel channel_of(const channel_sums *c)
{
    swim_fit_channel ch = {c->n, c->sum2, NAN};
    if (c->pairs >= MIN_PAIRS && c->lag_norm > 0)
        ch.lag1 = c->lag / c->lag_norm;
    return ch;
}

static void residual_rms(const swim_fit_problem *p, const double *res, swim_fit_result *r)
{
    double sp_all = 0, sh_all = 0;
    long np_all = 0, nh_all = 0;
    r->n_obs = 0;
    for (int e = 0; e < p->n_exp; e++) {
        const swim_track *tr = &p->exp[e].track;
        const double *q = res + p->offset[e];
        double sp = 0, sh = 0;
        long np = 0, nh = 0;
        channel_sums pos = {0}, head = {0};
        double prev[3] = {0};
        int has_prev[3] = {0};
        for (long k = 0; k < tr->n; k++) {
            const swim_track_point *pt = &tr->point[k];
            double dx = q[3 * k] * p->set->position_sigma, dy = q[3 * k + 1] * p->set->position_sigma;
            if (pt->has_x || pt->has_y) {
                sp += dx * dx + dy * dy;
                np++;
            }
            if (pt->has_theta) {
                double dh = q[3 * k + 2] * p->set->heading_sigma;
                sh += dh * dh;
                nh++;
            }
            add_value(&pos, q[3 * k], pt->has_x, &prev[0], &has_prev[0]);
            add_value(&pos, q[3 * k + 1], pt->has_y, &prev[1], &has_prev[1]);
            add_value(&head, q[3 * k + 2], pt->has_theta, &prev[2], &has_prev[2]);
            r->n_obs += pt->has_x + pt->has_y + pt->has_theta;
        }
        r->exp_rms_position_m[e] = np ? sqrt(sp / np) : NAN;
        r->exp_rms_heading_deg[e] = nh ? sqrt(sh / nh) * 180 / M_PI : NAN;
        r->exp_position[e] = channel_of(&pos);
        r->exp_heading[e] = channel_of(&head);
        sp_all += sp;
        sh_all += sh;
        np_all += np;
        nh_all += nh;
    }
    r->rms_position_m = np_all ? sqrt(sp_all / np_all) : NAN;
    r->rms_heading_deg = nh_all ? sqrt(sh_all / nh_all) * 180 / M_PI : NAN;
    r->chi2 = 0;
    for (size_t i = 0; i < p->n_res; i++)
        r->chi2 += res[i] * res[i];
}

/* ---- held keys ----------------------------------------------------------- */

/* A key the fit pushed onto its bound: the optimum lies beyond, where the
 * logistic cannot go, so the fit crept a thousand times closer to the
 * bound than it started (the bound may be far from every value, as the
 * keys' default ranges are). */
static int at_bound(const swim_fit_settings *set, int j, double v, double v0)
{
    double lo = set->lo[j], hi = set->hi[j];
    return v - lo < 1e-3 * (v0 - lo) || hi - v < 1e-3 * (hi - v0);
}

/* ---- the checks ---------------------------------------------------------- */

/* Names the keys that take part in the combination of V's column c
 * (V's rows are the estimated keys, in order). */
static void name_unseen(const swim_fit_problem *p, const int *active, size_t ma,
                        const gsl_matrix *V, size_t c, double ratio, swim_fit_result *r)
{
    char keys[300] = "";
    int n = 0;
    for (size_t i = 0; i < ma; i++)
        if (fabs(gsl_matrix_get(V, i, c)) > NULL_SHARE) {
            snprintf(keys + strlen(keys), sizeof keys - strlen(keys), "%s%s", n ? " + " : "",
                     swim_fit_name(p->set, active[i]));
            n++;
        }
    warn(r, "nearly rank-deficient: the data see %s almost only in one combination "
            "(singular value ratio %.2g): hold all but one of them fixed",
         keys, ratio);
}

/* A key known to worse than a quarter of its value (a time offset: of
 * its bound's half-width, its value being near zero). */
static void check_weak(const swim_fit_problem *p, swim_fit_result *r)
{
    const swim_fit_settings *set = p->set;
    for (int j = 0; j < set->n_free; j++) {
        if (r->held[j] != SWIM_FIT_ESTIMATED || !isfinite(r->stderr_[j]))
            continue;
        double scale = set->key[j] ? fabs(r->value[j]) : 0.5 * (set->hi[j] - set->lo[j]);
        if (r->stderr_[j] > WEAK_SHARE * scale)
            warn(r, "the data determine %s only weakly: %.4g +- %.3g (%.0f %% of %s): swim a "
                    "longer or a turning experiment (swim fit --suggest ranks them), or hold it "
                    "fixed",
                 swim_fit_name(set, j), r->value[j], r->stderr_[j],
                 100 * r->stderr_[j] / scale, set->key[j] ? "its value" : "its bound's half-width");
    }
}

/* The experiment and channel that misfit most: the largest chi-square
 * per value. */
static void worst_channel(const swim_fit_problem *p, const swim_fit_result *r, int *exp,
                          int *heading)
{
    double most = -1;
    *exp = 0;
    *heading = 0;
    for (int e = 0; e < p->n_exp; e++)
        for (int h = 0; h < 2; h++) {
            const swim_fit_channel *c = h ? &r->exp_heading[e] : &r->exp_position[e];
            if (c->n > 0 && c->chi2 / (double)c->n > most) {
                most = c->chi2 / (double)c->n;
                *exp = e;
                *heading = h;
            }
        }
}

/* The phase (0..2 pi) of the gait's cycle at t: its segments' cycles,
 * stretched onto the experiment's length (a board's lobes are whole
 * ticks, so its cycles drift from the ideal ones'). */
static double cycle_phase(const swim_fit_experiment *x, double t)
{
    double ideal = swim_gait_duration(&x->gait), len = swim_fit_experiment_duration(x);
    double s = len > 0 ? t * ideal / len : t, at = 0;
    for (int g = 0; g < x->gait.n_segments; g++) {
        const swim_segment *seg = &x->gait.segment[g];
        double period = swim_gait_period(seg->omega1, seg->omega2);
        if (s < at + seg->cycles * period || g == x->gait.n_segments - 1)
            return 2 * M_PI * fmod(fmax(0, s - at) / period, 1.0);
        at += seg->cycles * period;
    }
    return 0;
}

/* The share of a heading residual's variance at the gait's cycle (a
 * least-squares sinusoid in each cycle's phase: the rocking). */
static double share_at_gait(const swim_fit_problem *p, int e, const double *res)
{
    const swim_fit_experiment *x = &p->exp[e];
    double scc = 0, sss = 0, scs = 0, sc = 0, ss = 0, all = 0;
    for (long k = 0; k < x->track.n; k++) {
        if (!x->track.point[k].has_theta)
            continue;
        double ph = cycle_phase(x, x->track.point[k].t), v = res[3 * k + 2];
        double c = cos(ph), s = sin(ph);
        scc += c * c, sss += s * s, scs += c * s, sc += c * v, ss += s * v, all += v * v;
    }
    double det = scc * sss - scs * scs;
    if (!(det > 0) || !(all > 0))
        return 0;
    double a = (sc * sss - ss * scs) / det, b = (ss * scc - sc * scs) / det;
    return (a * sc + b * ss) / all;
}

/* The share of the position residuals' variance that a straight line in
 * time explains, x and y each their own: a drift, which a current or a
 * drag held wrong makes. */
static double drift_share(const swim_fit_problem *p, int e, const double *res)
{
    const swim_track *tr = &p->exp[e].track;
    double explained = 0, all = 0;
    for (int c = 0; c < 2; c++) {
        double n = 0, st = 0, sv = 0, stt = 0, stv = 0, svv = 0;
        for (long k = 0; k < tr->n; k++) {
            if (!(c ? tr->point[k].has_y : tr->point[k].has_x))
                continue;
            double t = tr->point[k].t, v = res[3 * k + c];
            n++, st += t, sv += v, stt += t * t, stv += t * v, svv += v * v;
        }
        double var_t = stt - st * st / n, cov = stv - st * sv / n, var_v = svv - sv * sv / n;
        if (n > 2 && var_t > 0) {
            explained += cov * cov / var_t;
            all += var_v;
        }
    }
    return all > 0 ? explained / all : 0;
}

/* What the residuals' shape points to, for the misfit's warning. */
static void likely_cause(const swim_fit_problem *p, const double *res, int e,
                         char *cause, size_t size)
{
    const double *mine = res + p->offset[e];
    /* the heading's shape first, whichever channel misfits most */
    if (share_at_gait(p, e, mine) > 0.25)
        snprintf(cause, size, "the heading misses at the gait's frequency: the actuator (free "
                 "max_rate, the servo's; or track phi, the inner body), or a key that sizes the "
                 "rocking held wrong (drag_coeff, inertia_total)");
    else if (drift_share(p, e, mine) > 0.5)
        snprintf(cause, size, "the positions drift apart along the track: a current the "
                 "experiment does not declare (free current_x current_y), or drag_coeff or "
                 "lift_coeff held wrong");
    else
        snprintf(cause, size, "an understated sigma, a tracker's clock offset (free "
                 "time_offset) or a model error (docs/calibration.md)");
}

static void check_goodness(const swim_fit_problem *p, const double *res, swim_fit_result *r)
{
    r->misfit = r->dof > 0 && r->p_value < MISFIT_P;
    if (r->misfit) {
        int e, h;
        worst_channel(p, r, &e, &h);
        const swim_fit_channel *c = h ? &r->exp_heading[e] : &r->exp_position[e];
        int white = isfinite(c->lag1) && c->lag1 < 0.2, pinned = -1;
        for (int j = 0; j < p->set->n_free && pinned < 0; j++)
            if (r->held[j] == SWIM_FIT_AT_BOUND)
                pinned = j;
        char cause[200];
        if (pinned >= 0)
            snprintf(cause, sizeof cause, "%s, held at its bound, may be why",
                     swim_fit_name(p->set, pinned));
        else if (white)
            snprintf(cause, sizeof cause, "its residuals are white: is the tracker's sigma "
                     "understated ([fit] position_sigma, heading_sigma_deg)?");
        else
            likely_cause(p, res, e, cause, sizeof cause);
        warn(r, "the model does not explain the data: chi-square %.6g for %ld degrees of freedom "
                "(reduced %.3g, p = %.2g); worst: %s's %s, %.3g x its sigma RMS; %s",
             r->chi2, r->dof, r->chi2_reduced, r->p_value, p->exp[e].name,
             h ? "heading" : "positions", sqrt(c->chi2 / (double)c->n), cause);
    }
    /* one line for every correlated channel */
    char list[400] = "";
    int n = 0;
    for (int e = 0; e < p->n_exp; e++)
        for (int h = 0; h < 2; h++) {
            const swim_fit_channel *c = h ? &r->exp_heading[e] : &r->exp_position[e];
            size_t used = strlen(list);
            if (isfinite(c->lag1) && c->lag1 > LAG1_LIMIT &&
                c->chi2 > LAG1_MIN_CHI2 * (double)c->n && used < sizeof list - 1) {
                snprintf(list + used, sizeof list - used, "%s%s's %s %.2f", n ? ", " : "",
                         p->exp[e].name, h ? "heading" : "positions", c->lag1);
                n++;
            }
        }
    if (n)
        warn(r, "the residuals are correlated in time (lag-1 autocorrelation: %s): a model or "
                "clock error (free time_offset), or a tracker that smooths its poses, not white "
                "noise",
             list);
}

/* How far apart a tracked phi's noise puts the knots of its correction to
 * the record's servo path (s), and that noise (rad): NAN without both. */
static double tracked_phi_knots(const swim_fit_problem *p, int e, double *noise)
{
    const swim_fit_experiment *x = &p->exp[e];
    *noise = NAN;
    if (!x->n_pulse || !x->track.n_phi)
        return NAN;
    double *phi = swim_fit_tracked_phi(x);
    double h = phi ? swim_phi_knot_spacing(p->set->extras.max_rate, x->max_width, x->pulse,
                                           x->n_pulse, p->times[e], phi, x->track.n, noise)
                   : NAN;
    free(phi);
    return h;
}

/* Records the model cannot swim exactly: cycles whose report was lost or
 * whose pulses came late, named; cycles that changed gait in their grace
 * where no record of the pulses says how; a tracked phi too noisy to
 * steer the model by. */
static void check_records(const swim_fit_problem *p, swim_fit_result *r)
{
    for (int e = 0; e < p->n_exp; e++) {
        const swim_fit_experiment *x = &p->exp[e];
        r->n_inexact += x->n_inexact;
        if (x->n_inexact) {
            char list[200] = "";
            for (long k = 0; k < x->n_inexact && strlen(list) < sizeof list - 16; k++)
                snprintf(list + strlen(list), sizeof list - strlen(list), "%s%ld", k ? " " : "",
                         x->inexact[k]);
            warn(r, "%s: the record does not say exactly what the servo did in %ld cycles (a "
                    "report lost, or pulses late): %s%s; the fit swims them roughly",
                 x->name, x->n_inexact, list, x->n_inexact > 30 ? " ..." : "");
        }
        double noise, knots = tracked_phi_knots(p, e, &noise);
        if (knots > PHI_KNOTS_LIMIT)
            warn(r, "%s: its tracked phi is %.2f deg noisy about the record's servo, so the "
                    "model follows it only %.2g s at a time, too slowly for the gait: the fit "
                    "may be a few %% off; without the phi column the record alone drives the "
                    "model",
                 x->name, noise * 180 / M_PI, knots);
        if (!x->n_pulse && !x->track.n_phi && x->switched)
            warn(r, "%s: %ld cycles changed gait in their first ticks and no record of the "
                    "pulses says how: the fit swims them as ideal lobes", x->name, x->switched);
    }
}

/* ---- the covariance ---------------------------------------------------- */

typedef struct {
    gsl_matrix *A, *V;
    gsl_vector *S, *work;
} svd_buffers;

static void svd_free(svd_buffers *b)
{
    gsl_matrix_free(b->A);
    gsl_matrix_free(b->V);
    gsl_vector_free(b->S);
    gsl_vector_free(b->work);
}

static int svd_alloc(svd_buffers *b, size_t n, size_t m)
{
    b->A = gsl_matrix_alloc(n, m);
    b->V = gsl_matrix_alloc(m, m);
    b->S = gsl_vector_alloc(m);
    b->work = gsl_vector_alloc(m);
    if (!b->A || !b->V || !b->S || !b->work) {
        svd_free(b);
        return 0;
    }
    return 1;
}

/* The covariance of the estimated keys from the SVD of their scaled
 * columns; a key in a direction of zero singular value has none. */
static void covariance(const int *active, size_t ma, const double *scale, const svd_buffers *b, swim_fit_result *r)
{
    double cov[SWIM_FIT_MAX_FREE][SWIM_FIT_MAX_FREE];
    int undetermined[SWIM_FIT_MAX_FREE] = {0};
    for (size_t k = 0; k < ma; k++)
        if (!(gsl_vector_get(b->S, k) > 0))
            for (size_t i = 0; i < ma; i++)
                undetermined[i] |= fabs(gsl_matrix_get(b->V, i, k)) > 1e-12;
    for (size_t i = 0; i < ma; i++)
        for (size_t j = 0; j < ma; j++) {
            double c = 0;
            for (size_t k = 0; k < ma; k++) {
                double s = gsl_vector_get(b->S, k);
                if (s > 0)
                    c += gsl_matrix_get(b->V, i, k) * gsl_matrix_get(b->V, j, k) / (s * s);
            }
            cov[i][j] = c;
        }
    for (size_t i = 0; i < ma; i++) {
        int a = active[i];
        double var = cov[i][i] * r->chi2_reduced / (scale[a] * scale[a]);
        r->stderr_[a] = !undetermined[i] && isfinite(var) ? sqrt(var) : NAN;
        double raw = cov[i][i] / (scale[a] * scale[a]);
        r->stderr_unscaled[a] = !undetermined[i] && isfinite(raw) ? sqrt(raw) : NAN;
        for (size_t j = 0; j < ma; j++) {
            int bj = active[j];
            r->correlation[a][bj] = i == j ? 1.0
                                    : undetermined[i] || undetermined[j]
                                        ? NAN
                                        : cov[i][j] / sqrt(cov[i][i] * cov[j][j]);
        }
    }
}

swim_status swim_fit_statistics(const swim_fit_problem *p, const double *u, const gsl_matrix *J,
                                const double *res, swim_fit_result *r)
{
    const swim_fit_settings *set = p->set;
    size_t n = J->size1, m = (size_t)set->n_free;
    residual_rms(p, res, r);
    /* the columns in the keys' own units, their lengths, J^T J */
    double scale[SWIM_FIT_MAX_FREE];
    for (size_t j = 0; j < m; j++) {
        double slope = swim_fit_slope(p, (int)j, u[j]), norm = 0;
        for (size_t i = 0; i < n && slope > 0; i++) {
            double a = gsl_matrix_get(J, i, j) / slope;
            norm += a * a;
        }
        scale[j] = sqrt(norm);
        if (at_bound(set, (int)j, r->value[j], r->initial[j]))
            r->held[j] = SWIM_FIT_AT_BOUND;
        else if (!(scale[j] > 0) || !isfinite(scale[j]))
            r->held[j] = SWIM_FIT_UNSEEN;
        else
            r->held[j] = SWIM_FIT_ESTIMATED;
        r->stderr_[j] = NAN;
        for (size_t i = 0; i < m; i++)
            r->correlation[j][i] = r->correlation[i][j] = i == j ? 1.0 : NAN;
    }
    int active[SWIM_FIT_MAX_FREE];
    size_t ma = 0;
    for (size_t j = 0; j < m; j++) {
        if (r->held[j] == SWIM_FIT_AT_BOUND)
            warn(r, "%s ended at its bound (%g, %g): widen the bound or check the data; it is "
                    "held there for the others' errors",
                 swim_fit_name(set, (int)j), set->lo[j], set->hi[j]);
        else if (r->held[j] == SWIM_FIT_UNSEEN)
            warn(r, "the data do not see %s at all: hold it fixed", swim_fit_name(set, (int)j));
        else
            active[ma++] = (int)j;
    }
    memset(r->information, 0, sizeof r->information);
    r->dof = r->n_obs - (long)ma;
    r->chi2_reduced = r->dof > 0 ? r->chi2 / (double)r->dof : NAN;
    r->p_value = r->dof > 0 ? gsl_cdf_chisq_Q(r->chi2, (double)r->dof) : NAN;
    r->singular_ratio = ma ? 1.0 : 0.0;
    if (ma > 0) {
        svd_buffers b;
        if (!svd_alloc(&b, n, ma))
            return SWIM_ERR_NOMEM;
        for (size_t c = 0; c < ma; c++) {
            int a = active[c];
            double slope = swim_fit_slope(p, a, u[a]);
            for (size_t i = 0; i < n; i++)
                gsl_matrix_set(b.A, i, c, gsl_matrix_get(J, i, (size_t)a) / slope / scale[a]);
        }
        gsl_linalg_SV_decomp(b.A, b.V, b.S, b.work);
        /* J^T J from the decomposition, A^T A = V S^2 V^T, in the keys' units */
        for (size_t c = 0; c < ma; c++)
            for (size_t d = 0; d < ma; d++) {
                double s = 0;
                for (size_t k = 0; k < ma; k++) {
                    double sk = gsl_vector_get(b.S, k);
                    s += gsl_matrix_get(b.V, c, k) * sk * sk * gsl_matrix_get(b.V, d, k);
                }
                r->information[active[c]][active[d]] = s * scale[active[c]] * scale[active[d]];
            }
        double smax = gsl_vector_get(b.S, 0), smin = gsl_vector_get(b.S, ma - 1);
        r->singular_ratio = smax > 0 ? smin / smax : 0;
        covariance(active, ma, scale, &b, r);
        for (size_t c = 0; c < ma; c++)
            if (!(gsl_vector_get(b.S, c) > RANK_RATIO * smax))
                name_unseen(p, active, ma, b.V, c, smax > 0 ? gsl_vector_get(b.S, c) / smax : 0,
                            r);
        svd_free(&b);
    }
    check_weak(p, r);
    check_goodness(p, res, r);
    check_records(p, r);
    return SWIM_OK;
}
