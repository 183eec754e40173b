/* The fit: samples at a track's instants, exact recovery without noise,
 * recovery within its standard errors with noise, the Jacobian against
 * the residuals, the rank check, refusals, and the checks of a fit one can
 * trust: a key held at its bound, a misfit named, a clock offset found, a
 * suggested experiment's errors foretold, a track's speed. */
#include <stdlib.h>
#include <string.h>

#include "support.h"
#include "swim_fit.h"
#include "swim_fit_problem.h"
#include "swim_rng.h"

#define A45 (45 * DEG)

typedef struct {
    swim_robot start, truth;
    swim_fit_settings set;
    swim_fit_experiment exp[2];
} case_t;

static void free_keys(swim_fit_settings *set, const char *const *keys, int n)
{
    set->n_free = n;
    for (int j = 0; j < n; j++) {
        set->key[j] = swim_key_find(&swim_robot_keys, keys[j]);
        assert_non_null(set->key[j]);
        set->lo[j] = set->key[j]->min;
        set->hi[j] = set->key[j]->max;
    }
}

/* A track of the truth at rate Hz with noise (sigma 0: exact). */
static void track(swim_fit_experiment *e, const swim_robot *truth, const swim_fit_settings *set,
                  double rate, double pos_sigma, double head_sigma, int theta, swim_rng *rng)
{
    double T = swim_gait_duration(&e->gait);
    long n = (long)floor(T * rate) + 1;
    e->track.point = calloc((size_t)n, sizeof *e->track.point);
    assert_non_null(e->track.point);
    e->track.n = n;
    for (long k = 0; k < n; k++)
        e->track.point[k].t = k / rate;
    swim_sample *s = malloc(sizeof *s * (size_t)n);
    assert_non_null(s);
    assert_int_equal(swim_fit_predict(truth, A45, &set->sim, e, 0, s), SWIM_OK);
    for (long k = 0; k < n; k++) {
        swim_track_point *p = &e->track.point[k];
        p->x = s[k].x + pos_sigma * swim_rng_gaussian(rng);
        p->y = s[k].y + pos_sigma * swim_rng_gaussian(rng);
        p->theta = s[k].theta + head_sigma * swim_rng_gaussian(rng);
        p->has_x = p->has_y = 1;
        p->has_theta = (unsigned char)theta;
    }
    free(s);
}

/* A straight and a turn of `cycles` each, tracked at 15 Hz. */
static void make_case(case_t *c, int cycles, double pos_sigma, double head_sigma, int theta,
                      unsigned seed)
{
    memset(c, 0, sizeof *c);
    swim_robot_preset("paper", &c->start);
    c->truth = c->start;
    c->truth.lift_coeff = 1.45;
    c->truth.drag_coeff = 0.85;
    c->truth.inertia_total = 4.6e-3;
    c->truth.inertia_ratio = 0.70;
    swim_fit_settings_default(&c->set);
    c->set.position_sigma = pos_sigma > 0 ? pos_sigma : 0.002;
    c->set.heading_sigma = head_sigma > 0 ? head_sigma : DEG;
    c->set.starts = 2;
    c->set.stages = 2;
    swim_gait_add(&c->exp[0].gait, 5, 5, cycles);
    swim_gait_add(&c->exp[1].gait, 4, 7, cycles);
    c->exp[1].start = (swim_pose){0.1, 0.2, 0.5};
    c->exp[1].current_x = 0.01;
    swim_rng rng;
    swim_rng_seed(&rng, seed);
    for (int e = 0; e < 2; e++) {
        c->exp[e].gait.amplitude = A45;
        c->exp[e].name = e ? "turn" : "straight";
        track(&c->exp[e], &c->truth, &c->set, 15, pos_sigma, head_sigma, theta, &rng);
    }
}

static void free_case(case_t *c)
{
    for (int e = 0; e < 2; e++)
        swim_track_free(&c->exp[e].track);
}

static double truth_of(const case_t *c, int j)
{
    return swim_key_get(c->set.key[j], &c->truth);
}

typedef struct {
    swim_sample *out;
    int n, cap;
} sample_sink;

static void keep_sample(void *user, const swim_sample *s)
{
    sample_sink *k = user;
    if (k->n < k->cap)
        k->out[k->n++] = *s;
}

