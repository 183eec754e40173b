/* The integrator on problems with known solutions, for both methods:
 * convergence order of the step and of the dense output, tolerance
 * proportionality, exact landing on breakpoints, cutting a step at an
 * event, and clear failures. */
#include "support.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_vector.h>

#include "swim_gsl.h"
#include "swim_ode.h"

static const swim_ode_type *methods[2];

/* Harmonic oscillator y0' = y1, y1' = -y0: y = (cos t, -sin t). */
static int oscillator(double t, const double *y, double *f, void *ctx)
{
    (void)t;
    (void)ctx;
    f[0] = y[1];
    f[1] = -y[0];
    return 0;
}

static void start(swim_ode *ode, const swim_ode_type *m, double rtol, double atol)
{
    double y0[2] = {1, 0};
    assert_int_equal(swim_ode_init(ode, m, 2, oscillator, NULL, rtol, atol), SWIM_OK);
    assert_int_equal(swim_ode_restart(ode, 0.0, y0), SWIM_OK);
}

/* Global error at t = 4 of fixed steps h (huge tolerances + h_max), and the
 * worst error of the dense output at mid-step. */
static double fixed_step_error(const swim_ode_type *m, double h, double *dense_err)
{
    swim_ode ode;
    start(&ode, m, 1e3, 1e3);
    ode.h_max = h;
    ode.h = h;
    double worst_dense = 0;
    while (ode.t < 4.0 - 1e-12) {
        assert_int_equal(swim_ode_step(&ode, 4.0), SWIM_OK);
        double tm = ode.t_prev + 0.3 * ode.h_prev, y[2];
        assert_int_equal(swim_ode_dense(&ode, tm, y), SWIM_OK);
        worst_dense = fmax(worst_dense, fabs(y[0] - cos(tm)));
    }
    *dense_err = worst_dense;
    double e = fabs(ode.y[0] - cos(4.0)) + fabs(ode.y[1] + sin(4.0));
    swim_ode_free(&ode);
    return e;
}

static void steps_converge_with_their_order(void **state)
{
    (void)state;
    double d1, d2;
    /* DOPRI5: 5th-order steps, 4th-order continuous extension (its error
     * at mid-step falls by >= 2^4, more where the carried error leads) */
    double e1 = fixed_step_error(swim_ode_dopri5, 0.1, &d1);
    double e2 = fixed_step_error(swim_ode_dopri5, 0.05, &d2);
    assert_in_range((long)(log2(e1 / e2) * 10), 48, 53);
    assert_true(log2(d1 / d2) > 3.8);
    /* RK8PD: 8th-order steps; the bootstrapped dense output is 7th order
     * (its error falls by about 2^7; a quintic one would fall by 2^6) */
    e1 = fixed_step_error(swim_ode_rk8pd, 0.4, &d1);
    e2 = fixed_step_error(swim_ode_rk8pd, 0.2, &d2);
    assert_in_range((long)(log2(e1 / e2) * 10), 80, 95); /* 8.9 measured */
    assert_true(log2(d1 / d2) > 6.5);
    assert_true(d1 < 1e-7);
}

static void tolerance_controls_global_error(void **state)
{
    (void)state;
    for (int m = 0; m < 2; m++) {
        double err[3];
        double tol[3] = {1e-6, 1e-8, 1e-10};
        for (int k = 0; k < 3; k++) {
            swim_ode ode;
            start(&ode, methods[m], tol[k], tol[k]);
            while (ode.t < 10.0)
                assert_int_equal(swim_ode_step(&ode, 10.0), SWIM_OK);
            assert_true(ode.t == 10.0); /* landed exactly */
            err[k] = fabs(ode.y[0] - cos(10.0));
            assert_true(err[k] < 50 * tol[k]);
            swim_ode_free(&ode);
        }
        /* tighter tolerance, smaller error, roughly in proportion */
        assert_true(err[1] < err[0] / 10 && err[2] < err[1] / 10);
    }
}

