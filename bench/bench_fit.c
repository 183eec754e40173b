/* swim fit, measured: the worked example's three experiments (a straight,
 * a turn, a sequence of gaits; 10-12 cycles at 30 Hz, 2 mm and 1 deg of
 * noise) made by the full model with a robot the fit is not told.
 *  1. the finite-difference step: the Jacobian at several steps, central
 *     and forward, against the central one at 1e-4;
 *  2. the solver: GSL's trust-region Levenberg-Marquardt against NLopt's
 *     LD_LBFGS and LD_SLSQP on the same chi-square with the gradient
 *     2 J^T r, from the same start;
 *  3. the standard errors' coverage over 20 seeds: how often the truth lies
 *     within 1 and 2 standard errors (about 68 % and 95 % if they are
 *     honest), the worst error against 3 %, the time of each fit, and how
 *     many of these matched fits warn (none should);
 *  4. the checks over 10 seeds: a tracker's clock 0.05 s behind, fitted
 *     without and with time_offset; the sigma stated 5 x too small; the
 *     truth outside lift's bound. */
#include <math.h>
#include <nlopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "swim_fit.h"
#include "swim_fit_problem.h"
#include "swim_rng.h"

#define DEG (M_PI / 180)
#define A45 (45 * DEG)
#define N_EXP 3
#define N_FREE 4
static const char *const keys[N_FREE] = {"lift_coeff", "drag_coeff", "inertia_total",
                                         "inertia_ratio"};
static const double truth_value[N_FREE] = {1.45, 0.85, 4.6e-3, 0.70};

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

typedef struct {
    swim_robot start, truth;
    swim_fit_settings set;
    swim_fit_experiment exp[N_EXP];
} bench_case;

/* The tracks of a robot whose tracker's clock runs clock_behind s behind
 * the servo's (the pose stamped t is the robot at t + clock_behind). */
static void make_clock(bench_case *c, unsigned long seed, double clock_behind);

static void make(bench_case *c, unsigned long seed)
{
    make_clock(c, seed, 0);
}

static void make_clock(bench_case *c, unsigned long seed, double clock_behind)
{
    memset(c, 0, sizeof *c);
    swim_robot_preset("paper", &c->start);
    c->truth = c->start;
    swim_fit_settings_default(&c->set);
    c->set.n_free = N_FREE;
    for (int j = 0; j < N_FREE; j++) {
        c->set.key[j] = swim_key_find(&swim_robot_keys, keys[j]);
        c->set.lo[j] = c->set.key[j]->min;
        c->set.hi[j] = c->set.key[j]->max;
        *(double *)((char *)&c->truth + c->set.key[j]->offset) = truth_value[j];
    }
    swim_gait_add(&c->exp[0].gait, 5, 5, 12);
    swim_gait_add(&c->exp[1].gait, 4, 7, 10);
    c->exp[1].start = (swim_pose){0.2, -0.1, 30 * DEG};
    swim_gait_add(&c->exp[2].gait, 5, 5, 4);
    swim_gait_add(&c->exp[2].gait, 4, 7, 4);
    swim_gait_add(&c->exp[2].gait, 7, 4.5, 4);
    c->exp[2].current_x = 0.01;
    swim_rng rng;
    swim_rng_seed(&rng, seed);
    for (int e = 0; e < N_EXP; e++) {
        swim_fit_experiment *x = &c->exp[e];
        x->gait.amplitude = A45;
        long n = (long)floor((swim_gait_duration(&x->gait) - clock_behind) * 30) + 1;
        x->track.point = calloc((size_t)n, sizeof *x->track.point);
        swim_sample *s = malloc(sizeof *s * (size_t)n);
        if (!x->track.point || !s)
            exit(1);
        x->track.n = n;
        for (long k = 0; k < n; k++)
            x->track.point[k].t = k / 30.0 + clock_behind;
        if (swim_fit_predict(&c->truth, A45, &c->set.sim, x, 0, s) != SWIM_OK)
            exit(1);
        for (long k = 0; k < n; k++) {
            swim_track_point *p = &x->track.point[k];
            p->t -= clock_behind;
            p->x = s[k].x + 0.002 * swim_rng_gaussian(&rng);
            p->y = s[k].y + 0.002 * swim_rng_gaussian(&rng);
            p->theta = s[k].theta + DEG * swim_rng_gaussian(&rng);
            p->has_x = p->has_y = p->has_theta = 1;
        }
        free(s);
    }
}