/* Samples at given instants are the grid's samples at the same instants,
 * bit for bit (the same dense output, the same steps); an instant at the
 * very end of the gait is its last sample. */
static void samples_at_instants_are_the_grids(void **state)
{
    (void)state;
    swim_robot r;
    swim_sim_settings s;
    test_setup_paper(&r, &s, 1e-10);
    s.sample_dt = 0.05;
    enum { N = 40, CAP = 200 };
    static swim_sample grid[CAP], at[CAP];
    double t[N];
    for (int k = 0; k < N; k++)
        t[k] = (double)(3 * k) * 0.05; /* every third grid instant */
    swim_gait g = {0};
    g.amplitude = A45;
    swim_gait_add(&g, 4, 7, 5); /* 6.17 s */
    sample_sink sinks[2] = {{grid, 0, CAP}, {at, 0, CAP}};
    for (int pass = 0; pass < 2; pass++) {
        swim_sim sim;
        assert_int_equal(swim_sim_init(&sim, &r, A45, &s, (swim_pose){0, 0, 0}), SWIM_OK);
        if (pass)
            swim_sim_sample_at(&sim, t, N);
        swim_observer obs = {keep_sample, NULL, &sinks[pass], NULL};
        assert_int_equal(swim_sim_gait(&sim, &g, &obs), SWIM_OK);
        swim_sim_free(&sim);
    }
    assert_int_equal(sinks[1].n, N + 1); /* and the final sample */
    for (int k = 0; k < N; k++) {
        const swim_sample *a = &at[k], *b = &grid[3 * k];
        assert_true(a->t == b->t && a->x == b->x && a->y == b->y && a->theta == b->theta &&
                    a->phi == b->phi && a->vx == b->vx);
    }
    /* the end of the gait */
    swim_fit_experiment e = {0};
    e.gait = g;
    swim_track_point pts[2] = {{.t = 1.0, .has_x = 1}, {.t = swim_gait_duration(&g), .has_x = 1}};
    e.track = (swim_track){pts, 2, 0};
    swim_sample out[2];
    assert_int_equal(swim_fit_predict(&r, A45, &s, &e, 0, out), SWIM_OK);
    assert_near(out[1].t, swim_gait_duration(&g), 1e-12);
    assert_near(out[1].x, grid[sinks[0].n - 1].x, 1e-15);
    pts[1].t += 1e-3; /* past the end: not every instant is swum */
    assert_int_equal(swim_fit_predict(&r, A45, &s, &e, 0, out), SWIM_ERR_INVALID);
}

static const char *const four[] = {"lift_coeff", "drag_coeff", "inertia_total", "inertia_ratio"};

/* Without noise the fit finds the robot that made the tracks. */
static void exact_tracks_give_the_robot_back(void **state)
{
    (void)state;
    case_t c;
    make_case(&c, 5, 0, 0, 1, 1);
    free_keys(&c.set, four, 4);
    swim_fit_result r;
    char msg[300];
    assert_int_equal(swim_fit_run(&c.start, A45, &c.set, c.exp, 2, NULL, NULL, &r, msg, sizeof msg),
                     SWIM_OK);
    assert_true(r.converged);
    for (int j = 0; j < 4; j++)
        assert_near(r.value[j] / truth_of(&c, j), 1.0, 1e-5);
    assert_true(r.rms_position_m < 1e-6);
    assert_int_equal(r.n_warnings, 0);
    assert_int_equal(r.failed_simulations, 0);
    assert_int_equal(r.n_obs, 3 * (c.exp[0].track.n + c.exp[1].track.n));
    swim_fit_result_free(&r);
    free_case(&c);
}

/* With the tracker's noise: within 3 % and 3 standard errors, and the
 * reduced chi-square near 1 (the weights are the noise). */
static void noisy_tracks_are_fitted_within_their_errors(void **state)
{
    (void)state;
    case_t c;
    make_case(&c, 8, 0.002, DEG, 1, 7);
    free_keys(&c.set, four, 4);
    swim_fit_result r;
    char msg[300];
    assert_int_equal(swim_fit_run(&c.start, A45, &c.set, c.exp, 2, NULL, NULL, &r, msg, sizeof msg),
                     SWIM_OK);
    for (int j = 0; j < 4; j++) {
        double truth = truth_of(&c, j);
        assert_true(fabs(r.value[j] / truth - 1) < 0.03);
        assert_true(isfinite(r.stderr_[j]) && r.stderr_[j] > 0);
        assert_true(fabs(r.value[j] - truth) < 3 * r.stderr_[j]);
    }
    assert_near(r.chi2_reduced, 1.0, 0.15);
    assert_near(r.rms_position_m, 0.002 * sqrt(2), 0.0004);
    assert_near(r.rms_heading_deg, 1.0, 0.15);
    for (int i = 0; i < 4; i++)
        assert_near(r.correlation[i][i], 1.0, 1e-12);
    assert_near(r.correlation[0][1], r.correlation[1][0], 1e-12);
    swim_fit_result_free(&r);
    free_case(&c);
}