static void lands_on_every_breakpoint(void **state)
{
    (void)state;
    for (int m = 0; m < 2; m++) {
        swim_ode ode;
        start(&ode, methods[m], 1e-9, 1e-9);
        double stops[] = {0.1, 1.0 / 3, M_PI / 7, 2.0, 2.0 + 1e-9, 7.25};
        for (int i = 0; i < 6; i++) {
            while (ode.t < stops[i])
                assert_int_equal(swim_ode_step(&ode, stops[i]), SWIM_OK);
            assert_true(ode.t == stops[i]);
            swim_ode_restart(&ode, ode.t, ode.y);
        }
        assert_near(ode.y[0], cos(7.25), 1e-7);
        swim_ode_free(&ode);
    }
}

/* A step cut at an interior time (as at an event) ends there with the
 * state at the step's accuracy, and may be cut again, later or earlier,
 * within the step first taken; outside it the cut is refused. */
static void truncated_step_ends_on_the_true_state(void **state)
{
    (void)state;
    for (int m = 0; m < 2; m++) {
        swim_ode ode;
        start(&ode, methods[m], 1e-10, 1e-10);
        assert_int_equal(swim_ode_step(&ode, 10.0), SWIM_OK);
        assert_int_equal(swim_ode_step(&ode, 10.0), SWIM_OK);
        double a = ode.t_prev, b = ode.t;
        double cuts[3] = {a + 0.6 * (b - a), a + 0.61 * (b - a), a + 0.3 * (b - a)};
        for (int k = 0; k < 3; k++) {
            assert_int_equal(swim_ode_truncate(&ode, cuts[k]), SWIM_OK);
            assert_true(ode.t == cuts[k]);
            assert_near(ode.y[0], cos(cuts[k]), 1e-8);
            assert_near(ode.y[1], -sin(cuts[k]), 1e-8);
        }
        assert_int_equal(swim_ode_truncate(&ode, b + 1e-3), SWIM_ERR_INVALID);
        assert_int_equal(swim_ode_truncate(&ode, a), SWIM_ERR_INVALID);
        swim_ode_free(&ode);
    }
}

static int blow_up(double t, const double *y, double *f, void *ctx)
{
    (void)t;
    (void)ctx;
    f[0] = y[0] * y[0] * y[0]; /* y = 1/sqrt(1 - 2t): singular at t = 1/2 */
    return 0;
}

static void singularity_fails_clearly(void **state)
{
    (void)state;
    for (int m = 0; m < 2; m++) {
        swim_ode ode;
        double y0[1] = {1};
        swim_ode_init(&ode, methods[m], 1, blow_up, NULL, 1e-8, 1e-8);
        swim_ode_restart(&ode, 0.0, y0);
        swim_status st = SWIM_OK;
        for (long k = 0; k < 100000 && st == SWIM_OK && ode.t < 1.0; k++)
            st = swim_ode_step(&ode, 1.0);
        assert_true(st == SWIM_ERR_STEP_UNDERFLOW || st == SWIM_ERR_NONFINITE);
        /* stops at the singularity (shifted by the accumulated error), not past */
        assert_near(ode.t, 0.5, 1e-6);
        swim_ode_free(&ode);
    }
}

static int nan_rhs(double t, const double *y, double *f, void *ctx)
{
    (void)y;
    (void)ctx;
    f[0] = t > 0.3 ? NAN : 1.0;
    return 0;
}

static void nonfinite_derivative_fails(void **state)
{
    (void)state;
    for (int m = 0; m < 2; m++) {
        swim_ode ode;
        double y0[1] = {0};
        swim_ode_init(&ode, methods[m], 1, nan_rhs, NULL, 1e-8, 1e-8);
        swim_ode_restart(&ode, 0.0, y0);
        swim_status st = SWIM_OK;
        while (st == SWIM_OK && ode.t < 1.0)
            st = swim_ode_step(&ode, 1.0);
        assert_int_equal(st, SWIM_ERR_NONFINITE);
        assert_true(ode.t <= 0.3);
        swim_ode_free(&ode);
    }
}

