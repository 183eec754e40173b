/* A robot that changes as it swims ([plant] change): a step of its keys at
 * a cycle's end is the run swum to there as the old robot and on from that
 * state as the new; inside a lobe it is a breakpoint (two runs whose steps
 * differ by a hair agree to the tolerance); the outer body's spin does not
 * jump when the inertia ratio does; a reset swims the first robot again;
 * and the text "T KEY VALUE" is read in the key's unit, or refused. */
#include "support.h"

#include <stdio.h>
#include <string.h>

#include "swim_robot_change.h"

#define A45 (45 * DEG)

static void add(swim_sim_settings *s, const char *text)
{
    char why[300];
    if (swim_robot_change_parse(&s->robot_changes, text, why, sizeof why) != SWIM_OK)
        fail_msg("%s: %s", text, why);
}

static void a_step_at_a_cycle_end_is_the_new_robot_from_there(void **state)
{
    (void)state;
    swim_robot r;
    swim_sim_settings s;
    test_setup_paper(&r, &s, 1e-11);
    const double w1 = 4.5, w2 = 6.0, period = swim_gait_period(w1, w2);
    char text[100];
    swim_sim_settings a = s;
    snprintf(text, sizeof text, "%.17g lift_coeff 0.8", 4 * period);
    add(&a, text);
    snprintf(text, sizeof text, "%.17g drag_coeff 1.3", 4 * period);
    add(&a, text);
    swim_sim sim;
    assert_int_equal(swim_sim_init(&sim, &r, A45, &a, (swim_pose){0, 0, 0}), SWIM_OK);
    assert_int_equal(test_cycles(&sim, 8, w1, w2), SWIM_OK);
    double with_step[SWIM_S_COUNT];
    swim_sim_state_si(&sim, with_step);
    swim_sim_free(&sim);

    swim_robot worn = r;
    worn.lift_coeff = 0.8;
    worn.drag_coeff = 1.3;
    swim_sim first;
    assert_int_equal(swim_sim_init(&first, &r, A45, &s, (swim_pose){0, 0, 0}), SWIM_OK);
    assert_int_equal(test_cycles(&first, 4, w1, w2), SWIM_OK);
    double by_hand[SWIM_S_COUNT];
    assert_int_equal(test_swim_on(&worn, A45, &s, &first, 4, w1, w2, by_hand), SWIM_OK);
    for (int i = 0; i < SWIM_S_COUNT; i++)
        assert_near(with_step[i], by_hand[i], 1e-9 * (1 + fabs(by_hand[i])));
    /* and the old robot on would be somewhere else */
    assert_int_equal(test_cycles(&first, 4, w1, w2), SWIM_OK);
    double unchanged[SWIM_S_COUNT];
    swim_sim_state_si(&first, unchanged);
    assert_true(fabs(unchanged[SWIM_S_Y] - by_hand[SWIM_S_Y]) > 1e-3);
    swim_sim_free(&first);
}

static void a_step_inside_a_lobe_is_a_breakpoint(void **state)
{
    (void)state;
    swim_robot r;
    swim_sim_settings s;
    test_setup_paper(&r, &s, 1e-11);
    const double w = 5.0, period = swim_gait_period(w, w);
    double end[4][SWIM_S_COUNT];
    const double later[4] = {0, 1e-9, 1e-3, 2e-3};
    for (int k = 0; k < 4; k++) {
        swim_sim_settings c = s;
        char text[100];
        snprintf(text, sizeof text, "%.17g lift_coeff 0.6", 3.3 * period + later[k]);
        add(&c, text);
        swim_sim sim;
        assert_int_equal(swim_sim_init(&sim, &r, A45, &c, (swim_pose){0, 0, 0}), SWIM_OK);
        assert_int_equal(test_cycles(&sim, 6, w, w), SWIM_OK);
        swim_sim_state_si(&sim, end[k]);
        swim_sim_free(&sim);
    }
    assert_near(end[0][SWIM_S_X], end[1][SWIM_S_X], 1e-9);
    assert_near(end[0][SWIM_S_Y], end[1][SWIM_S_Y], 1e-9);
    assert_near(end[0][SWIM_S_THETA], end[1][SWIM_S_THETA], 1e-9);
    /* a ms later moves the end smoothly: by as much again for the next ms
     * (a step taken where the integrator happens to stop would not move it
     * at all, or jump) */
    double d1 = end[2][SWIM_S_Y] - end[0][SWIM_S_Y], d2 = end[3][SWIM_S_Y] - end[2][SWIM_S_Y];
    if (!(fabs(d1) > 1e-7 && fabs(d2 - d1) < 0.05 * fabs(d1)))
        fail_msg("a ms later moves the end by %g m, the next ms by %g m", d1, d2);
}