/* Weights that misstate the noise by a factor scale the chi-square, not
 * the estimates or their standard errors (the covariance is scaled by the
 * reduced chi-square). */
static void the_weights_scale_does_not_change_the_errors(void **state)
{
    (void)state;
    case_t c;
    make_case(&c, 4, 0.002, DEG, 1, 17);
    const char *two[] = {"lift_coeff", "drag_coeff"};
    free_keys(&c.set, two, 2);
    c.start = c.truth;
    c.start.lift_coeff = 1.3;
    swim_fit_result a, b;
    char msg[300];
    assert_int_equal(swim_fit_run(&c.start, A45, &c.set, c.exp, 2, NULL, NULL, &a, msg, sizeof msg),
                     SWIM_OK);
    c.set.position_sigma *= 3;
    c.set.heading_sigma *= 3;
    assert_int_equal(swim_fit_run(&c.start, A45, &c.set, c.exp, 2, NULL, NULL, &b, msg, sizeof msg),
                     SWIM_OK);
    assert_near(b.chi2_reduced * 9, a.chi2_reduced, 1e-6 * a.chi2_reduced);
    for (int j = 0; j < 2; j++) {
        assert_near(a.value[j], b.value[j], 1e-7 * a.value[j]);
        assert_near(a.stderr_[j], b.stderr_[j], 1e-4 * a.stderr_[j]);
    }
    swim_fit_result_free(&a);
    swim_fit_result_free(&b);
    free_case(&c);
}

/* Missing cells count as nothing: whatever a missing theta cell holds,
 * the fit is the same. */
static void missing_cells_are_left_out(void **state)
{
    (void)state;
    case_t a, b;
    make_case(&a, 4, 0.002, DEG, 0, 3);
    make_case(&b, 4, 0.002, DEG, 0, 3);
    for (int e = 0; e < 2; e++)
        for (long k = 0; k < b.exp[e].track.n; k++)
            a.exp[e].track.point[k].theta = 100.0 + (double)k; /* nonsense, but missing */
    const char *two[] = {"lift_coeff", "drag_coeff"};
    free_keys(&a.set, two, 2);
    free_keys(&b.set, two, 2);
    a.start = b.start = a.truth; /* only these two to find */
    a.start.lift_coeff = b.start.lift_coeff = 1.2;
    swim_fit_result ra, rb;
    char msg[300];
    assert_int_equal(swim_fit_run(&a.start, A45, &a.set, a.exp, 2, NULL, NULL, &ra, msg, sizeof msg),
                     SWIM_OK);
    assert_int_equal(swim_fit_run(&b.start, A45, &b.set, b.exp, 2, NULL, NULL, &rb, msg, sizeof msg),
                     SWIM_OK);
    for (int j = 0; j < 2; j++)
        assert_near(ra.value[j], rb.value[j], 1e-9 * ra.value[j]);
    assert_true(isnan(ra.rms_heading_deg));
    assert_int_equal(ra.n_obs, 2 * (a.exp[0].track.n + a.exp[1].track.n));
    swim_fit_result_free(&ra);
    swim_fit_result_free(&rb);
    free_case(&a);
    free_case(&b);
}

/* The starts are different points: each begins at its own cost. */
typedef struct {
    double first[8], last[8];   /* each start's first cost, and its last at the last stage */
    int seen[8];
} start_costs;

static void note_start(void *user, int start, int starts, int stage, int stages, int iteration,
                       double chi2)
{
    (void)starts;
    start_costs *c = user;
    if (stage == 1 && start < 8 && !c->seen[start] && iteration <= 1) {
        c->first[start] = chi2;
        c->seen[start] = 1;
    }
    if (stage == stages && start < 8)
        c->last[start] = chi2;
}