static void methods_have_names(void **state)
{
    (void)state;
    for (int m = 0; m < 2; m++)
        assert_ptr_equal(swim_ode_type_find(swim_ode_type_name(methods[m])), methods[m]);
    assert_int_equal(swim_ode_type_order(swim_ode_rk8pd), 8);
    assert_int_equal(swim_ode_type_order(swim_ode_dopri5), 5);
    assert_null(swim_ode_type_find("rk45"));
    swim_ode ode;
    assert_int_equal(swim_ode_init(&ode, swim_ode_rk8pd, SWIM_ODE_MAX_DIM + 1, oscillator,
                                   NULL, 1e-8, 1e-8),
                     SWIM_ERR_INVALID);
    swim_ode_free(&ode);
    assert_int_equal(swim_ode_init(&ode, NULL, 2, oscillator, NULL, 1e-8, 1e-8),
                     SWIM_ERR_INVALID);
    swim_ode_free(&ode);
}

/* A reset integrator takes the same steps as a fresh one, and keeps its
 * memory (no allocation: the map's solver relies on this). */
static void reset_replays_a_fresh_run(void **state)
{
    (void)state;
    for (int m = 0; m < 2; m++) {
        swim_ode a, b;
        start(&a, methods[m], 1e-9, 1e-9);
        start(&b, methods[m], 1e-9, 1e-9);
        while (a.t < 3.0)
            assert_int_equal(swim_ode_step(&a, 3.0), SWIM_OK);
        void *memory = a.state;
        swim_ode_reset(&a);
        assert_ptr_equal(a.state, memory);
        assert_int_equal(a.counts.steps, 0);
        double y0[2] = {1, 0};
        assert_int_equal(swim_ode_restart(&a, 0.0, y0), SWIM_OK);
        while (b.t < 2.0) {
            assert_int_equal(swim_ode_step(&a, 2.0), SWIM_OK);
            assert_int_equal(swim_ode_step(&b, 2.0), SWIM_OK);
            assert_true(a.t == b.t && a.y[0] == b.y[0] && a.y[1] == b.y[1]);
        }
        assert_true(a.counts.rhs_evals == b.counts.rhs_evals);
        swim_ode_free(&a);
        swim_ode_free(&b);
    }
}

/* GSL's handler is the caller's outside the library's calls and off
 * inside them, nested or not: GSL's errors come back as statuses there. */
static int handler_calls;

static void counting_handler(const char *reason, const char *file, int line, int gsl_errno)
{
    (void)reason;
    (void)file;
    (void)line;
    (void)gsl_errno;
    handler_calls++;
}

/* An error GSL reports to its handler: a vector of stride 0. */
static gsl_vector *bad_vector(gsl_block *b)
{
    return gsl_vector_alloc_from_block(b, 0, 1, 0);
}

static void gsl_handler_is_the_callers(void **state)
{
    (void)state;
    gsl_block *b = gsl_block_alloc(2);
    gsl_error_handler_t *before = gsl_set_error_handler(counting_handler);
    handler_calls = 0;
    swim_gsl_enter();
    swim_gsl_enter();
    assert_null(bad_vector(b));
    swim_gsl_leave();
    assert_null(bad_vector(b)); /* still inside the outer call */
    assert_int_equal(handler_calls, 0);
    swim_gsl_leave();
    assert_ptr_equal(gsl_set_error_handler(counting_handler), counting_handler);
    assert_null(bad_vector(b));
    assert_int_equal(handler_calls, 1);
    swim_gsl_leave(); /* an unmatched leave changes nothing */
    assert_ptr_equal(gsl_set_error_handler(before), counting_handler);
    gsl_block_free(b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(steps_converge_with_their_order),
        cmocka_unit_test(tolerance_controls_global_error),
        cmocka_unit_test(lands_on_every_breakpoint),
        cmocka_unit_test(truncated_step_ends_on_the_true_state),
        cmocka_unit_test(singularity_fails_clearly),
        cmocka_unit_test(nonfinite_derivative_fails),
        cmocka_unit_test(methods_have_names),
        cmocka_unit_test(reset_replays_a_fresh_run),
        cmocka_unit_test(gsl_handler_is_the_callers),
    };
    methods[0] = swim_ode_dopri5;
    methods[1] = swim_ode_rk8pd;
    return cmocka_run_group_tests(tests, NULL, NULL);
}