static void release(bench_case *c)
{
    for (int e = 0; e < N_EXP; e++)
        swim_track_free(&c->exp[e].track);
}

static void start_point(const swim_fit_problem *p, const bench_case *c, double *u)
{
    for (int j = 0; j < N_FREE; j++)
        u[j] = swim_fit_coordinate(p, j, swim_key_get(c->set.key[j], &c->start));
}

/* 1. the Jacobian's step */
static void steps(bench_case *c)
{
    swim_fit_problem p;
    if (swim_fit_problem_init(&p, &c->start, A45, &c->set, c->exp, N_EXP) != SWIM_OK)
        exit(1);
    size_t n = p.n_res;
    double u[N_FREE];
    start_point(&p, c, u);
    gsl_matrix *ref = gsl_matrix_alloc(n, N_FREE), *J = gsl_matrix_alloc(n, N_FREE);
    double *r0 = malloc(sizeof(double) * n), *r1 = malloc(sizeof(double) * n);
    c->set.fd_step = 1e-4;
    swim_fit_jacobian(&p, u, ref);
    swim_fit_residuals(&p, u, r0, NULL);
    puts("| step h (logistic coordinate) | central: relative difference from h = 1e-4 | forward: likewise |");
    puts("|---|---|---|");
    const double hs[] = {1e-2, 1e-3, 3e-4, 1e-5, 1e-6, 1e-7};
    for (size_t s = 0; s < sizeof hs / sizeof hs[0]; s++) {
        c->set.fd_step = hs[s];
        swim_fit_jacobian(&p, u, J);
        double num = 0, den = 0, fnum = 0;
        for (int j = 0; j < N_FREE; j++) {
            double v[N_FREE];
            memcpy(v, u, sizeof v);
            v[j] += hs[s];
            swim_fit_residuals(&p, v, r1, NULL);
            for (size_t i = 0; i < n; i++) {
                double a = gsl_matrix_get(J, i, (size_t)j), b = gsl_matrix_get(ref, i, (size_t)j);
                double fwd = (r1[i] - r0[i]) / hs[s];
                num += (a - b) * (a - b);
                fnum += (fwd - b) * (fwd - b);
                den += b * b;
            }
        }
        printf("| %.0e | %.2e | %.2e |\n", hs[s], sqrt(num / den), sqrt(fnum / den));
    }
    c->set.fd_step = 1e-4;
    gsl_matrix_free(ref);
    gsl_matrix_free(J);
    free(r0);
    free(r1);
    swim_fit_problem_free(&p);
}

/* 2. the solver */
typedef struct {
    swim_fit_problem *p;
    double *res;
    gsl_matrix *J;
    long evals;
} nlopt_ctx;

static double chi2_grad(unsigned m, const double *u, double *g, void *data)
{
    nlopt_ctx *c = data;
    c->evals++;
    swim_fit_residuals(c->p, u, c->res, NULL);
    double chi2 = 0;
    for (size_t i = 0; i < c->p->n_res; i++)
        chi2 += c->res[i] * c->res[i];
    if (g) {
        swim_fit_jacobian(c->p, u, c->J);
        for (unsigned j = 0; j < m; j++) {
            g[j] = 0;
            for (size_t i = 0; i < c->p->n_res; i++)
                g[j] += 2 * gsl_matrix_get(c->J, i, j) * c->res[i];
        }
    }
    return chi2;
}

