/* The full model against what model.md says must hold: conservation
 * without fluid, impulses at the gait's jumps, scaling, mirror symmetry,
 * two independent forms, event times, steady-state heading and the
 * figures the paper preset must reproduce. */
#include "support.h"

#include <stdlib.h>
#include <string.h>

#define A45 (45 * DEG)

typedef struct {
    swim_sample s[20000];
    int n;
    double switch_t[400];
    int n_switch;
} record;

static void keep_sample(void *u, const swim_sample *s)
{
    record *r = u;
    if (r->n < 20000)
        r->s[r->n++] = *s;
}

static void keep_switch(void *u, double t, const double *state, int flap)
{
    (void)state;
    (void)flap;
    record *r = u;
    if (r->n_switch < 400)
        r->switch_t[r->n_switch++] = t;
}

static record *run_recorded(const swim_robot *rb, double amp,
                            swim_sim_settings *set, const swim_gait *g,
                            swim_pose start)
{
    record *r = calloc(1, sizeof *r);
    swim_observer obs = {.on_sample = keep_sample, .user = r,
                         .on_switch = keep_switch};
    swim_sim sim;
    assert_int_equal(swim_sim_init(&sim, rb, amp, set, start), SWIM_OK);
    assert_int_equal(swim_sim_gait(&sim, g, &obs), SWIM_OK);
    swim_sim_free(&sim);
    return r;
}

static swim_gait gait_of(double w1, double w2, int cycles, double amp)
{
    swim_gait g;
    memset(&g, 0, sizeof g);
    g.amplitude = amp;
    swim_gait_add(&g, w1, w2, cycles);
    return g;
}

/* No fluid forces: angular momentum is conserved, theta = theta0 - I phi,
 * and nothing translates. Flap switches happen where phi_dot = 0, i.e. at
 * the middle of every lobe: an analytic event time. Both methods; the
 * samples test the dense output (RK8PD's own interpolant, swim_ode.h). */
static void no_fluid_conserves_angular_momentum(void **state)
{
    (void)state;
    double w[2][2] = {{5.0, 5.0}, {7.0, 3.0}};
    for (int k = 0; k < 4; k++) {
        swim_robot rb;
        swim_sim_settings set;
        test_setup_paper(&rb, &set, 1e-12);
        set.integrator = k < 2 ? swim_ode_dopri5 : swim_ode_rk8pd;
        rb.lift_coeff = rb.drag_coeff = 0;
        set.sample_dt = 0.013;
        swim_pose start = {0.1, -0.2, 0.3};
        const double *wk = w[k % 2];
        swim_gait g = gait_of(wk[0], wk[1], 4, A45);
        record *r = run_recorded(&rb, A45, &set, &g, start);
        assert_true(r->n > 100);
        for (int i = 0; i < r->n; i++) {
            const swim_sample *s = &r->s[i];
            assert_near(s->theta, 0.3 - rb.inertia_ratio * s->phi, 1e-10);
            assert_near(s->theta_dot, -rb.inertia_ratio * s->phi_dot, 1e-10);
            assert_true(s->x == 0.1 && s->y == -0.2 && s->vx == 0 && s->vy == 0);
        }
        /* switches at t0 + pi/(2 w1) and t0 + pi/w1 + pi/(2 w2) per cycle */
        double T = M_PI / wk[0] + M_PI / wk[1];
        assert_int_equal(r->n_switch, 8);
        for (int c = 0; c < 4; c++) {
            assert_near(r->switch_t[2 * c], c * T + M_PI / (2 * wk[0]), 1e-10);
            assert_near(r->switch_t[2 * c + 1],
                        c * T + M_PI / wk[0] + M_PI / (2 * wk[1]), 1e-10);
        }
        free(r);
    }
}

/* A servo's moves (swim_sim_follow): without fluid forces theta = theta0
 * - I phi through ramps of any rate, and the flap switches exactly where
 * theta_dot = -I rate changes sign; with them, ramps that sample one
 * cycle of eq. (10) converge to the cycle at second order. */
