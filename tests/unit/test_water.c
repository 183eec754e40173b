/* The water that changes: the gust's statistics (variance and correlation
 * time of an Ornstein-Uhlenbeck process), its reproducibility, a step of
 * the current as an exact breakpoint (against a run restarted by hand at
 * the step), a change past the run's end that changes nothing, and the
 * current a gradient gives where the robot is. */
#include "support.h"

#include <stdlib.h>
#include <string.h>

#include "swim_water.h"

#define A45 (45 * DEG)

/* Over 200 000 nodes (20 000 correlation times) the variance is sigma^2
 * and the lag-one autocorrelation exp(-dt / tau), each within 5 %; the
 * same seed draws the same gust. */
static void the_gust_has_its_variance_and_correlation_time(void **state)
{
    (void)state;
    swim_water w = {0};
    w.gust_sigma = 0.02;
    w.gust_tau = 3.0;
    w.seed = 7;
    swim_gust g, h;
    assert_int_equal(swim_gust_init(&g, &w), SWIM_OK);
    assert_int_equal(swim_gust_init(&h, &w), SWIM_OK);
    const double T = 60000;
    assert_int_equal(swim_gust_cover(&g, T), SWIM_OK);
    assert_int_equal(swim_gust_cover(&h, T / 2), SWIM_OK); /* in two goes: the same draws */
    assert_int_equal(swim_gust_cover(&h, T), SWIM_OK);
    assert_int_equal(g.n, h.n);
    assert_true(memcmp(g.gx, h.gx, sizeof(double) * (size_t)g.n) == 0);
    assert_true(g.n >= 200000);
    for (int axis = 0; axis < 2; axis++) {
        const double *v = axis ? g.gy : g.gx;
        double s2 = 0, lag = 0;
        for (long k = 0; k < g.n; k++) {
            s2 += v[k] * v[k];
            if (k)
                lag += v[k] * v[k - 1];
        }
        double var = s2 / (double)g.n, rho = lag / s2;
        assert_near(var / (w.gust_sigma * w.gust_sigma), 1.0, 0.05);
        double tau = -g.dt / log(rho);
        assert_near(tau / w.gust_tau, 1.0, 0.05);
    }
    /* between the nodes the spline passes through them */
    double gx, gy;
    swim_gust_at(&g, 5 * g.dt, &gx, &gy);
    assert_near(gx, g.gx[5], 1e-15);
    assert_near(gy, g.gy[5], 1e-15);
    swim_gust_free(&g);
    swim_gust_free(&h);
    /* another seed, another gust */
    w.seed = 8;
    assert_int_equal(swim_gust_init(&h, &w), SWIM_OK);
    assert_int_equal(swim_gust_init(&g, &(swim_water){.gust_sigma = 0.02, .gust_tau = 3, .seed = 7}),
                     SWIM_OK);
    assert_true(g.gx[0] != h.gx[0]);
    swim_gust_free(&g);
    swim_gust_free(&h);
}

/* A step of the current at a cycle's end is the run swum to there in the
 * old current and on from that state in the new; a step inside a lobe is
 * a breakpoint: the run is the same as one whose integrator was stopped
 * there by hand (swim_sim_follow up to the step would need phi; instead
 * two runs whose steps differ by a hair agree to the tolerance). */
static void a_step_of_the_current_is_exact(void **state)
{
    (void)state;
    swim_robot r;
    swim_sim_settings s;
    test_setup_paper(&r, &s, 1e-11);
    const double w = 5.0, period = swim_gait_period(w, w);
    /* the step at the end of cycle 4 */
    swim_sim_settings a = s;
    a.current_x = 0.01;
    assert_int_equal(swim_water_add_change(&a.water, 4 * period, -0.02, 0.015), SWIM_OK);
    swim_sim sim;
    assert_int_equal(swim_sim_init(&sim, &r, A45, &a, (swim_pose){0, 0, 0}), SWIM_OK);
    assert_int_equal(test_cycles(&sim, 8, w, w), SWIM_OK);
    double with_step[SWIM_S_COUNT];
    swim_sim_state_si(&sim, with_step);
    swim_sim_free(&sim);
    /* by hand: four cycles at 0.01, then on at the new current */
    swim_sim_settings b1 = s, b2 = s;
    b1.current_x = 0.01;
    b2.current_x = -0.02;
    b2.current_y = 0.015;
    swim_sim first;
    assert_int_equal(swim_sim_init(&first, &r, A45, &b1, (swim_pose){0, 0, 0}), SWIM_OK);
    assert_int_equal(test_cycles(&first, 4, w, w), SWIM_OK);
    double by_hand[SWIM_S_COUNT];
    assert_int_equal(test_swim_on(&r, A45, &b2, &first, 4, w, w, by_hand), SWIM_OK);
    for (int i = 0; i < SWIM_S_COUNT; i++)
        assert_near(with_step[i], by_hand[i], 1e-9 * (1 + fabs(by_hand[i])));
    swim_sim_free(&first);

    /* inside a lobe: a step 1e-9 s later changes the end by about 1e-9 of
     * the jump's effect, not by a step's error */
    double end[4][SWIM_S_COUNT];
    const double later[4] = {0, 1e-9, 1e-3, 2e-3};
    for (int k = 0; k < 4; k++) {
        swim_sim_settings c = s;
        assert_int_equal(swim_water_add_change(&c.water, 3.3 * period + later[k], 0.03, 0), SWIM_OK);
        assert_int_equal(swim_sim_init(&sim, &r, A45, &c, (swim_pose){0, 0, 0}), SWIM_OK);
        assert_int_equal(test_cycles(&sim, 6, w, w), SWIM_OK);
        swim_sim_state_si(&sim, end[k]);
        swim_sim_free(&sim);
    }
    assert_near(end[0][SWIM_S_X], end[1][SWIM_S_X], 1e-9);
    assert_near(end[0][SWIM_S_Y], end[1][SWIM_S_Y], 1e-9);
    /* a ms later moves the end smoothly, by as much again the next ms (a
     * step taken where the integrator happens to stop would not) */
    double d1 = end[2][SWIM_S_X] - end[0][SWIM_S_X], d2 = end[3][SWIM_S_X] - end[2][SWIM_S_X];
    if (!(fabs(d1) > 1e-7 && fabs(d2 - d1) < 0.05 * fabs(d1)))
        fail_msg("a ms later moves the end by %g m, the next ms by %g m", d1, d2);
    /* and the current in force after it is the change's */
    swim_sim_settings c = s;
    assert_int_equal(swim_water_add_change(&c.water, 3.3 * period, 0.03, 0), SWIM_OK);
    assert_int_equal(swim_sim_init(&sim, &r, A45, &c, (swim_pose){0, 0, 0}), SWIM_OK);
    double cx, cy;
    swim_sim_current_at(&sim, 0, 0, &cx, &cy);
    assert_true(cx == 0 && cy == 0);
    assert_int_equal(test_cycles(&sim, 4, w, w), SWIM_OK);
    swim_sim_current_at(&sim, 0, 0, &cx, &cy);
    assert_true(cx == 0.03 && cy == 0);
    swim_sim_free(&sim);
    /* changes out of order are refused */
    assert_int_equal(swim_water_add_change(&c.water, 1.0, 0, 0), SWIM_ERR_INVALID);
}