/* theta_dot sampled every ms around a step of inertia_ratio 0.74 -> 0.6
 * inside a lobe, where phi_dot is about A w: the largest change from one
 * sample to the next is that of a smooth signal, not the jump of about
 * 0.14 A w = 0.55 rad/s that keeping h would make. */
typedef struct {
    double t0, t1, last, max_jump;
    int have;
} spin_watch;

static void watch_spin(void *user, const swim_sample *s)
{
    spin_watch *w = user;
    if (s->t < w->t0 || s->t > w->t1)
        return;
    if (w->have && fabs(s->theta_dot - w->last) > w->max_jump)
        w->max_jump = fabs(s->theta_dot - w->last);
    w->last = s->theta_dot;
    w->have = 1;
}

static void the_spin_does_not_jump_with_the_inertia(void **state)
{
    (void)state;
    swim_robot r;
    swim_sim_settings s;
    test_setup_paper(&r, &s, 1e-10);
    s.sample_dt = 1e-3;
    const double w = 5.0, period = swim_gait_period(w, w);
    const double t_step = 3 * period + 0.02; /* just after a lobe's start: phi_dot near A w */
    char text[100];
    snprintf(text, sizeof text, "%.17g inertia_ratio 0.6", t_step);
    add(&s, text);
    spin_watch watch = {t_step - 0.05, t_step + 0.05, 0, 0, 0};
    swim_observer obs = {watch_spin, NULL, &watch, NULL};
    swim_sim sim;
    assert_int_equal(swim_sim_init(&sim, &r, A45, &s, (swim_pose){0, 0, 0}), SWIM_OK);
    for (int k = 0; k < 5; k++)
        assert_int_equal(swim_sim_cycle(&sim, w, w, &obs, NULL), SWIM_OK);
    assert_true(watch.have);
    if (!(watch.max_jump < 0.1))
        fail_msg("theta_dot jumps by %g rad/s in a ms", watch.max_jump);
    assert_true(sim.rhs.inertia_ratio == 0.6);
    swim_sim_free(&sim);
}

/* A reset swims the robot as it was at the start, bit for bit; a change at
 * 0 is the robot it starts as; one after the run's end changes nothing. */
