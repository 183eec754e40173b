/* swim_fit_run: starts, continuation stages and GSL's trust-region
 * Levenberg-Marquardt; the statistics at the best optimum. */
#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "swim_fit_problem.h"
#include "swim_gsl.h"
#include "swim_rng.h"

void swim_fit_settings_default(swim_fit_settings *s)
{
    memset(s, 0, sizeof *s);
    s->position_sigma = 0.002;
    s->heading_sigma = M_PI / 180;
    s->starts = 4;
    s->stages = 3;
    s->max_iterations = 100;
    /* central differences: truncation ~ h^2, the integrator's noise
     * ~ rtol / h; both near 1e-8 here (docs/calibration.md) */
    s->fd_step = 1e-4;
    s->seed = 1;
    swim_sim_settings_default(&s->sim);
    s->sim.rtol = 1e-10;
    s->sim.atol = 1e-12;
    s->extras = (swim_fit_extras){5.8, 0, NAN, NAN}; /* NAN: each experiment's current */
}

#define F(f) offsetof(swim_fit_settings, f)
static const swim_key fit_keys[] = {
    SWIM_KEY_R("position_sigma", F(position_sigma), 1.0, 0.0, 1.0, 1,
               "m", "the tracker's position noise, m (weights the least squares)"),
    SWIM_KEY_R("heading_sigma_deg", F(heading_sigma), M_PI / 180, 0.0, 90.0, 1,
               "deg", "the tracker's heading noise"),
    SWIM_KEY_I("starts", F(starts), 1, 64, "count", "starts: the given values, then others around them"),
    SWIM_KEY_I("stages", F(stages), 1, 20,
               "count", "continuation: fits on 1/stages, 2/stages, ... of each track"),
    SWIM_KEY_I("max_iterations", F(max_iterations), 1, 100000,
               "count", "Levenberg-Marquardt iterations per stage"),
    SWIM_KEY_L("seed", F(seed), 0, 2147483647, "1", "seed of the other starts"),
    SWIM_KEY_R("fd_step", F(fd_step), 1.0, 1e-8, 0.1, 0,
               "1", "finite-difference step in the logistic coordinate"),
    SWIM_KEY_R("time_offset", F(time_offset), 1.0, -5.0, 5.0, 0,
               "s", "s: the pose stamped t was taken at gait time t + time_offset (a tracker's clock "
               "behind the servo's: > 0); the start value when free"),
};
const swim_key_table swim_fit_keys = SWIM_KEY_TABLE(fit_keys);

swim_status swim_fit_settings_validate(const swim_fit_settings *s, const char **bad_key,
                                       char *why, size_t why_size)
{
    return swim_keys_validate(&swim_fit_keys, s, bad_key, why, why_size);
}

void swim_fit_set_offset(swim_fit_settings *s, int j, int e, double lo, double hi)
{
    s->key[j] = NULL;
    s->kind[j] = SWIM_FIT_PARAM_TIME;
    s->offset_of[j] = e;
    if (e < 0)
        snprintf(s->offset_name[j], sizeof s->offset_name[j], "time_offset");
    else
        snprintf(s->offset_name[j], sizeof s->offset_name[j], "time_offset_%d", e + 1);
    s->lo[j] = lo;
    s->hi[j] = hi;
}

void swim_fit_result_free(swim_fit_result *r)
{
    free(r->exp_rms_position_m);
    free(r->exp_rms_heading_deg);
    free(r->exp_position);
    free(r->exp_heading);
    r->exp_rms_position_m = r->exp_rms_heading_deg = NULL;
    r->exp_position = r->exp_heading = NULL;
}

/* ---- GSL's callbacks --------------------------------------------------- */

typedef struct {
    swim_fit_problem *p;
    swim_fit_progress progress;
    void *user;
    int start, stage;
} solve_ctx;

static int f_cb(const gsl_vector *u, void *params, gsl_vector *f)
{
    solve_ctx *c = params;
    swim_fit_residuals(c->p, u->data, f->data, NULL);
    return GSL_SUCCESS;
}