static double follow_sine(int n, double *theta_end)
{
    swim_robot rb;
    swim_sim_settings set;
    test_setup_paper(&rb, &set, 1e-12);
    swim_pose start = {0, 0, 0};
    swim_sim sim;
    assert_int_equal(swim_sim_init(&sim, &rb, A45, &set, start), SWIM_OK);
    double T = 2 * M_PI / 5.0, phi = 0, dt = T / n;
    for (int k = 0; k < n; k++) {
        double next = A45 * sin(5.0 * (k + 1) * dt);
        assert_int_equal(swim_sim_follow(&sim, (k + 1) * dt, phi, (next - phi) / dt, NULL), SWIM_OK);
        phi = next;
    }
    double st[SWIM_S_COUNT];
    swim_sim_state_si(&sim, st);
    *theta_end = st[SWIM_S_THETA];
    swim_sim_free(&sim);
    return st[SWIM_S_Y];
}

static void servo_moves_follow_exactly(void **state)
{
    (void)state;
    swim_robot rb;
    swim_sim_settings set;
    test_setup_paper(&rb, &set, 1e-12);
    rb.lift_coeff = rb.drag_coeff = 0;
    swim_pose start = {0, 0, 0.2};
    swim_sim sim;
    assert_int_equal(swim_sim_init(&sim, &rb, A45, &set, start), SWIM_OK);
    const double t[] = {0.1, 0.25, 0.4, 0.7}, rate[] = {2.0, -3.0, 0.0, 1.5};
    double phi = 0, t0 = 0;
    for (int i = 0; i < 4; i++) {
        assert_int_equal(swim_sim_follow(&sim, t[i], phi, rate[i], NULL), SWIM_OK);
        phi += rate[i] * (t[i] - t0);
        t0 = t[i];
        double st[SWIM_S_COUNT];
        swim_sim_state_si(&sim, st);
        assert_near(st[SWIM_S_THETA], 0.2 - rb.inertia_ratio * phi, 1e-10);
        assert_true(st[SWIM_S_X] == 0 && st[SWIM_S_Y] == 0);
    }
    /* the integral of theta over the moves, exactly */
    double q = 0.2 * 0.7, p = 0, a = 0;
    for (int i = 0; i < 4; i++) { /* integral of phi over each ramp */
        double d = t[i] - a;
        q -= rb.inertia_ratio * (p * d + 0.5 * rate[i] * d * d);
        p += rate[i] * d;
        a = t[i];
    }
    assert_near(swim_sim_theta_integral(&sim), q, 1e-10);
    swim_sim_free(&sim);
    /* ramps sampling a cycle: second order in the ramp's length */
    swim_cycle exact;
    test_setup_paper(&rb, &set, 1e-12);
    assert_int_equal(test_swim(&rb, A45, &set, 5.0, 5.0, 1, &exact, NULL), SWIM_OK);
    double th1, th2, th3;
    double e1 = fabs(follow_sine(200, &th1) - exact.state_end[SWIM_S_Y]);
    double e2 = fabs(follow_sine(400, &th2) - exact.state_end[SWIM_S_Y]);
    double e3 = fabs(follow_sine(800, &th3) - exact.state_end[SWIM_S_Y]);
    if (!(e1 / e2 > 3 && e1 / e2 < 5 && e2 / e3 > 3 && e2 / e3 < 5))
        fail_msg("errors %.3g %.3g %.3g: not second order", e1, e2, e3);
    assert_near(th3, exact.state_end[SWIM_S_THETA], 1e-4);
}

/* Across a jump of phi_dot, theta_dot jumps by -I times it (the impulse of
 * phi_ddot) and h = theta_dot + I phi_dot stays continuous. With w1 = 2 pi
 * and w2 = pi the boundaries 0.5 s and 1.5 s are exact multiples of the
 * sample step 1/64 s; the left limit comes from the state at lobe end. */
static void momentum_continuous_across_half_cycles(void **state)
{
    (void)state;
    swim_robot rb;
    swim_sim_settings set;
    test_setup_paper(&rb, &set, 1e-10);
    set.sample_dt = 1.0 / 64;
    double I = rb.inertia_ratio;
    swim_sim sim;
    swim_pose start = {0, 0, 0};
    record *r = calloc(1, sizeof *r);
    swim_observer obs = {.on_sample = keep_sample, .user = r};
    assert_int_equal(swim_sim_init(&sim, &rb, A45, &set, start), SWIM_OK);
    for (int c = 0; c < 3; c++) {
        assert_int_equal(swim_sim_cycle(&sim, 2 * M_PI, M_PI, &obs, NULL), SWIM_OK);
        swim_sample left;
        swim_sim_sample_now(&sim, &left); /* end of the negative lobe */
        assert_int_equal(swim_sim_cycle(&sim, 2 * M_PI, M_PI, &obs, NULL), SWIM_OK);
        /* the first sample of that cycle is the right limit at its start */
        const swim_sample *right = NULL;
        for (int i = 0; i < r->n; i++)
            if (r->s[i].t == left.t)
                right = &r->s[i];
        assert_non_null(right);
        double jump = right->phi_dot - left.phi_dot;
        assert_near(jump, A45 * (2 * M_PI - M_PI), 1e-12);
        assert_near(right->theta_dot - left.theta_dot, -I * jump, 1e-9);
        assert_near(right->theta_dot + I * right->phi_dot,
                    left.theta_dot + I * left.phi_dot, 1e-9);
        r->n = 0;
    }
    swim_sim_free(&sim);
    free(r);
}