static void the_starts_differ(void **state)
{
    (void)state;
    case_t c;
    make_case(&c, 3, 0.002, DEG, 1, 19);
    free_keys(&c.set, four, 4);
    c.set.starts = 3;
    c.set.stages = 1;
    c.set.max_iterations = 2; /* so that the starts end at different costs */
    start_costs sc = {{0}, {0}, {0}};
    swim_fit_result r;
    char msg[300];
    assert_int_equal(swim_fit_run(&c.start, A45, &c.set, c.exp, 2, note_start, &sc, &r, msg, sizeof msg),
                     SWIM_OK);
    for (int s = 1; s <= 3; s++)
        assert_true(sc.seen[s]);
    assert_true(sc.first[1] != sc.first[2] && sc.first[2] != sc.first[3] &&
                sc.first[1] != sc.first[3]);
    /* the best start is the one that ended lowest, and the result is its */
    assert_true(sc.last[1] != sc.last[2] || sc.last[2] != sc.last[3]);
    assert_true(r.best_start >= 1 && r.best_start <= 3);
    for (int s = 1; s <= 3; s++) /* a tie within 1e-6 may go to one that converged */
        assert_true(sc.last[r.best_start] <= sc.last[s] + 1e-6 * (1 + sc.last[s]));
    assert_near(r.chi2, sc.last[r.best_start], 1e-9 * r.chi2);
    swim_fit_result_free(&r);
    free_case(&c);
}

/* A heading wrapped to (-pi, pi] is the same measurement. */
static void wrapped_headings_are_the_same_data(void **state)
{
    (void)state;
    case_t c;
    make_case(&c, 4, 0.002, DEG, 1, 5);
    free_keys(&c.set, four, 4);
    swim_fit_problem p;
    assert_int_equal(swim_fit_problem_init(&p, &c.start, A45, &c.set, c.exp, 2), SWIM_OK);
    double u[4], *r1 = malloc(sizeof(double) * p.n_res), *r2 = malloc(sizeof(double) * p.n_res);
    assert_non_null(r1);
    assert_non_null(r2);
    for (int j = 0; j < 4; j++)
        u[j] = swim_fit_coordinate(&p, j, swim_key_get(c.set.key[j], &c.start));
    swim_fit_residuals(&p, u, r1, NULL);
    for (int e = 0; e < 2; e++)
        for (long k = 0; k < c.exp[e].track.n; k++) {
            double *th = &c.exp[e].track.point[k].theta;
            *th = atan2(sin(*th), cos(*th)) + (k % 2 ? 0 : 4 * M_PI);
        }
    swim_fit_residuals(&p, u, r2, NULL);
    for (size_t i = 0; i < p.n_res; i++)
        assert_near(r1[i], r2[i], 1e-9);
    free(r1);
    free(r2);
    swim_fit_problem_free(&p);
    free_case(&c);
}

/* The Jacobian predicts the residuals' change over a small step, and two
 * step sizes give the same Jacobian. */
static void the_jacobian_predicts_the_residuals(void **state)
{
    (void)state;
    case_t c;
    make_case(&c, 4, 0.002, DEG, 1, 9);
    free_keys(&c.set, four, 4);
    swim_fit_problem p;
    assert_int_equal(swim_fit_problem_init(&p, &c.start, A45, &c.set, c.exp, 2), SWIM_OK);
    size_t n = p.n_res;
    gsl_matrix *J1 = gsl_matrix_alloc(n, 4), *J2 = gsl_matrix_alloc(n, 4);
    double *r0 = malloc(sizeof(double) * n), *r1 = malloc(sizeof(double) * n);
    assert_true(J1 && J2 && r0 && r1);
    double u[4], v[4];
    for (int j = 0; j < 4; j++)
        u[j] = swim_fit_coordinate(&p, j, swim_key_get(c.set.key[j], &c.start));
    swim_fit_jacobian(&p, u, J1);
    c.set.fd_step = 4e-4;
    swim_fit_jacobian(&p, u, J2);
    double norm = 0, diff = 0;
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < 4; j++) {
            double a = gsl_matrix_get(J1, i, j), b = gsl_matrix_get(J2, i, j);
            norm += a * a;
            diff += (a - b) * (a - b);
        }
    assert_true(sqrt(diff / norm) < 1e-5);
    const double step[4] = {1e-3, -2e-3, 1.5e-3, -1e-3};
    for (int j = 0; j < 4; j++)
        v[j] = u[j] + step[j];
    swim_fit_residuals(&p, u, r0, NULL);
    swim_fit_residuals(&p, v, r1, NULL);
    double change = 0, miss = 0;
    for (size_t i = 0; i < n; i++) {
        double lin = 0;
        for (size_t j = 0; j < 4; j++)
            lin += gsl_matrix_get(J1, i, j) * step[j];
        change += (r1[i] - r0[i]) * (r1[i] - r0[i]);
        miss += (r1[i] - r0[i] - lin) * (r1[i] - r0[i] - lin);
    }
    assert_true(change > 0);
    assert_true(sqrt(miss / change) < 1e-2); /* second order in the step */
    gsl_matrix_free(J1);
    gsl_matrix_free(J2);
    free(r0);
    free(r1);
    swim_fit_problem_free(&p);
    free_case(&c);
}

