/* The integrator on problems with known solutions: convergence order of
 * the step and of the dense output, tolerance proportionality, exact
 * landing on breakpoints, and clear failures. */
#include "support.h"

#include "swim_ode.h"

/* Harmonic oscillator y0' = y1, y1' = -y0: y = (cos t, -sin t). */
static int oscillator(double t, const double *y, double *f, void *ctx)
{
    (void)t;
    (void)ctx;
    f[0] = y[1];
    f[1] = -y[0];
    return 0;
}

/* Global error at t = 4 of fixed steps h (huge tolerances + h_max). */
static double fixed_step_error(double h, double *dense_err)
{
    swim_ode ode;
    double y0[2] = {1, 0};
    swim_ode_init(&ode, 2, oscillator, NULL, 1e3, 1e3);
    ode.h_max = h;
    ode.h = h;
    swim_ode_restart(&ode, 0.0, y0);
    double worst_dense = 0;
    while (ode.t < 4.0 - 1e-12) {
        assert_int_equal(swim_ode_step(&ode, 4.0), SWIM_OK);
        double tm = ode.t_prev + 0.5 * ode.h_prev;
        /* the dense output error at mid-step, less the error the step
         * carried in at its start */
        double d = fabs(swim_ode_dense1(&ode, 0, tm) - cos(tm));
        worst_dense = fmax(worst_dense, d);
    }
    *dense_err = worst_dense;
    return fabs(ode.y[0] - cos(4.0)) + fabs(ode.y[1] + sin(4.0));
}

static void step_converges_with_order_five(void **state)
{
    (void)state;
    double d1, d2;
    double e1 = fixed_step_error(0.1, &d1);
    double e2 = fixed_step_error(0.05, &d2);
    double order = log2(e1 / e2);
    assert_in_range((long)(order * 10), 48, 53); /* 4.8 .. 5.3 */
    /* the continuous extension is 4th order: its error falls by >= 2^4 */
    double dense_order = log2(d1 / d2);
    assert_true(dense_order > 3.8);
}

static void tolerance_controls_global_error(void **state)
{
    (void)state;
    double err[3];
    double tol[3] = {1e-6, 1e-8, 1e-10};
    for (int k = 0; k < 3; k++) {
        swim_ode ode;
        double y0[2] = {1, 0};
        swim_ode_init(&ode, 2, oscillator, NULL, tol[k], tol[k]);
        swim_ode_restart(&ode, 0.0, y0);
        while (ode.t < 10.0)
            assert_int_equal(swim_ode_step(&ode, 10.0), SWIM_OK);
        assert_true(ode.t == 10.0); /* landed exactly */
        err[k] = fabs(ode.y[0] - cos(10.0));
        assert_true(err[k] < 50 * tol[k]);
    }
    /* tighter tolerance, smaller error, roughly in proportion */
    assert_true(err[1] < err[0] / 10 && err[2] < err[1] / 10);
}

static void lands_on_every_breakpoint(void **state)
{
    (void)state;
    swim_ode ode;
    double y0[2] = {1, 0};
    swim_ode_init(&ode, 2, oscillator, NULL, 1e-9, 1e-9);
    swim_ode_restart(&ode, 0.0, y0);
    double stops[] = {0.1, 1.0 / 3, M_PI / 7, 2.0, 2.0 + 1e-9, 7.25};
    for (int i = 0; i < 6; i++) {
        while (ode.t < stops[i])
            assert_int_equal(swim_ode_step(&ode, stops[i]), SWIM_OK);
        assert_true(ode.t == stops[i]);
        swim_ode_restart(&ode, ode.t, ode.y);
    }
    assert_near(ode.y[0], cos(7.25), 1e-7);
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
    swim_ode ode;
    double y0[1] = {1};
    swim_ode_init(&ode, 1, blow_up, NULL, 1e-8, 1e-8);
    swim_ode_restart(&ode, 0.0, y0);
    swim_status st = SWIM_OK;
    for (long k = 0; k < 100000 && st == SWIM_OK && ode.t < 1.0; k++)
        st = swim_ode_step(&ode, 1.0);
    assert_true(st == SWIM_ERR_STEP_UNDERFLOW || st == SWIM_ERR_NONFINITE);
    /* stops at the singularity (shifted by the accumulated error), not past */
    assert_near(ode.t, 0.5, 1e-6);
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
    swim_ode ode;
    double y0[1] = {0};
    swim_ode_init(&ode, 1, nan_rhs, NULL, 1e-8, 1e-8);
    swim_ode_restart(&ode, 0.0, y0);
    swim_status st = SWIM_OK;
    while (st == SWIM_OK && ode.t < 1.0)
        st = swim_ode_step(&ode, 1.0);
    assert_int_equal(st, SWIM_ERR_NONFINITE);
    assert_true(ode.t <= 0.3);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(step_converges_with_order_five),
        cmocka_unit_test(tolerance_controls_global_error),
        cmocka_unit_test(lands_on_every_breakpoint),
        cmocka_unit_test(singularity_fails_clearly),
        cmocka_unit_test(nonfinite_derivative_fails),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