static int df_cb(const gsl_vector *u, void *params, gsl_matrix *J)
{
    solve_ctx *c = params;
    swim_fit_jacobian(c->p, u->data, J);
    return GSL_SUCCESS;
}

static void iteration_cb(const size_t iter, void *params, const gsl_multifit_nlinear_workspace *w)
{
    solve_ctx *c = params;
    double chi = gsl_blas_dnrm2(gsl_multifit_nlinear_residual(w));
    if (c->progress)
        c->progress(c->user, c->start, c->p->set->starts, c->stage, c->p->set->stages, (int)iter,
                    chi * chi);
}

/* One start: each stage from the last one's optimum. u in, optimum out. */
static int solve_start(solve_ctx *c, gsl_multifit_nlinear_workspace *w, gsl_multifit_nlinear_fdf *fdf,
                       double *u, int *iterations)
{
    const swim_fit_settings *set = c->p->set;
    size_t m = (size_t)set->n_free;
    gsl_vector_view uv = gsl_vector_view_array(u, m);
    int status = GSL_SUCCESS;
    for (int s = 1; s <= set->stages; s++) {
        c->stage = s;
        c->p->limit_fraction = (double)s / set->stages;
        gsl_multifit_nlinear_init(&uv.vector, fdf, w);
        int info;
        status = gsl_multifit_nlinear_driver((size_t)set->max_iterations, 1e-9, 1e-10, 0.0,
                                             iteration_cb, c, &info, w);
        memcpy(u, gsl_multifit_nlinear_position(w)->data, m * sizeof *u);
        *iterations += (int)gsl_multifit_nlinear_niter(w);
    }
    return status;
}

static double chi2_at(swim_fit_problem *p, const double *u, double *res, int *failed)
{
    p->limit_fraction = 1.0;
    swim_fit_residuals(p, u, res, failed);
    double s = 0;
    for (size_t i = 0; i < p->n_res; i++)
        s += res[i] * res[i];
    return s;
}

/* ---- checks before the work -------------------------------------------- */

static swim_status check_start(const swim_fit_problem *p, const swim_robot *robot, double *u,
                               long *n_obs, char *msg, size_t size)
{
    const swim_fit_settings *set = p->set;
    for (int j = 0; j < set->n_free; j++) {
        double v = swim_fit_start_value(set, robot, j);
        if (!set->key[j] && set->offset_of[j] >= p->n_exp) {
            snprintf(msg, size, "%s: there are %d experiments", swim_fit_name(set, j), p->n_exp);
            return SWIM_ERR_INVALID;
        }
        if (!(v > set->lo[j] && v < set->hi[j])) {
            snprintf(msg, size, "the start value %g of %s is not inside its bound (%g, %g)", v,
                     swim_fit_name(set, j), set->lo[j], set->hi[j]);
            return SWIM_ERR_INVALID;
        }
        u[j] = swim_fit_coordinate(p, j, v);
    }
    *n_obs = 0;
    for (int e = 0; e < p->n_exp; e++)
        for (long k = 0; k < p->exp[e].track.n; k++) {
            const swim_track_point *pt = &p->exp[e].track.point[k];
            *n_obs += pt->has_x + pt->has_y + pt->has_theta;
        }
    if (*n_obs <= set->n_free) {
        snprintf(msg, size, "%ld measured values for %d free keys: the fit needs more values than keys",
                 *n_obs, set->n_free);
        return SWIM_ERR_INVALID;
    }
    return SWIM_OK;
}

/* A tracker resolves a micrometre and a thousandth of a degree at best:
 * weights beyond that overflow the chi-square or make its every step
 * noise. The fit cannot be done with them. */
#define MIN_POSITION_SIGMA 1e-6
#define MIN_HEADING_SIGMA (1e-3 * M_PI / 180)