/* The rotation sees flap_arm and inertia_total only through their ratio:
 * the fit says so and names both; lift and drag alone raise no warning. */
static void a_ratio_only_seen_is_named(void **state)
{
    (void)state;
    case_t c;
    make_case(&c, 4, 0.002, DEG, 1, 11);
    const char *pair[] = {"flap_arm", "inertia_total"};
    free_keys(&c.set, pair, 2);
    c.start = c.truth;
    c.start.inertia_total = 4.2e-3;
    swim_fit_result r;
    char msg[300];
    assert_int_equal(swim_fit_run(&c.start, A45, &c.set, c.exp, 2, NULL, NULL, &r, msg, sizeof msg),
                     SWIM_OK);
    assert_true(r.singular_ratio < 1e-3);
    int named = 0;
    for (int i = 0; i < r.n_warnings; i++)
        named |= strstr(r.warning[i], "rank-deficient") && strstr(r.warning[i], "flap_arm") &&
                 strstr(r.warning[i], "inertia_total");
    assert_true(named);
    swim_fit_result_free(&r);

    const char *ld[] = {"lift_coeff", "drag_coeff"};
    free_keys(&c.set, ld, 2);
    c.start = c.truth;
    c.start.lift_coeff = 1.3;
    assert_int_equal(swim_fit_run(&c.start, A45, &c.set, c.exp, 2, NULL, NULL, &r, msg, sizeof msg),
                     SWIM_OK);
    assert_true(r.singular_ratio > 1e-2);
    assert_int_equal(r.n_warnings, 0);
    swim_fit_result_free(&r);
    free_case(&c);
}

/* A start on its bound, too few values, a robot the model cannot swim. */
static void impossible_fits_are_refused(void **state)
{
    (void)state;
    case_t c;
    make_case(&c, 2, 0.002, DEG, 1, 13);
    free_keys(&c.set, four, 4);
    swim_fit_result r;
    char msg[300] = "";
    c.set.lo[0] = 1.2; /* lift_coeff starts at 1.2 */
    assert_int_equal(swim_fit_run(&c.start, A45, &c.set, c.exp, 2, NULL, NULL, &r, msg, sizeof msg),
                     SWIM_ERR_INVALID);
    assert_non_null(strstr(msg, "lift_coeff"));
    swim_fit_result_free(&r);
    c.set.lo[0] = 0;
    long n0 = c.exp[0].track.n, n1 = c.exp[1].track.n;
    c.exp[0].track.n = 1;
    c.exp[1].track.n = 0;
    assert_int_equal(swim_fit_run(&c.start, A45, &c.set, c.exp, 2, NULL, NULL, &r, msg, sizeof msg),
                     SWIM_ERR_INVALID);
    assert_non_null(strstr(msg, "more values than keys"));
    swim_fit_result_free(&r);
    c.exp[0].track.n = n0;
    c.exp[1].track.n = n1;
    c.set.sim.max_steps_per_cycle = 3;
    assert_int_equal(swim_fit_run(&c.start, A45, &c.set, c.exp, 2, NULL, NULL, &r, msg, sizeof msg),
                     SWIM_ERR_INVALID);
    assert_non_null(strstr(msg, "cannot swim"));
    swim_fit_result_free(&r);
    free_case(&c);
}