static void solvers(bench_case *c)
{
    puts("| solver | chi-square reached | model runs | time (s) |");
    puts("|---|---|---|---|");
    swim_fit_result r;
    char msg[300];
    swim_fit_settings one = c->set;
    one.starts = 1;
    one.stages = 1;
    double t0 = now();
    if (swim_fit_run(&c->start, A45, &one, c->exp, N_EXP, NULL, NULL, &r, msg, sizeof msg) !=
        SWIM_OK)
        exit(1);
    printf("| GSL trust-region LM (one start, no continuation) | %.6g | %ld | %.2f |\n", r.chi2,
           r.simulations, now() - t0);
    swim_fit_result_free(&r);
    t0 = now();
    if (swim_fit_run(&c->start, A45, &c->set, c->exp, N_EXP, NULL, NULL, &r, msg, sizeof msg) !=
        SWIM_OK)
        exit(1);
    printf("| GSL trust-region LM (the default: %d starts, %d stages) | %.6g | %ld | %.2f |\n",
           c->set.starts, c->set.stages, r.chi2, r.simulations, now() - t0);
    swim_fit_result_free(&r);
    const nlopt_algorithm algs[] = {NLOPT_LD_LBFGS, NLOPT_LD_SLSQP};
    for (int a = 0; a < 2; a++) {
        swim_fit_problem p;
        if (swim_fit_problem_init(&p, &c->start, A45, &c->set, c->exp, N_EXP) != SWIM_OK)
            exit(1);
        nlopt_ctx ctx = {&p, malloc(sizeof(double) * p.n_res), gsl_matrix_alloc(p.n_res, N_FREE), 0};
        double u[N_FREE], best = 0;
        start_point(&p, c, u);
        nlopt_opt o = nlopt_create(algs[a], N_FREE);
        nlopt_set_min_objective(o, chi2_grad, &ctx);
        nlopt_set_ftol_rel(o, 1e-12);
        nlopt_set_maxeval(o, 2000);
        t0 = now();
        nlopt_result res = nlopt_optimize(o, u, &best);
        printf("| NLopt %s (%s) | %.6g | %ld | %.2f |\n", nlopt_algorithm_name(algs[a]),
               nlopt_result_to_string(res), best, p.simulations, now() - t0);
        nlopt_destroy(o);
        free(ctx.res);
        gsl_matrix_free(ctx.J);
        swim_fit_problem_free(&p);
    }
}

/* 3. coverage */
static void coverage(void)
{
    enum { SEEDS = 20 };
    int in1[N_FREE] = {0}, in2[N_FREE] = {0};
    double worst[N_FREE] = {0}, t_max = 0, t_sum = 0;
    int warned = 0;
    for (unsigned long seed = 1; seed <= SEEDS; seed++) {
        bench_case c;
        make(&c, 1000 + seed);
        swim_fit_result r;
        char msg[300];
        double t0 = now();
        if (swim_fit_run(&c.start, A45, &c.set, c.exp, N_EXP, NULL, NULL, &r, msg, sizeof msg) !=
            SWIM_OK)
            exit(1);
        double t = now() - t0;
        t_sum += t;
        t_max = t > t_max ? t : t_max;
        for (int j = 0; j < N_FREE; j++) {
            double d = fabs(r.value[j] - truth_value[j]);
            in1[j] += d < r.stderr_[j];
            in2[j] += d < 2 * r.stderr_[j];
            if (d / truth_value[j] > worst[j])
                worst[j] = d / truth_value[j];
        }
        warned += r.n_warnings > 0;
        swim_fit_result_free(&r);
        release(&c);
    }
    puts("| key | truth | within 1 stderr | within 2 stderr | worst error |");
    puts("|---|---|---|---|---|");
    int all1 = 0, all2 = 0;
    for (int j = 0; j < N_FREE; j++) {
        printf("| %s | %g | %d/%d | %d/%d | %.2f %% |\n", keys[j], truth_value[j], in1[j], SEEDS,
               in2[j], SEEDS, 100 * worst[j]);
        all1 += in1[j];
        all2 += in2[j];
    }
    printf("\nAll keys: %.0f %% within 1 standard error, %.0f %% within 2 (honest errors: 68 %%, "
           "95 %%). Each fit of the three experiments: %.2f s on average, %.2f s at most.\n",
           100.0 * all1 / (N_FREE * SEEDS), 100.0 * all2 / (N_FREE * SEEDS), t_sum / SEEDS, t_max);
    printf("Fits that warned: %d of %d (the chi-square test alone should, about once in a "
           "thousand).\n", warned, SEEDS);
}