swim_status swim_fit_check_sigmas(const swim_fit_settings *set, char *msg, size_t size)
{
    if (set->position_sigma < MIN_POSITION_SIGMA) {
        snprintf(msg, size, "the fit cannot be done: position_sigma %g m is below what a tracker "
                            "resolves (%g m)", set->position_sigma, MIN_POSITION_SIGMA);
        return SWIM_ERR_NONFINITE;
    }
    if (set->heading_sigma < MIN_HEADING_SIGMA) {
        snprintf(msg, size, "the fit cannot be done: heading_sigma_deg %g is below what a tracker "
                            "resolves (%g deg)", set->heading_sigma * 180 / M_PI,
                 MIN_HEADING_SIGMA * 180 / M_PI);
        return SWIM_ERR_NONFINITE;
    }
    return SWIM_OK;
}

/* ---- the run ----------------------------------------------------------- */

typedef struct {
    gsl_multifit_nlinear_workspace *w;
    gsl_matrix *J;
    double *res;
} buffers;

static void free_buffers(buffers *b)
{
    if (b->w)
        gsl_multifit_nlinear_free(b->w);
    gsl_matrix_free(b->J);
    free(b->res);
}

static swim_status alloc_buffers(buffers *b, size_t n, size_t m)
{
    memset(b, 0, sizeof *b);
    gsl_multifit_nlinear_parameters fp = gsl_multifit_nlinear_default_parameters();
    fp.trs = gsl_multifit_nlinear_trs_lm;
    fp.scale = gsl_multifit_nlinear_scale_more;
    b->w = gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &fp, n, m);
    b->J = gsl_matrix_alloc(n, m);
    b->res = malloc(sizeof(double) * n);
    if (!b->w || !b->J || !b->res) {
        free_buffers(b);
        return SWIM_ERR_NOMEM;
    }
    return SWIM_OK;
}

/* Tries every start; the best optimum in best and its residuals (the
 * driver's at its last, whole-track stage) in b->res; its chi-square
 * returned. */
static double best_of_starts(solve_ctx *c, buffers *b, const double *u0, double *best,
                             swim_fit_result *res, int *status)
{
    const swim_fit_settings *set = c->p->set;
    size_t m = (size_t)set->n_free, n = c->p->n_res;
    gsl_multifit_nlinear_fdf fdf = {f_cb, df_cb, NULL, n, m, c, 0, 0, 0};
    swim_rng rng;
    swim_rng_seed(&rng, set->seed);
    double best_chi2 = INFINITY;
    for (int s = 0; s < set->starts; s++) {
        double u[SWIM_FIT_MAX_FREE];
        /* the given start, then within a logistic unit of it: about a
         * factor e for a value small against its bound */
        for (size_t j = 0; j < m; j++)
            u[j] = u0[j] + (s ? 2 * swim_rng_uniform(&rng) - 1 : 0);
        c->start = s + 1;
        int st = solve_start(c, b->w, &fdf, u, &res->iterations);
        const gsl_vector *f = gsl_multifit_nlinear_residual(b->w);
        double chi = gsl_blas_dnrm2(f), chi2 = chi * chi;
        /* a start that met the tolerances wins a tie (within what the
         * integrator resolves) against one that ran out of iterations */
        double tie = 1e-6 * (1 + best_chi2);
        int better = st == GSL_SUCCESS && *status != GSL_SUCCESS ? chi2 < best_chi2 + tie
                     : st != GSL_SUCCESS && *status == GSL_SUCCESS ? chi2 < best_chi2 - tie
                                                                   : chi2 < best_chi2;
        /* a point the model could not swim has residuals of 1e6 each */
        if (isfinite(chi2) && chi2 < (double)n * SWIM_FIT_FAILED_RESIDUAL && better) {
            best_chi2 = chi2;
            memcpy(best, u, m * sizeof *u);
            memcpy(b->res, f->data, n * sizeof *b->res);
            res->best_start = s + 1;
            *status = st;
        }
    }
    return best_chi2;
}