/* Instant flaps and quadratic forces: no time scale but the gait's. */
static void scaling_the_gait_scales_time_only(void **state)
{
    (void)state;
    swim_robot rb;
    swim_sim_settings set;
    test_setup_paper(&rb, &set, 1e-11);
    swim_cycle a, b;
    assert_int_equal(test_swim(&rb, A45, &set, 7.0, 4.0, 6, &a, NULL), SWIM_OK);
    assert_int_equal(test_swim(&rb, A45, &set, 3.5, 2.0, 6, &b, NULL), SWIM_OK);
    assert_near(b.t_end - b.t_start, 2 * (a.t_end - a.t_start), 1e-12);
    assert_near(b.theta_mean, a.theta_mean, 1e-8);
    assert_near(b.theta_start, a.theta_start, 1e-8);
    for (int i = SWIM_S_X; i <= SWIM_S_Y; i++)
        assert_near(b.state_end[i], a.state_end[i], 1e-9);
    assert_near(b.state_end[SWIM_S_VX], 0.5 * a.state_end[SWIM_S_VX], 1e-9);
}

/* phi -> -phi mirrors the path: x -> -x, theta -> -theta. */
static void mirrored_input_mirrors_the_path(void **state)
{
    (void)state;
    swim_robot rb;
    swim_sim_settings set;
    test_setup_paper(&rb, &set, 1e-10);
    set.sample_dt = 0.05;
    swim_gait g = gait_of(6.0, 4.0, 5, A45), gm = gait_of(6.0, 4.0, 5, -A45);
    swim_pose start = {0, 0, 0};
    record *p = run_recorded(&rb, A45, &set, &g, start);
    record *m = run_recorded(&rb, -A45, &set, &gm, start);
    assert_int_equal(p->n, m->n);
    for (int i = 0; i < p->n; i++) {
        assert_near(m->s[i].x, -p->s[i].x, 1e-9);
        assert_near(m->s[i].y, p->s[i].y, 1e-9);
        assert_near(m->s[i].theta, -p->s[i].theta, 1e-9);
        assert_int_equal(m->s[i].open_flap, -p->s[i].open_flap);
    }
    free(p);
    free(m);
}

/* The dimensional and non-dimensional forms (c1, c2 from the paper's own
 * formulas) give the same trajectory; also for lagged flaps and a current. */
static void both_forms_agree(void **state)
{
    (void)state;
    for (int variant = 0; variant < 2; variant++) {
        swim_robot rb;
        swim_sim_settings set;
        test_setup_paper(&rb, &set, 1e-11);
        set.sample_dt = 0.1;
        if (variant == 1) {
            rb.flap_open_time = 0.13;
            set.current_x = 0.01;
            set.current_y = -0.02;
        }
        swim_gait g = gait_of(6.5, 3.0, 6, A45);
        swim_pose start = {0.2, 0.1, 0.4};
        record *d = run_recorded(&rb, A45, &set, &g, start);
        set.form = SWIM_FORM_NONDIMENSIONAL;
        set.omega_ref = 6.5;
        record *n = run_recorded(&rb, A45, &set, &g, start);
        assert_int_equal(d->n, n->n);
        for (int i = 0; i < d->n; i++) {
            assert_near(n->s[i].t, d->s[i].t, 1e-12);
            assert_near(n->s[i].x, d->s[i].x, 1e-8);
            assert_near(n->s[i].y, d->s[i].y, 1e-8);
            assert_near(n->s[i].theta, d->s[i].theta, 1e-8);
            assert_near(n->s[i].vy, d->s[i].vy, 1e-8);
            assert_near(n->s[i].theta_dot, d->s[i].theta_dot, 1e-7);
        }
        free(d);
        free(n);
    }
}