/* Under valgrind (tests/valgrind.sh) the statistical tests below, a dozen
 * fits each, are skipped: they take minutes there, run plain, under ASan
 * and UBSan and under TSan, and the fit's code paths are valgrind's too
 * through the tests above and tests/valgrind.sh's swim fit. */
/* A fit of the case's two experiments that must succeed. */
static void fit_ok(case_t *c, swim_fit_result *r)
{
    char msg[300];
    assert_int_equal(swim_fit_run(&c->start, A45, &c->set, c->exp, 2, NULL, NULL, r, msg,
                                  sizeof msg),
                     SWIM_OK);
}

/* Only lift and drag to find: every other key at the truth. */
static void start_at_truth_but_lift_and_drag(case_t *c)
{
    c->start = c->truth;
    c->start.lift_coeff = 1.3;
    c->start.drag_coeff = 1.0;
}

static void skip_under_valgrind(void)
{
    if (getenv("SWIM_UNDER_VALGRIND"))
        skip();
}

static int warned(const swim_fit_result *r, const char *text)
{
    for (int i = 0; i < r->n_warnings; i++)
        if (strstr(r->warning[i], text))
            return 1;
    return 0;
}

/* The truth (lift 1.45) outside lift's bound: lift is held there, the
 * others keep finite errors and correlations, and the pinned column raises
 * no rank or unseen warning. */
static void a_key_at_its_bound_is_held(void **state)
{
    (void)state;
    skip_under_valgrind();
    case_t c;
    make_case(&c, 5, 0.002, DEG, 1, 23);
    free_keys(&c.set, four, 4);
    c.set.hi[0] = 1.3;
    swim_fit_result r;
    fit_ok(&c, &r);
    assert_int_equal(r.held[0], SWIM_FIT_AT_BOUND);
    assert_true(isnan(r.stderr_[0]) && isnan(r.correlation[0][1]));
    assert_true(warned(&r, "lift_coeff ended at its bound"));
    assert_false(warned(&r, "rank-deficient") || warned(&r, "do not see"));
    for (int j = 1; j < 4; j++) {
        assert_int_equal(r.held[j], SWIM_FIT_ESTIMATED);
        assert_true(isfinite(r.stderr_[j]) && r.stderr_[j] > 0);
        for (int i = 1; i < 4; i++)
            assert_true(isfinite(r.correlation[i][j]) && fabs(r.correlation[i][j]) <= 1 + 1e-12);
    }
    assert_true(r.information[0][0] == 0 && r.information[1][1] > 0);
    assert_int_equal(r.dof, r.n_obs - 3);
    swim_fit_result_free(&r);
    free_case(&c);
}

/* Weights that understate the noise by 5: the chi-square test fails,
 * names a channel and calls its residuals white; the right weights pass it. */
static void a_misfit_is_named(void **state)
{
    (void)state;
    skip_under_valgrind();
    case_t c;
    make_case(&c, 4, 0.002, DEG, 1, 29);
    const char *two[] = {"lift_coeff", "drag_coeff"};
    free_keys(&c.set, two, 2);
    start_at_truth_but_lift_and_drag(&c); /* no model error */
    swim_fit_result r;
    fit_ok(&c, &r);
    assert_true(r.p_value > 1e-3 && r.p_value <= 1);
    assert_int_equal(r.n_warnings, 0);
    for (int e = 0; e < 2; e++) /* white noise: lag-1 near 0 (1 / sqrt(n) ~ 0.04) */
        assert_true(fabs(r.exp_position[e].lag1) < 0.15 && fabs(r.exp_heading[e].lag1) < 0.15);
    swim_fit_result_free(&r);
    c.set.position_sigma /= 5;
    c.set.heading_sigma /= 5;
    fit_ok(&c, &r);
    assert_true(r.p_value < 1e-3);
    assert_near(r.chi2_reduced, 25, 4);
    assert_true(warned(&r, "the model does not explain the data") && warned(&r, "white"));
    assert_false(warned(&r, "correlated in time"));
    swim_fit_result_free(&r);
    free_case(&c);
}

/* A tracker whose clock runs d behind: the pose stamped t is the robot at
 * t + d. Made without the fit's offset code (the truth sampled at t + d,
 * then restamped). Not freed, the fit misfits in correlated residuals;
 * free, it finds d and the robot. */
