/* At the optimum: covariance (J^T W J)^-1 scaled by the reduced
 * chi-square, from the SVD of the Jacobian with its columns scaled to unit
 * length (so that the rank check does not depend on the keys' units), the
 * correlations, and the keys a nearly rank-deficient Jacobian cannot tell
 * apart. */
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "swim_fit_problem.h"

/* Below this ratio of the smallest to the largest singular value the data
 * see some combination of keys about a thousand times less than the best
 * seen one: its estimate is noise (README "Calibration"). */
#define RANK_RATIO 1e-3
/* a key takes part in the unseen combination above this share of it */
#define NULL_SHARE 0.25

static void warn(swim_fit_result *r, const char *text)
{
    if (r->n_warnings < SWIM_FIT_MAX_WARNINGS)
        snprintf(r->warning[r->n_warnings++], sizeof r->warning[0], "%s", text);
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
            r->n_obs += pt->has_x + pt->has_y + pt->has_theta;
        }
        r->exp_rms_position_m[e] = np ? sqrt(sp / np) : NAN;
        r->exp_rms_heading_deg[e] = nh ? sqrt(sh / nh) * 180 / M_PI : NAN;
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

/* Names the keys that take part in the combination of V's column c. */
static void name_unseen(const swim_fit_problem *p, const gsl_matrix *V, size_t c, double ratio,
                        swim_fit_result *r)
{
    char keys[300] = "";
    int n = 0;
    for (int j = 0; j < p->set->n_free; j++)
        if (fabs(gsl_matrix_get(V, (size_t)j, c)) > NULL_SHARE) {
            snprintf(keys + strlen(keys), sizeof keys - strlen(keys), "%s%s", n ? " + " : "",
                     p->set->key[j]->key);
            n++;
        }
    char text[512];
    snprintf(text, sizeof text,
             "nearly rank-deficient: the data see %s almost only in one combination "
             "(singular value ratio %.2g): hold all but one of them fixed",
             keys, ratio);
    warn(r, text);
}

swim_status swim_fit_statistics(const swim_fit_problem *p, const double *u, const gsl_matrix *J,
                                const double *res, swim_fit_result *r)
{
    size_t n = J->size1, m = (size_t)p->set->n_free;
    residual_rms(p, res, r);
    long dof = r->n_obs - (long)m;
    r->chi2_reduced = dof > 0 ? r->chi2 / (double)dof : NAN;
    gsl_matrix *A = gsl_matrix_alloc(n, m);
    gsl_matrix *V = gsl_matrix_alloc(m, m);
    gsl_vector *S = gsl_vector_alloc(m), *work = gsl_vector_alloc(m);
    if (!A || !V || !S || !work) {
        gsl_matrix_free(A);
        gsl_matrix_free(V);
        gsl_vector_free(S);
        gsl_vector_free(work);
        return SWIM_ERR_NOMEM;
    }
    /* columns in the keys' own units, then scaled to unit length */
    double scale[SWIM_FIT_MAX_FREE];
    for (size_t j = 0; j < m; j++) {
        double slope = swim_fit_slope(p, (int)j, u[j]), norm = 0;
        for (size_t i = 0; i < n; i++) {
            double a = gsl_matrix_get(J, i, j) / slope;
            gsl_matrix_set(A, i, j, a);
            norm += a * a;
        }
        scale[j] = sqrt(norm);
        for (size_t i = 0; i < n && scale[j] > 0; i++)
            gsl_matrix_set(A, i, j, gsl_matrix_get(A, i, j) / scale[j]);
    }
    gsl_linalg_SV_decomp(A, V, S, work);
    double smax = gsl_vector_get(S, 0), smin = gsl_vector_get(S, m - 1);
    r->singular_ratio = smax > 0 ? smin / smax : 0;
    for (size_t i = 0; i < m; i++)
        for (size_t j = 0; j < m; j++) {
            double c = 0;
            for (size_t k = 0; k < m; k++) {
                double s = gsl_vector_get(S, k);
                c += s > 0 ? gsl_matrix_get(V, i, k) * gsl_matrix_get(V, j, k) / (s * s) : INFINITY;
            }
            r->correlation[i][j] = c; /* the scaled covariance, for now */
        }
    for (size_t j = 0; j < m; j++) {
        double var = r->correlation[j][j] * r->chi2_reduced / (scale[j] * scale[j]);
        r->stderr_[j] = scale[j] > 0 && isfinite(var) ? sqrt(var) : NAN;
    }
    for (size_t i = 0; i < m; i++)
        for (size_t j = 0; j < m; j++)
            if (i != j)
                r->correlation[i][j] /= sqrt(r->correlation[i][i] * r->correlation[j][j]);
    for (size_t j = 0; j < m; j++) {
        r->correlation[j][j] = 1.0;
        if (!(scale[j] > 0)) {
            char text[512];
            snprintf(text, sizeof text, "the data do not see %s at all: hold it fixed",
                     p->set->key[j]->key);
            warn(r, text);
        }
    }
    for (size_t c = 0; c < m; c++)
        if (!(gsl_vector_get(S, c) > RANK_RATIO * smax))
            name_unseen(p, V, c, smax > 0 ? gsl_vector_get(S, c) / smax : 0, r);
    gsl_matrix_free(A);
    gsl_matrix_free(V);
    gsl_vector_free(S);
    gsl_vector_free(work);
    return SWIM_OK;
}