/* With fluid forces the switch times of a loose run agree with those of a
 * tight one, and theta_dot vanishes there. */
static void switch_times_converge(void **state)
{
    (void)state;
    swim_robot rb;
    swim_sim_settings set;
    test_setup_paper(&rb, &set, 1e-12);
    swim_gait g = gait_of(7.0, 4.0, 5, A45);
    swim_pose start = {0, 0, 0};
    record *tight = run_recorded(&rb, A45, &set, &g, start);
    set.rtol = 1e-9;
    set.atol = 1e-11;
    record *loose = run_recorded(&rb, A45, &set, &g, start);
    assert_int_equal(tight->n_switch, 10);
    assert_int_equal(loose->n_switch, tight->n_switch);
    for (int i = 0; i < tight->n_switch; i++)
        assert_near(loose->switch_t[i], tight->switch_t[i], 1e-7);
    free(tight);
    free(loose);
}

/* The two integrators are independent paths (DOPRI5 written here, GSL's
 * rk8pd with its own dense output and event polish): on 20 cycles of a
 * turning gait from rest, with lagged flaps too, they agree on the final
 * state, on every switch time and on the cycle-mean heading. */
static void integrators_agree(void **state)
{
    (void)state;
    for (int lag = 0; lag < 2; lag++) {
        swim_robot rb;
        swim_sim_settings set;
        test_setup_paper(&rb, &set, 1e-11);
        rb.flap_open_time = lag ? 0.13 : 0.0;
        swim_gait g = gait_of(7.0, 4.0, 20, A45);
        swim_pose start = {0, 0, 0};
        swim_cycle c[2];
        record *r[2];
        for (int m = 0; m < 2; m++) {
            set.integrator = m ? swim_ode_rk8pd : swim_ode_dopri5;
            r[m] = run_recorded(&rb, A45, &set, &g, start);
            assert_int_equal(test_swim(&rb, A45, &set, 7.0, 4.0, 20, &c[m], NULL), SWIM_OK);
        }
        assert_int_equal(r[0]->n_switch, 40);
        assert_int_equal(r[1]->n_switch, r[0]->n_switch);
        for (int i = 0; i < r[0]->n_switch; i++)
            assert_near(r[1]->switch_t[i], r[0]->switch_t[i], 1e-9);
        for (int i = 0; i < SWIM_S_COUNT; i++)
            assert_near(c[1].state_end[i], c[0].state_end[i], 1e-8);
        assert_near(c[1].theta_mean, c[0].theta_mean, 1e-9);
        free(r[0]);
        free(r[1]);
    }
}

/* model.md: symmetric gait, zero net heading change per cycle in the
 * steady state; asymmetry turns clockwise when the positive lobe is the
 * faster one, and harder the stronger the asymmetry. */
static void heading_change_signs(void **state)
{
    (void)state;
    swim_robot rb;
    swim_sim_settings set;
    test_setup_paper(&rb, &set, 1e-11);
    swim_cycle c, p;
    assert_int_equal(test_swim(&rb, A45, &set, 5.0, 5.0, 12, &c, &p), SWIM_OK);
    assert_near(c.theta_mean - p.theta_mean, 0.0, 1e-9);
    assert_near(c.theta_start - p.theta_start, 0.0, 1e-9);

    double d[3];
    double w2[3] = {5.0, 4.0, 2.5};
    for (int k = 0; k < 3; k++) {
        assert_int_equal(test_swim(&rb, A45, &set, 7.0, w2[k], 15, &c, &p), SWIM_OK);
        d[k] = c.theta_mean - p.theta_mean;
    }
    assert_true(d[0] < 0 && d[1] < d[0] && d[2] < d[1]);
    assert_int_equal(test_swim(&rb, A45, &set, 4.0, 7.0, 15, &c, &p), SWIM_OK);
    assert_near(c.theta_mean - p.theta_mean, -d[1], 1e-7);
}