static void a_clock_offset_is_found(void **state)
{
    (void)state;
    skip_under_valgrind();
    const double d = 0.05;
    case_t c;
    make_case(&c, 5, 0.002, DEG, 1, 31);
    swim_rng rng;
    swim_rng_seed(&rng, 5);
    for (int e = 0; e < 2; e++) {
        swim_fit_experiment *x = &c.exp[e];
        for (long k = 0; k < x->track.n; k++)
            x->track.point[k].t += d;
        while (x->track.n > 0 && x->track.point[x->track.n - 1].t > swim_gait_duration(&x->gait))
            x->track.n--;
        swim_sample *smp = malloc(sizeof *smp * (size_t)x->track.n);
        assert_non_null(smp);
        assert_int_equal(swim_fit_predict(&c.truth, A45, &c.set.sim, x, 0, smp), SWIM_OK);
        for (long k = 0; k < x->track.n; k++) {
            swim_track_point *pt = &x->track.point[k];
            pt->t -= d;
            pt->x = smp[k].x + 0.002 * swim_rng_gaussian(&rng);
            pt->y = smp[k].y + 0.002 * swim_rng_gaussian(&rng);
            pt->theta = smp[k].theta + DEG * swim_rng_gaussian(&rng);
        }
        free(smp);
    }
    const char *two[] = {"lift_coeff", "drag_coeff"};
    free_keys(&c.set, two, 2);
    start_at_truth_but_lift_and_drag(&c); /* the clock is the one error */
    swim_fit_result r;
    fit_ok(&c, &r);
    assert_true(warned(&r, "the model does not explain the data"));
    assert_true(warned(&r, "correlated in time"));
    swim_fit_result_free(&r);
    c.set.n_free = 3;
    swim_fit_set_offset(&c.set, 2, -1, -0.5, 0.5);
    assert_string_equal(swim_fit_name(&c.set, 2), "time_offset");
    fit_ok(&c, &r);
    assert_near(r.value[2], d, 0.005);
    assert_true(fabs(r.value[2] - d) < 3.5 * r.stderr_[2]);
    assert_near(r.value[0] / 1.45, 1.0, 0.03);
    assert_near(swim_fit_result_offset(&c.set, &r, 1), r.value[2], 0);
    assert_int_equal(r.n_warnings, 0);
    swim_fit_result_free(&r);
    /* one for each: the same clock twice */
    c.set.n_free = 4;
    swim_fit_set_offset(&c.set, 2, 0, -0.5, 0.5);
    swim_fit_set_offset(&c.set, 3, 1, -0.5, 0.5);
    assert_string_equal(swim_fit_name(&c.set, 3), "time_offset_2");
    fit_ok(&c, &r);
    assert_near(r.value[2], d, 0.005);
    assert_near(r.value[3], d, 0.005);
    assert_near(swim_fit_result_offset(&c.set, &r, 1), r.value[3], 0);
    swim_fit_result_free(&r);
    free_case(&c);
}

/* --suggest's prediction against the fact: the best candidate, swum by
 * the truth with the tracker's noise and fitted with the others, gives
 * each key the stderr the design said. */
static void a_suggestion_predicts_its_errors(void **state)
{
    (void)state;
    skip_under_valgrind();
    case_t c;
    make_case(&c, 4, 0.002, DEG, 1, 37);
    free_keys(&c.set, four, 4);
    swim_fit_result r;
    char msg[300];
    fit_ok(&c, &r);
    swim_servo servo;
    swim_servo_default(&servo);
    int n = 0, most = swim_fit_suggest_count();
    swim_fit_candidate *cand = malloc(sizeof *cand * (size_t)most);
    assert_non_null(cand);
    assert_int_equal(swim_fit_suggest(&r.robot, &servo, &c.set, c.exp, 2, &r, cand, &n, msg,
                                      sizeof msg),
                     SWIM_OK);
    assert_int_equal(n, most);
    for (int i = 1; i < n; i++)
        assert_true(cand[i - 1].det_ratio <= cand[i].det_ratio);
    assert_true(cand[0].det_ratio > 0 && cand[0].det_ratio < 1);
    /* the fact: the third experiment, the robot fitted to all three */
    swim_fit_experiment all[3];
    memcpy(all, c.exp, sizeof c.exp);
    memset(&all[2], 0, sizeof all[2]);
    all[2].name = "candidate";
    all[2].gait.amplitude = A45;
    swim_gait_add(&all[2].gait, cand[0].omega1, cand[0].omega2, cand[0].cycles);
    swim_rng rng;
    swim_rng_seed(&rng, 41);
    /* tracked as the data were: 15 Hz, the same channels */
    track(&all[2], &c.truth, &c.set, 15, 0.002, DEG, 1, &rng);
    swim_fit_result r3;
    assert_int_equal(swim_fit_run(&c.start, A45, &c.set, all, 3, NULL, NULL, &r3, msg, sizeof msg),
                     SWIM_OK);
    for (int j = 0; j < 4; j++) {
        double ratio = r3.stderr_[j] / cand[0].stderr_[j];
        print_message("%s: stderr %.4g with the suggested run, %.4g foretold (%.3f x)\n",
                      c.set.key[j]->key, r3.stderr_[j], cand[0].stderr_[j], ratio);
        assert_true(ratio > 0.8 && ratio < 1.3);
        assert_true(r3.stderr_[j] < r.stderr_[j]);
    }
    swim_track_free(&all[2].track);
    swim_fit_result_free(&r3);
    swim_fit_result_free(&r);
    free(cand);
    free_case(&c);
}