/* A change after the run's end leaves every bit of it as it was. */
static void a_change_after_the_end_changes_nothing(void **state)
{
    (void)state;
    swim_robot r;
    swim_sim_settings s;
    test_setup_paper(&r, &s, 1e-10);
    s.current_y = -0.01;
    swim_sim_settings later = s;
    assert_int_equal(swim_water_add_change(&later.water, 1e5, 0.05, 0.05), SWIM_OK);
    double end[2][SWIM_S_COUNT];
    const swim_sim_settings *set[2] = {&s, &later};
    for (int k = 0; k < 2; k++) {
        swim_sim sim;
        assert_int_equal(swim_sim_init(&sim, &r, A45, set[k], (swim_pose){0.1, 0.2, 0.3}), SWIM_OK);
        assert_int_equal(test_cycles(&sim, 5, 4, 6), SWIM_OK);
        swim_sim_state_si(&sim, end[k]);
        swim_sim_free(&sim);
    }
    assert_true(memcmp(end[0], end[1], sizeof end[0]) == 0);
}

/* The current a gradient gives: (current_x, current_y) + G (x, y); a
 * solid-body vortex about the origin turns a robot at rest at (R, 0)
 * round it at the vortex's rate (it drifts with the water). */
static void a_gradient_gives_the_local_current(void **state)
{
    (void)state;
    swim_robot r;
    swim_sim_settings s;
    test_setup_paper(&r, &s, 1e-10);
    s.current_x = 0.01;
    const double g[4] = {0.1, -0.2, 0.3, 0.05};
    memcpy(s.water.gradient, g, sizeof g);
    swim_sim sim;
    assert_int_equal(swim_sim_init(&sim, &r, A45, &s, (swim_pose){0, 0, 0}), SWIM_OK);
    double cx, cy;
    swim_sim_current_at(&sim, 0.5, -1.0, &cx, &cy);
    assert_near(cx, 0.01 + 0.1 * 0.5 + 0.2, 1e-15);
    assert_near(cy, 0.3 * 0.5 - 0.05, 1e-15);
    swim_sim_free(&sim);
    /* the vortex: u = -w y, v = w x; a robot held still (phi = 0) starts
     * at rest and is carried round: after a while its speed is w R */
    swim_sim_settings v = s;
    v.current_x = 0;
    const double wz = 0.05, R = 0.4;
    const double vortex[4] = {0, -wz, wz, 0};
    memcpy(v.water.gradient, vortex, sizeof vortex);
    assert_int_equal(swim_sim_init(&sim, &r, A45, &v, (swim_pose){R, 0, 0}), SWIM_OK);
    assert_int_equal(swim_sim_follow(&sim, 40.0, 0, 0, NULL), SWIM_OK);
    double st[SWIM_S_COUNT];
    swim_sim_state_si(&sim, st);
    double radius = hypot(st[SWIM_S_X], st[SWIM_S_Y]), speed = hypot(st[SWIM_S_VX], st[SWIM_S_VY]);
    double angle = atan2(st[SWIM_S_Y], st[SWIM_S_X]);
    assert_true(angle > 0.5 * wz * 40 && angle < wz * 40); /* lagging the water a little */
    assert_near(speed / (wz * radius), 1.0, 0.1);
    swim_sim_free(&sim);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(the_gust_has_its_variance_and_correlation_time),
        cmocka_unit_test(a_step_of_the_current_is_exact),
        cmocka_unit_test(a_change_after_the_end_changes_nothing),
        cmocka_unit_test(a_gradient_gives_the_local_current),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