static swim_status fit_run(const swim_robot *robot, double amplitude, const swim_fit_settings *set,
                           const swim_fit_experiment *exp, int n_exp, swim_fit_progress progress,
                           void *user, swim_fit_result *res, char *msg, size_t msg_size)
{
    memset(res, 0, sizeof *res);
    swim_fit_problem p;
    swim_status st = swim_fit_problem_init(&p, robot, amplitude, set, exp, n_exp);
    if (st != SWIM_OK)
        return st;
    double u0[SWIM_FIT_MAX_FREE], u[SWIM_FIT_MAX_FREE];
    buffers b = {0};
    res->exp_rms_position_m = calloc((size_t)n_exp, sizeof(double));
    res->exp_rms_heading_deg = calloc((size_t)n_exp, sizeof(double));
    res->exp_position = calloc((size_t)n_exp, sizeof *res->exp_position);
    res->exp_heading = calloc((size_t)n_exp, sizeof *res->exp_heading);
    if (!res->exp_rms_position_m || !res->exp_rms_heading_deg || !res->exp_position ||
        !res->exp_heading)
        st = SWIM_ERR_NOMEM;
    if (st == SWIM_OK)
        st = swim_fit_check_sigmas(set, msg, msg_size);
    if (st == SWIM_OK)
        st = check_start(&p, robot, u0, &res->n_obs, msg, msg_size);
    if (st == SWIM_OK)
        st = alloc_buffers(&b, p.n_res, (size_t)set->n_free);
    int failed = 0;
    if (st == SWIM_OK) {
        double chi2 = chi2_at(&p, u0, b.res, &failed);
        if (failed) {
            snprintf(msg, msg_size, "the model cannot swim every experiment with the start robot");
            st = SWIM_ERR_INVALID;
        } else if (!isfinite(chi2)) {
            snprintf(msg, msg_size,
                     "the fit did not happen: the chi-square of the start robot is not finite "
                     "(position_sigma %g m, heading_sigma_deg %g: are they what the tracker "
                     "resolves, and the positions in m?)",
                     set->position_sigma, set->heading_sigma * 180 / M_PI);
            st = SWIM_ERR_NONFINITE;
        }
    }
    if (st == SWIM_OK) {
        solve_ctx c = {&p, progress, user, 0, 0};
        int status = GSL_FAILURE;
        best_of_starts(&c, &b, u0, u, res, &status);
        if (!res->best_start) {
            snprintf(msg, msg_size,
                     "the fit did not happen: no start gave a finite chi-square; are the sigmas "
                     "what the tracker resolves, and the positions in m?");
            st = SWIM_ERR_NONFINITE;
        }
        res->converged = status == GSL_SUCCESS;
    }
    if (st == SWIM_OK) {
        p.limit_fraction = 1.0;
        swim_fit_jacobian(&p, u, b.J);
        swim_fit_robot_at(&p, u, &res->robot);
        for (int j = 0; j < set->n_free; j++) {
            res->value[j] = swim_fit_value(&p, j, u[j]);
            res->initial[j] = swim_fit_value(&p, j, u0[j]);
        }
        st = swim_fit_statistics(&p, u, b.J, b.res, res);
        if (st == SWIM_OK)
            swim_fit_explain_misfit(&p, u, b.J, b.res, res);
        if (!res->converged && res->n_warnings < SWIM_FIT_MAX_WARNINGS)
            snprintf(res->warning[res->n_warnings++], sizeof res->warning[0],
                     "the best start stopped at max_iterations = %d without meeting the tolerances",
                     set->max_iterations);
    }
    res->evaluations = p.evaluations;
    res->simulations = p.simulations;
    res->failed_simulations = p.failed;
    free_buffers(&b);
    swim_fit_problem_free(&p);
    return st;
}

/* The whole fit (its threads included) runs with GSL's handler off. */
swim_status swim_fit_run(const swim_robot *robot, double amplitude, const swim_fit_settings *set,
                         const swim_fit_experiment *exp, int n_exp,
                         swim_fit_progress progress, void *user, swim_fit_result *res,
                         char *msg, size_t msg_size)
{
    swim_gsl_enter();
    swim_status st = fit_run(robot, amplitude, set, exp, n_exp, progress, user, res, msg,
                             msg_size);
    swim_gsl_leave();
    return st;
}