/* The median speed over spans of a second: a straight line at 5 cm/s in
 * m, and the same in mm, a thousand times more. */
static void a_tracks_speed_is_its_median(void **state)
{
    (void)state;
    enum { N = 301 };
    swim_track_point pts[N];
    for (int k = 0; k < N; k++)
        pts[k] = (swim_track_point){.t = k / 30.0, .x = 0.05 * k / 30.0, .y = 0.001 * (k % 2),
                                    .has_x = 1, .has_y = 1};
    pts[150].has_y = 0; /* a missing cell is passed over */
    swim_track t = {pts, N, 0};
    assert_near(swim_track_typical_speed(&t), 0.05, 0.002);
    for (int k = 0; k < N; k++)
        pts[k].x *= 1000, pts[k].y *= 1000;
    assert_near(swim_track_typical_speed(&t), 50, 2);
    t.n = 20; /* under a second */
    assert_true(isnan(swim_track_typical_speed(&t)));
}

/* The logistic coordinate maps a bound's inside onto the line and back. */
static void the_coordinate_round_trips(void **state)
{
    (void)state;
    swim_fit_settings set;
    swim_fit_settings_default(&set);
    free_keys(&set, four, 4);
    swim_robot r;
    swim_robot_preset("paper", &r);
    swim_fit_problem p = {0};
    p.set = &set;
    for (int j = 0; j < 4; j++) {
        double v = swim_key_get(set.key[j], &r);
        double u = swim_fit_coordinate(&p, j, v);
        assert_near(swim_fit_value(&p, j, u), v, 1e-12 * v);
        double h = 1e-6;
        double slope = (swim_fit_value(&p, j, u + h) - swim_fit_value(&p, j, u - h)) / (2 * h);
        assert_near(swim_fit_slope(&p, j, u), slope, 1e-6 * fabs(slope));
    }
    const char *bad;
    char why[200];
    assert_int_equal(swim_fit_settings_validate(&set, &bad, why, sizeof why), SWIM_OK);
    set.position_sigma = 0;
    assert_int_equal(swim_fit_settings_validate(&set, &bad, why, sizeof why), SWIM_ERR_INVALID);
    assert_string_equal(bad, "position_sigma");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(samples_at_instants_are_the_grids),
        cmocka_unit_test(exact_tracks_give_the_robot_back),
        cmocka_unit_test(noisy_tracks_are_fitted_within_their_errors),
        cmocka_unit_test(the_weights_scale_does_not_change_the_errors),
        cmocka_unit_test(missing_cells_are_left_out),
        cmocka_unit_test(the_starts_differ),
        cmocka_unit_test(wrapped_headings_are_the_same_data),
        cmocka_unit_test(the_jacobian_predicts_the_residuals),
        cmocka_unit_test(a_ratio_only_seen_is_named),
        cmocka_unit_test(impossible_fits_are_refused),
        cmocka_unit_test(a_key_at_its_bound_is_held),
        cmocka_unit_test(a_misfit_is_named),
        cmocka_unit_test(a_clock_offset_is_found),
        cmocka_unit_test(a_suggestion_predicts_its_errors),
        cmocka_unit_test(a_tracks_speed_is_its_median),
        cmocka_unit_test(the_coordinate_round_trips),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