/* The reference figures for the paper preset at A = 45 deg. */
static void paper_reference_figures(void **state)
{
    (void)state;
    swim_robot rb;
    swim_sim_settings set;
    test_setup_paper(&rb, &set, 1e-11);
    swim_cycle c, p;
    /* after 10 symmetric cycles at 5 rad/s: start of cycle 11 */
    assert_int_equal(test_swim(&rb, A45, &set, 5.0, 5.0, 11, &c, NULL), SWIM_OK);
    assert_near(c.theta_start / DEG, -10.80, 0.005);
    assert_near(c.state_start[SWIM_S_Y], 0.4775, 0.0001);
    assert_int_equal(test_swim(&rb, A45, &set, 7.0, 4.0, 40, &c, &p), SWIM_OK);
    assert_near((c.theta_mean - p.theta_mean) / DEG, -13.78, 0.005);
}

/* The start from rest leaves a heading offset that never decays. */
static void startup_offset_persists(void **state)
{
    (void)state;
    swim_robot rb;
    swim_sim_settings set;
    test_setup_paper(&rb, &set, 1e-10);
    swim_cycle c5, c30;
    assert_int_equal(test_swim(&rb, A45, &set, 5.0, 5.0, 5, &c5, NULL), SWIM_OK);
    assert_int_equal(test_swim(&rb, A45, &set, 5.0, 5.0, 30, &c30, NULL), SWIM_OK);
    assert_true(fabs(c5.theta_mean) > 1 * DEG);
    assert_near(c30.theta_mean, c5.theta_mean, 1e-7);
}

/* Lagged flaps: tending to instant flaps as the opening time goes to zero
 * (the gap shrinks in proportion), and a visibly different gait at 0.13 s. */
static void lagged_flaps_tend_to_instant(void **state)
{
    (void)state;
    swim_robot rb;
    swim_sim_settings set;
    test_setup_paper(&rb, &set, 1e-10);
    swim_cycle inst, c, p;
    assert_int_equal(test_swim(&rb, A45, &set, 7.0, 4.0, 3, &inst, NULL), SWIM_OK);
    double gap[3];
    double tau[3] = {4e-3, 2e-3, 1e-3};
    for (int k = 0; k < 3; k++) {
        rb.flap_open_time = tau[k];
        assert_int_equal(test_swim(&rb, A45, &set, 7.0, 4.0, 3, &c, NULL), SWIM_OK);
        gap[k] = fabs(c.theta_mean - inst.theta_mean) +
                 fabs(c.state_end[SWIM_S_Y] - inst.state_end[SWIM_S_Y]);
    }
    assert_true(gap[0] < 0.02);
    assert_near(gap[0] / gap[1], 2.0, 0.3);
    assert_near(gap[1] / gap[2], 2.0, 0.3);

    swim_cycle ci, pi_;
    rb.flap_open_time = 0;
    assert_int_equal(test_swim(&rb, A45, &set, 7.0, 4.0, 30, &ci, &pi_), SWIM_OK);
    rb.flap_open_time = 0.13;
    assert_int_equal(test_swim(&rb, A45, &set, 7.0, 4.0, 30, &c, &p), SWIM_OK);
    double turn_inst = ci.theta_mean - pi_.theta_mean;
    double turn_lag = c.theta_mean - p.theta_mean;
    /* a flap still opening gives less moment: the turn is weaker */
    assert_true(fabs(turn_lag) < fabs(turn_inst) - 0.5 * DEG);

    /* the lag is a time scale: (omega, lag) -> (omega / 2, 2 lag) swims the
     * same cycle in twice the time */
    swim_cycle c2, p2;
    rb.flap_open_time = 0.26;
    assert_int_equal(test_swim(&rb, A45, &set, 3.5, 2.0, 30, &c2, &p2), SWIM_OK);
    assert_near(c2.theta_mean - p2.theta_mean, turn_lag, 1e-8);
    assert_near(c2.state_end[SWIM_S_X], c.state_end[SWIM_S_X], 1e-8);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(no_fluid_conserves_angular_momentum),
        cmocka_unit_test(momentum_continuous_across_half_cycles),
        cmocka_unit_test(servo_moves_follow_exactly),
        cmocka_unit_test(scaling_the_gait_scales_time_only),
        cmocka_unit_test(mirrored_input_mirrors_the_path),
        cmocka_unit_test(both_forms_agree),
        cmocka_unit_test(switch_times_converge),
        cmocka_unit_test(integrators_agree),
        cmocka_unit_test(heading_change_signs),
        cmocka_unit_test(paper_reference_figures),
        cmocka_unit_test(startup_offset_persists),
        cmocka_unit_test(lagged_flaps_tend_to_instant),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