static int has_warning(const swim_fit_result *r, const char *text)
{
    for (int i = 0; i < r->n_warnings; i++)
        if (strstr(r->warning[i], text))
            return 1;
    return 0;
}

/* 4. the checks: each case over SEEDS seeds, the worst lift error and how
 * many fits gave the warning the case needs, and any other */
static void checks(void)
{
    enum { SEEDS = 10 };
    static const struct {
        const char *what, *needs, *also; /* the warning it needs, and one that is true too */
        double clock, sigma_scale, lift_hi;
        int free_offset;
    } cases[] = {
        {"clock 0.05 s behind, time_offset fixed at 0", "does not explain", "correlated in time",
         0.05, 1, 0, 0},
        {"clock 0.05 s behind, time_offset free", NULL, NULL, 0.05, 1, 0, 1},
        {"sigma stated 5 x too small", "residuals are white", NULL, 0, 0.2, 0, 0},
        {"truth outside lift's bound (0, 1.3)", "ended at its bound", "does not explain", 0, 1,
         1.3, 0},
    };
    puts("| case | worst lift error | worst offset error | fits with the warning it needs | "
         "fits with a false warning |");
    puts("|---|---|---|---|---|");
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        double worst = 0, worst_offset = 0;
        int needed = 0, other = 0;
        for (unsigned long seed = 1; seed <= SEEDS; seed++) {
            bench_case c;
            make_clock(&c, 2000 + seed, cases[k].clock);
            c.set.position_sigma *= cases[k].sigma_scale;
            c.set.heading_sigma *= cases[k].sigma_scale;
            if (cases[k].lift_hi > 0)
                c.set.hi[0] = cases[k].lift_hi;
            if (cases[k].free_offset)
                swim_fit_set_offset(&c.set, c.set.n_free++, -1, -0.5, 0.5);
            swim_fit_result r;
            char msg[300];
            if (swim_fit_run(&c.start, A45, &c.set, c.exp, N_EXP, NULL, NULL, &r, msg,
                             sizeof msg) != SWIM_OK)
                exit(1);
            double e = fabs(r.value[0] / truth_value[0] - 1);
            worst = e > worst ? e : worst;
            if (cases[k].free_offset) {
                double eo = fabs(r.value[N_FREE] - cases[k].clock);
                worst_offset = eo > worst_offset ? eo : worst_offset;
            }
            int need = cases[k].needs && has_warning(&r, cases[k].needs);
            needed += need;
            other += r.n_warnings > need + (cases[k].also && has_warning(&r, cases[k].also));
            swim_fit_result_free(&r);
            release(&c);
        }
        char offset[40] = "-";
        if (cases[k].free_offset)
            snprintf(offset, sizeof offset, "%.1f ms", 1000 * worst_offset);
        printf("| %s | %.1f %% | %s | %s%d/%d | %d/%d |\n", cases[k].what, 100 * worst, offset,
               cases[k].needs ? "" : "(none needed) ", cases[k].needs ? needed : 0, SEEDS, other,
               SEEDS);
    }
    puts("\n(A clock offset's residuals are correlated in time, and the truth outside a bound "
         "misfits: those warnings are true ones.)");
}

int main(void)
{
    bench_case c;
    make(&c, 1);
    puts("### The Jacobian's finite-difference step\n");
    steps(&c);
    puts("\n### The solver\n");
    solvers(&c);
    release(&c);
    puts("\n### Standard errors over 20 seeds\n");
    coverage();
    puts("\n### The checks: a clock offset, an understated sigma, a bound\n");
    checks();
    return 0;
}