static void a_reset_swims_the_first_robot_again(void **state)
{
    (void)state;
    swim_robot r;
    swim_sim_settings s;
    test_setup_paper(&r, &s, 1e-10);
    swim_sim_settings c = s;
    add(&c, "2 lift_coeff 0.7");
    add(&c, "2 flap_open_deg 25");
    double end[2][SWIM_S_COUNT];
    swim_sim sim;
    assert_int_equal(swim_sim_init(&sim, &r, A45, &c, (swim_pose){0, 0, 0}), SWIM_OK);
    for (int k = 0; k < 2; k++) {
        if (k)
            swim_sim_reset(&sim, (swim_pose){0, 0, 0});
        assert_int_equal(test_cycles(&sim, 6, 5, 5), SWIM_OK);
        swim_sim_state_si(&sim, end[k]);
    }
    assert_true(memcmp(end[0], end[1], sizeof end[0]) == 0);
    assert_near(sim.robot.flap_open, 25 * DEG, 1e-15);
    swim_sim_free(&sim);

    swim_robot light = r;
    light.lift_coeff = 0.7;
    swim_sim_settings at0 = s, later = s;
    add(&at0, "0 lift_coeff 0.7");
    add(&later, "1e5 lift_coeff 0.7");
    const swim_robot *robots[4] = {&light, &r, &r, &r};
    const swim_sim_settings *sets[4] = {&s, &at0, &s, &later};
    double ends[4][SWIM_S_COUNT];
    for (int k = 0; k < 4; k++) {
        assert_int_equal(swim_sim_init(&sim, robots[k], A45, sets[k], (swim_pose){0, 0, 0}),
                         SWIM_OK);
        assert_int_equal(test_cycles(&sim, 5, 4, 6), SWIM_OK);
        swim_sim_state_si(&sim, ends[k]);
        swim_sim_free(&sim);
    }
    assert_true(memcmp(ends[0], ends[1], sizeof ends[0]) == 0);
    assert_true(memcmp(ends[2], ends[3], sizeof ends[0]) == 0);
    /* the non-dimensional form's units are the robot's: refused */
    s.form = SWIM_FORM_NONDIMENSIONAL;
    add(&s, "3 lift_coeff 0.7");
    assert_int_equal(swim_sim_init(&sim, &r, A45, &s, (swim_pose){0, 0, 0}), SWIM_ERR_INVALID);
    swim_sim_free(&sim);
}

static void the_text_is_read_in_the_keys_unit(void **state)
{
    (void)state;
    swim_robot_changes c;
    memset(&c, 0, sizeof c);
    char why[300];
    assert_int_equal(swim_robot_change_parse(&c, "10 flap_open_deg 15", why, sizeof why), SWIM_OK);
    assert_int_equal(c.n, 1);
    assert_near(c.change[0].value, 15 * DEG, 1e-15);
    assert_true(c.change[0].t == 10);
    swim_robot r;
    swim_robot_preset("paper", &r);
    swim_robot_changed_at(&c, 9.99, &r);
    assert_near(r.flap_open, 20 * DEG, 1e-15);
    swim_robot_changed_at(&c, 10, &r);
    assert_near(r.flap_open, 15 * DEG, 1e-15);
    const struct {
        const char *text, *says;
    } bad[] = {
        {"10 lift_coeff", "is not 'T KEY VALUE'"},
        {"10 lift_coeff 1 2", "is not 'T KEY VALUE'"},
        {"ten lift_coeff 1", "is not 'T KEY VALUE'"},
        {"-1 lift_coeff 1", "is not in 0..1e6"},
        {"10 lift 1", "'lift' is not a robot key (mass,"},
        {"10 flap_open_time 0.1", "flap_open_time cannot change"},
        {"10 mass -1", "mass = -1: -1 is out of range"},
        {"10 lift_coeff nan", "is not 'T KEY VALUE'"},
        {"5 lift_coeff 1", "before the change before (at 10 s)"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        why[0] = 0;
        assert_int_equal(swim_robot_change_parse(&c, bad[i].text, why, sizeof why),
                         SWIM_ERR_INVALID);
        if (!strstr(why, bad[i].says))
            fail_msg("'%s': %s", bad[i].text, why);
    }
    assert_int_equal(c.n, 1);
    while (c.n < SWIM_ROBOT_MAX_CHANGES)
        assert_int_equal(swim_robot_change_parse(&c, "11 mass 1", why, sizeof why), SWIM_OK);
    assert_int_equal(swim_robot_change_parse(&c, "11 mass 1", why, sizeof why), SWIM_ERR_INVALID);
    assert_non_null(strstr(why, "more than 32 changes"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(a_step_at_a_cycle_end_is_the_new_robot_from_there),
        cmocka_unit_test(a_step_inside_a_lobe_is_a_breakpoint),
        cmocka_unit_test(the_spin_does_not_jump_with_the_inertia),
        cmocka_unit_test(a_reset_swims_the_first_robot_again),
        cmocka_unit_test(the_text_is_read_in_the_keys_unit),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
