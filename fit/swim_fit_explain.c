/* Which held key would explain a misfit: for each candidate (a robot key
 * the fit held, the servo's rate, the water's current, the tracker's
 * clock) the share of the chi-square that one Gauss-Newton step in it and
 * the free keys together would remove, from one more column of the
 * Jacobian (a score test). The residuals' shape guesses; this measures. */
#include <gsl/gsl_blas.h>
#include <gsl/gsl_multifit.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "swim_fit_problem.h"

#define STEP 1e-3        /* relative for a key, m/s for the current, s for the clock */
#define NAME_SHARE 0.5   /* a candidate that removes at least this much is named */
#define NEAR_BEST 0.1    /* and so is one this close to the best: first order cannot tell them apart */

typedef enum { ROBOT_KEY, MAX_RATE, CURRENT, CLOCK } candidate_kind;

typedef struct {
    const char *name;
    candidate_kind kind;
} candidate;

static const candidate candidates[] = {
    {"lift_coeff", ROBOT_KEY},   {"drag_coeff", ROBOT_KEY}, {"inertia_total", ROBOT_KEY},
    {"inertia_ratio", ROBOT_KEY}, {"max_rate", MAX_RATE},   {"current", CURRENT},
    {"time_offset", CLOCK},
};

/* 1 when the candidate is free already (or means nothing for this fit). */
static int is_free(const swim_fit_problem *p, const candidate *c)
{
    const swim_fit_settings *s = p->set;
    for (int j = 0; j < s->n_free; j++) {
        if (c->kind == CLOCK && !s->key[j] && s->kind[j] == SWIM_FIT_PARAM_TIME)
            return 1;
        if (s->key[j] && c->kind == CURRENT && strncmp(s->key[j]->key, "current_", 8) == 0)
            return 1;
        if (s->key[j] && c->kind != CURRENT && strcmp(s->key[j]->key, c->name) == 0)
            return 1;
    }
    if (c->kind == CURRENT) /* one current for experiments that declare others is no candidate */
        for (int e = 1; e < p->n_exp; e++)
            if (p->exp[e].current_x != p->exp[0].current_x ||
                p->exp[e].current_y != p->exp[0].current_y)
                return 1;
    return 0;
}

/* The residuals with the candidate moved by delta (its own units, times
 * its value for a key) along direction (0: x, 1: y for the current). */
static int moved(swim_fit_problem *p, const double *u, const candidate *c, int dir, double delta,
                 double *res)
{
    swim_fit_problem q = *p;
    swim_robot robot = *p->base;
    swim_fit_settings set = *p->set;
    q.base = &robot;
    q.set = &set;
    if (c->kind == ROBOT_KEY) {
        const swim_key *k = swim_key_find(&swim_robot_keys, c->name);
        double v = swim_key_get(k, &robot);
        char why[200];
        if (swim_key_set(k, &robot, v * (1 + delta), why, sizeof why) != SWIM_OK)
            return 0;
    } else if (c->kind == MAX_RATE) {
        set.extras.max_rate *= 1 + delta;
    } else if (c->kind == CURRENT) {
        double *v = dir ? &set.extras.current_y : &set.extras.current_x;
        double declared = dir ? p->exp[0].current_y : p->exp[0].current_x;
        *v = (isfinite(*v) ? *v : declared) + delta;
    } else {
        set.time_offset += delta;
    }
    int failed = 0;
    swim_fit_residuals(&q, u, res, &failed);
    p->evaluations = q.evaluations; /* q counted on from p's counts */
    p->simulations = q.simulations;
    p->failed = q.failed;
    return !failed;
}

/* The share of ||res||^2 that a least-squares step in A's columns removes. */
static double removed_share(const gsl_matrix *A, const double *res, size_t n)
{
    gsl_vector_const_view r = gsl_vector_const_view_array(res, n);
    gsl_vector *x = gsl_vector_alloc(A->size2);
    gsl_matrix *cov = gsl_matrix_alloc(A->size2, A->size2);
    gsl_multifit_linear_workspace *w = gsl_multifit_linear_alloc(n, A->size2);
    double share = 0, chi2 = 0, all = 0;
    if (x && cov && w && gsl_multifit_linear(A, &r.vector, x, cov, &chi2, w) == GSL_SUCCESS) {
        gsl_blas_ddot(&r.vector, &r.vector, &all);
        share = all > 0 ? 1 - chi2 / all : 0;
    }
    gsl_multifit_linear_free(w);
    gsl_matrix_free(cov);
    gsl_vector_free(x);
    return share;
}

/* One candidate's share: the free keys' columns of J beside its own. */
static double candidate_share(swim_fit_problem *p, const double *u, const gsl_matrix *J,
                              const double *res, const candidate *c, double *plus,
                              double *minus)
{
    size_t n = p->n_res, nf = (size_t)p->set->n_free, dirs = c->kind == CURRENT ? 2 : 1;
    gsl_matrix *A = gsl_matrix_alloc(n, nf + dirs);
    if (!A)
        return 0;
    for (size_t j = 0; j < nf; j++)
        for (size_t i = 0; i < n; i++)
            gsl_matrix_set(A, i, j, gsl_matrix_get(J, i, j));
    int ok = 1;
    for (size_t d = 0; d < dirs && ok; d++) {
        ok = moved(p, u, c, (int)d, STEP, plus) && moved(p, u, c, (int)d, -STEP, minus);
        for (size_t i = 0; ok && i < n; i++)
            gsl_matrix_set(A, i, nf + d, (plus[i] - minus[i]) / (2 * STEP));
    }
    double share = ok ? removed_share(A, res, n) : 0;
    gsl_matrix_free(A);
    return share;
}

void swim_fit_explain_misfit(swim_fit_problem *p, const double *u, const gsl_matrix *J,
                             const double *res, swim_fit_result *r)
{
    if (!r->misfit || r->n_warnings >= SWIM_FIT_MAX_WARNINGS)
        return;
    double *plus = malloc(sizeof(double) * p->n_res), *minus = malloc(sizeof(double) * p->n_res);
    enum { N = sizeof candidates / sizeof *candidates };
    double share[N];
    char list[256] = "";
    double best = 0;
    for (size_t k = 0; k < N; k++) {
        const candidate *c = &candidates[k];
        share[k] = -1;
        if (!plus || !minus || is_free(p, c))
            continue;
        share[k] = candidate_share(p, u, J, res, c, plus, minus);
        size_t used = strlen(list);
        snprintf(list + used, sizeof list - used, "%s%s %.0f %%", used ? ", " : "",
                 c->kind == CURRENT ? "current_x current_y" : c->name, 100 * share[k]);
        best = fmax(best, share[k]);
    }
    free(plus);
    free(minus);
    if (!list[0])
        return;
    char named[96] = "";
    for (size_t k = 0; k < N; k++)
        if (share[k] >= NAME_SHARE && share[k] >= best - NEAR_BEST) {
            size_t used = strlen(named);
            snprintf(named + used, sizeof named - used, "%s%s", used ? " or " : "",
                     candidates[k].kind == CURRENT ? "current_x current_y" : candidates[k].name);
        }
    if (named[0])
        snprintf(r->warning[r->n_warnings++], sizeof r->warning[0],
                 "freeing %s would remove most of the chi-square to first order: the likeliest "
                 "cause of the misfit (each held key's share: %s)",
                 named, list);
    else
        snprintf(r->warning[r->n_warnings++], sizeof r->warning[0],
                 "no held key would remove half of the chi-square to first order (each one's "
                 "share: %s): a model error, an understated sigma or a key no fit frees",
                 list);
}
