/* The estimator against the full model: a known current and a known turn
 * scale are recovered, heading noise does not make it diverge, and the
 * filter alone gives back what its measurement model was fed. */
#include "support.h"

#include <stdlib.h>
#include <string.h>

#include "swim_estimator.h"
#include "swim_rng.h"

#define A45 (45 * DEG)

static swim_map map;
static swim_robot paper;

static int setup(void **state)
{
    (void)state;
    return test_paper_map(&paper, 21, 9, &map) != SWIM_OK;
}

static int teardown(void **state)
{
    (void)state;
    swim_map_free(&map);
    return 0;
}

/* A gait sequence that turns both ways and changes its speed, as a course
 * does: cruise for the first cycles, then turns of 2 rad/s of asymmetry
 * held for about ten cycles each way. */
static void gait_of(int k, double *w1, double *w2)
{
    double cruise = 5.0, a = k < 3 ? 0 : sin(0.3 * k) > 0 ? 2.0 : -2.0;
    double s = k < 3 ? 0 : 0.6 * cos(0.4 * k);
    *w1 = cruise + s + 0.5 * a;
    *w2 = cruise + s - 0.5 * a;
}

/* What a run measures: the cycle-mean heading (times a sensor gain, plus
 * Gaussian noise) and the position at the cycle's end. */
typedef struct {
    double current_x, current_y;
    double heading_gain;
    double noise; /* rad */
    int cycles;
    double gradient[4]; /* 1/s: the water's, about the origin */
} water;

/* Swims the full model `w->cycles` cycles of gait_of with the tracker
 * following; the tracker's estimate at the end, and where it ended (end,
 * may be NULL). */
static swim_estimate swim_and_estimate_at(const water *w, const swim_estimator_settings *es,
                                          double *end)
{
    swim_sim_settings ss;
    swim_sim_settings_default(&ss);
    ss.sample_dt = 0;
    ss.current_x = w->current_x;
    ss.current_y = w->current_y;
    memcpy(ss.water.gradient, w->gradient, sizeof w->gradient);
    swim_sim sim;
    swim_pose o = {0, 0, 0};
    assert_int_equal(swim_sim_init(&sim, &paper, A45, &ss, o), SWIM_OK);
    swim_belief t;
    swim_belief_init(&t, &map, es);
    swim_belief_reset(&t, 0, 0, 0);
    swim_rng rng;
    swim_rng_seed(&rng, 3);
    for (int k = 0; k < w->cycles; k++) {
        double w1, w2;
        gait_of(k, &w1, &w2);
        swim_belief_swim(&t, w1, w2);
        swim_cycle c;
        assert_int_equal(swim_sim_cycle(&sim, w1, w2, NULL, &c), SWIM_OK);
        double heading = w->heading_gain * c.theta_mean + w->noise * swim_rng_gaussian(&rng);
        swim_belief_observe(&t, heading, c.state_end[SWIM_S_X], c.state_end[SWIM_S_Y]);
        for (int i = 0; i < SWIM_EST_N; i++)
            assert_true(isfinite(t.est.sigma[i]));
        if (end) {
            end[0] = c.state_end[SWIM_S_X];
            end[1] = c.state_end[SWIM_S_Y];
        }
    }
    swim_sim_free(&sim);
    return t.est;
}

static swim_estimate swim_and_estimate(const water *w, const swim_estimator_settings *es)
{
    return swim_and_estimate_at(w, es, NULL);
}

/* A current of 0.02 m/s (a third of the cruise speed), from the first
 * cycle: within 5 % after 15 cycles, each way and across, with the water
 * taken as uniform (the default); within 7 % with a gradient
 * (gradient_sigma = 0.01: its freedom costs, 6.2 % against 2.0 % along the
 * heading, where a gradient along the way looks like the current). */
static void a_constant_current_is_recovered(void **state)
{
    (void)state;
    swim_estimator_settings es;
    swim_estimator_settings_default(&es);
    double dirs[] = {0, 0.5 * M_PI, M_PI, -2.2};
    for (int uniform = 0; uniform < 2; uniform++) {
        es.gradient_sigma = uniform ? 0 : 0.01;
        for (int i = 0; i < 4; i++) {
            water w = {0.02 * cos(dirs[i]), 0.02 * sin(dirs[i]), 1.0, 0, 15, {0}};
            swim_estimate e = swim_and_estimate(&w, &es);
            double miss = hypot(e.current_x - w.current_x, e.current_y - w.current_y);
            if (!(miss <= (uniform ? 0.05 : 0.07) * 0.02))
                fail_msg("current (%.4f, %.4f): estimated (%.4f, %.4f), off by %.1f %%",
                         w.current_x, w.current_y, e.current_x, e.current_y,
                         100 * miss / 0.02);
        }
    }
}

/* A robot that turns 1.1 or 0.8 times what the map says (seen through a
 * heading sensor of that gain, which scales every heading increment and
 * nothing else the map predicts): within 3 % after 15 cycles. */
static void a_turn_scale_is_recovered(void **state)
{
    (void)state;
    swim_estimator_settings es;
    swim_estimator_settings_default(&es);
    double gains[] = {1.1, 0.8};
    for (int i = 0; i < 2; i++) {
        water w = {0, 0, gains[i], 0, 15, {0}};
        swim_estimate e = swim_and_estimate(&w, &es);
        if (!(fabs(e.turn_scale - gains[i]) <= 0.03 * gains[i]))
            fail_msg("turn scale %.2f: estimated %.4f", gains[i], e.turn_scale);
    }
}

/* A shear (dux/dy = 0.015 1/s, the current along x growing as the robot
 * swims up y) over 60 cycles: the current at the robot within 3 mm/s of
 * the water's there, the gradient's dux/dy learnt to within a third, and
 * the speed scale within 5 % of 1, where the filter without a gradient
 * (gradient_sigma = 0, which keeps it at 0) lags the water and blames the
 * robot more. */
static void a_shear_is_learnt_as_water(void **state)
{
    (void)state;
    swim_estimator_settings es;
    swim_estimator_settings_default(&es);
    es.gradient_sigma = 0.01;
    water w = {0, 0, 1.0, 0, 60, {0, 0.015, 0, 0}};
    double end[2];
    swim_estimate e = swim_and_estimate_at(&w, &es, end);
    double truth = 0.015 * end[1];
    if (!(fabs(e.current_x - truth) < 0.003 && fabs(e.current_y) < 0.003))
        fail_msg("current (%.4f, %.4f) at y = %.2f m, the water's (%.4f, 0)", e.current_x,
                 e.current_y, end[1], truth);
    if (!(fabs(e.gradient[1] - 0.015) < 0.005))
        fail_msg("dux/dy %.4f 1/s for 0.015", e.gradient[1]);
    assert_true(fabs(e.speed_scale - 1) < 0.05);
    es.gradient_sigma = 0;
    swim_estimate flat = swim_and_estimate_at(&w, &es, end);
    for (int i = 0; i < 4; i++)
        assert_true(flat.gradient[i] == 0);
    assert_true(fabs(flat.current_x - truth) > fabs(e.current_x - truth));
}

/* 5 deg of heading noise over 500 cycles in a current: the estimate stays
 * near the truth, within three of its own standard deviations (the filter
 * is consistent, not overconfident), and its spread stays bounded below
 * the prior's (no divergence). */
static void noise_does_not_make_it_diverge(void **state)
{
    (void)state;
    swim_estimator_settings es;
    swim_estimator_settings_default(&es);
    es.heading_sigma = 5 * DEG; /* as a user with this sensor would set it */
    water w = {0.01, -0.01, 1.0, 5 * DEG, 500, {0}};
    swim_estimate e = swim_and_estimate(&w, &es);
    const double truth[SWIM_EST_N] = {w.current_x, w.current_y, 1, 0, 1, 0};
    const double got[SWIM_EST_N] = {e.current_x,    e.current_y,    e.turn_scale,
                                    e.turn_offset,  e.speed_scale,  e.heading_bias,
                                    e.gradient[0],  e.gradient[1],  e.gradient[2],
                                    e.gradient[3]};
    const double prior[SWIM_EST_N] = {es.current_sigma,     es.current_sigma,
                                      es.turn_scale_sigma,  es.turn_offset_sigma,
                                      es.speed_scale_sigma, es.heading_bias_sigma,
                                      es.gradient_sigma,    es.gradient_sigma,
                                      es.gradient_sigma,    es.gradient_sigma};
    for (int i = 0; i < SWIM_EST_N; i++) {
        if (!(fabs(got[i] - truth[i]) <= 3 * e.sigma[i] && e.sigma[i] <= 0.5 * prior[i]))
            fail_msg("parameter %d: %g (sigma %g) for %g", i, got[i], e.sigma[i], truth[i]);
    }
    assert_true(hypot(e.current_x - w.current_x, e.current_y - w.current_y) < 0.005);
    assert_near(e.speed_scale, 1.0, 0.1);
    assert_near(e.turn_scale, 1.0, 0.1);
    assert_int_equal(e.updates, 500); /* the first cycle, from rest, too */
}

/* Feeds the filter its own measurement model with these parameters and no
 * noise for cycles k0..k1-1, the heading swung through 90 deg and back. */
static void feed(swim_estimator *f, const double *truth, int k0, int k1, double *psi)
{
    for (int k = k0; k < k1; k++) {
        swim_est_prediction p = {sin(0.3 * k) > 0 ? 0.25 : -0.25, 0.08 + 0.02 * cos(0.3 * k),
                                 0.01 * sin(1.3 * k), 1.2 + 0.1 * sin(0.5 * k),
                                 0.5 * fabs(sin(0.7 * k))};
        double inc = truth[SWIM_EST_TURN_SCALE] * p.increment + truth[SWIM_EST_TURN_OFFSET];
        *psi += inc;
        double a = *psi - truth[SWIM_EST_HEADING_BIAS], ks = truth[SWIM_EST_SPEED_SCALE];
        swim_est_measurement m = {inc, *psi,
                                  ks * (-sin(a) * p.forward + cos(a) * p.lateral) +
                                      p.period * truth[SWIM_EST_CX],
                                  ks * (cos(a) * p.forward + sin(a) * p.lateral) +
                                      p.period * truth[SWIM_EST_CY],
                                  1};
        swim_estimator_update(f, &p, &m);
    }
}

/* The filter alone converges to the parameters of its own model: the
 * turns tell the heading bias from a current across. */
static void the_filter_inverts_its_model(void **state)
{
    (void)state;
    swim_estimator_settings es;
    swim_estimator_settings_default(&es);
    swim_estimator f;
    swim_estimator_init(&f, &es);
    const double truth[SWIM_EST_N] = {0.012, -0.007, 1.15, 0.01, 0.9, 4 * DEG};
    double psi = 0;
    feed(&f, truth, 0, 120, &psi);
    swim_estimate e;
    swim_estimator_get(&f, &e);
    assert_near(e.current_x, truth[SWIM_EST_CX], 1e-4);
    assert_near(e.current_y, truth[SWIM_EST_CY], 1e-4);
    assert_near(e.turn_scale, truth[SWIM_EST_TURN_SCALE], 1e-3);
    assert_near(e.turn_offset, truth[SWIM_EST_TURN_OFFSET], 1e-4);
    assert_near(e.speed_scale, truth[SWIM_EST_SPEED_SCALE], 1e-3);
    assert_near(e.heading_bias, truth[SWIM_EST_HEADING_BIAS], 0.1 * DEG);
    assert_int_equal(e.updates, 120);
}

/* Another's measure of the current (a fleet's field): taken by a filter
 * far less sure of its own (at the start), with its sigma; ignored by one
 * that knows better (after 120 cycles of the truth). */
static void a_fleets_current_is_taken_where_it_knows_better(void **state)
{
    (void)state;
    swim_estimator_settings es;
    swim_estimator_settings_default(&es);
    swim_estimator f;
    swim_estimator_init(&f, &es);
    assert_true(swim_estimator_share_current(&f, 0.011, -0.004, 0.002));
    swim_estimate e;
    swim_estimator_get(&f, &e);
    assert_near(e.current_x, 0.011, 0);
    assert_near(e.current_y, -0.004, 0);
    assert_near(e.sigma[SWIM_EST_CX], 0.002, 1e-15);
    const double truth[SWIM_EST_N] = {0.012, -0.007, 1.15, 0.01, 0.9, 4 * DEG};
    double psi = 0;
    feed(&f, truth, 0, 120, &psi);
    assert_false(swim_estimator_share_current(&f, 0.03, 0.03, 0.002));
    swim_estimator_get(&f, &e);
    assert_near(e.current_x, truth[SWIM_EST_CX], 1e-4);
    assert_false(swim_estimator_share_current(&f, NAN, 0, 1e-6));
}

/* A current that turns round after 300 cycles. Without the change
 * detector, with the default memory the estimate follows within 30 more
 * (to 5 % of the jump), and a filter that hardly forgets (a memory of 1e6
 * cycles) is still most of the way off; with the detector that filter
 * follows within 8 cycles, having seen one change and no other. */
static void it_forgets_over_its_memory(void **state)
{
    (void)state;
    swim_estimator_settings es;
    swim_estimator_settings_default(&es);
    /* the water uniform, the default: a step in time is what is tested
     * (with a gradient, a step is partly taken for water that varies along
     * the way: 9 % of it left after 30 cycles) */
    double before[SWIM_EST_N] = {0.01, 0, 1, 0, 1, 0}, after[SWIM_EST_N] = {-0.01, 0, 1, 0, 1, 0};
    double left[3];
    long changes[3];
    for (int i = 0; i < 3; i++) {
        es.memory_cycles = i == 0 ? 1000 : 1e6;
        es.change_detect = i == 2;
        swim_estimator f;
        swim_estimator_init(&f, &es);
        double psi = 0;
        feed(&f, before, 0, 300, &psi);
        changes[i] = f.changes;
        feed(&f, after, 300, i == 2 ? 308 : 330, &psi);
        swim_estimate e;
        swim_estimator_get(&f, &e);
        left[i] = fabs(e.current_x - after[SWIM_EST_CX]) / 0.02; /* of the jump */
        changes[i] = e.changes - changes[i];
    }
    assert_true(left[0] < 0.05);
    assert_true(left[1] > 0.5);
    assert_true(left[2] < 0.05);
    assert_int_equal(changes[2], 1);
    assert_int_equal(changes[0] + changes[1], 0);
}

/* Water that gusts (a current swinging over 40 cycles, 8 mm/s): a
 * current that forgets over 30 cycles follows it within half the error of
 * the default's 1000, and the robot's scales keep their own memory; 0 is
 * the default's memory, to the bit. */
static void a_gusty_current_has_its_own_memory(void **state)
{
    (void)state;
    double err[3];
    swim_estimate last[3];
    for (int i = 0; i < 3; i++) {
        swim_estimator_settings es;
        swim_estimator_settings_default(&es);
        es.change_detect = 0;
        es.current_memory_cycles = i == 0 ? 0 : i == 1 ? es.memory_cycles : 30;
        swim_estimator f;
        swim_estimator_init(&f, &es);
        double psi = 0, sum = 0;
        int n = 0;
        for (int k = 0; k < 300; k++) {
            double truth[SWIM_EST_N] = {0.008 * sin(2 * M_PI * k / 40),
                                        0.008 * cos(2 * M_PI * k / 40), 1.1, 0, 1, 0};
            feed(&f, truth, k, k + 1, &psi);
            swim_estimator_get(&f, &last[i]);
            if (k >= 100) {
                sum += pow(last[i].current_x - truth[SWIM_EST_CX], 2);
                n++;
            }
        }
        err[i] = sqrt(sum / n);
    }
    assert_memory_equal(&last[0], &last[1], sizeof last[0]);
    assert_true(err[2] < 0.5 * err[0]);
    assert_near(last[2].turn_scale, 1.1, 0.02);
}

/* A current that steps across: the cycles before the detector sees it
 * (two here) would teach the robot's scales and the bias (taken as they
 * came, the speed scale 0.970 and the bias -0.06 deg); once it sees it,
 * the filter takes them again from before the step, as the water's alone,
 * and the current is within 1 mm/s of the new one. */
static void a_change_found_is_taken_back_to_its_start(void **state)
{
    (void)state;
    swim_estimator_settings es;
    swim_estimator_settings_default(&es);
    double before[SWIM_EST_N] = {0.01, 0, 1, 0, 1, 0}, after[SWIM_EST_N] = {0.01, 0.02, 1, 0, 1, 0};
    swim_estimator f;
    swim_estimator_init(&f, &es);
    double psi = 0;
    feed(&f, before, 0, 300, &psi);
    swim_estimate e0, e;
    swim_estimator_get(&f, &e0);
    long k = 300;
    for (; k < 310 && f.changes == e0.changes; k++)
        feed(&f, after, (int)k, (int)k + 1, &psi);
    swim_estimator_get(&f, &e);
    assert_int_equal(e.changes, e0.changes + 1);
    assert_true(k - 300 <= 3);
    assert_near(e.speed_scale, 1, 1e-3);
    assert_near(e.heading_bias, 0, 0.01 * DEG);
    assert_near(e.current_y, 0.02, 1e-3);
}

/* One pose 40 mm off (8 position_sigma): it enters one displacement and
 * leaves the next, so it is no change of the water (the two innovations
 * do not push the same way) and the current stays within 1 mm/s. */
static void a_stray_pose_is_no_change(void **state)
{
    (void)state;
    swim_estimator_settings es;
    swim_estimator_settings_default(&es);
    double truth[SWIM_EST_N] = {0.01, 0, 1, 0, 1, 0};
    swim_estimator f;
    swim_estimator_init(&f, &es);
    double psi = 0;
    feed(&f, truth, 0, 300, &psi);
    long changes = f.changes;
    for (int k = 300; k < 304; k++) {
        swim_est_prediction p = {0, 0.08, 0, 1.2, 0};
        double stray = k == 300 ? 0.04 : k == 301 ? -0.04 : 0;
        swim_est_measurement m = {0, psi, -sin(psi) * p.forward + p.period * truth[SWIM_EST_CX] + stray,
                                  cos(psi) * p.forward, 1};
        swim_estimator_update(&f, &p, &m);
    }
    assert_int_equal(f.changes, changes);
    swim_estimate e;
    swim_estimator_get(&f, &e);
    assert_near(e.current_x, truth[SWIM_EST_CX], 1e-3);
}

/* Three poses lost, then one seen: its displacement, from where the lost
 * cycles were predicted to end, holds their drift too (4 cycles of 20
 * mm/s from a filter that knows no current), and the current learnt from
 * it is the water's, 20 mm/s (taken as one cycle's drift, 4 times it). */
static void lost_poses_drift_into_the_next_seen(void **state)
{
    (void)state;
    swim_estimator_settings es;
    swim_estimator_settings_default(&es);
    swim_estimator f;
    swim_estimator_init(&f, &es);
    swim_est_prediction p = {0, 0.08, 0, 1.2, 0};
    double drift = 0;
    for (int k = 0; k < 4; k++) {
        drift += p.period * 0.02;
        swim_est_measurement m = {0, 0, k < 3 ? 0 : drift, k < 3 ? 0 : p.forward, k == 3};
        swim_estimator_update(&f, &p, &m);
    }
    swim_estimate e;
    swim_estimator_get(&f, &e);
    assert_near(e.current_x, 0.02, 1e-3);
    assert_near(e.current_y, 0, 1e-3);
}

/* 5 deg of heading noise and 2 mm on positions, the filter told so (and
 * its change detector, which opens the covariance on purpose, off): over
 * 300 runs of 40 cycles its errors match its own covariance (the mean of
 * e' P^-1 e is about the number of parameters; measured 6.7 of 6 with the
 * water uniform, 10.9 of 10 with its gradient, the remainder from the
 * increments' correlation from cycle to cycle, which the filter leaves
 * out). Without the heading noise in the rotated
 * displacement it is overconfident (27), without that noise's
 * correlation with the increment's underconfident (5.0). With a tracker
 * of 3 mm on each pose (told at rest, as a drive measures it) and 1 mm of
 * white noise on each displacement, which the filter carries as the
 * poses' errors: 7.0 of 6; taken as white noise of the same size it is
 * underconfident (3.0: a sum of displacements holds only its two ends'
 * errors), and 5.2 when the last pose's error is left out. */
static void its_covariance_is_honest(void **state)
{
    (void)state;
    for (int variant = 0; variant < 3; variant++) {
        int grad = variant == 1, poses = variant == 2;
        swim_estimator_settings es;
        swim_estimator_settings_default(&es);
        es.heading_sigma = 5 * DEG;
        es.position_sigma = 0.002;
        es.transient_sigma = 0;
        es.memory_cycles = 1e6;
        es.gradient_sigma = grad ? 0.01 : 0;
        es.tune_noise = poses; /* the noise is as told: nothing to measure */
        es.change_detect = 0; /* which opens the covariance on purpose */
        const double pose = poses ? 0.003 : 0, white = poses ? 0.001 : es.position_sigma;
        const int n = grad ? SWIM_EST_NP : SWIM_EST_GXX; /* the parameters it has */
        const double truth[SWIM_EST_N] = {0.005, -0.003, 1.1, 0.01, 0.95, 2 * DEG};
        swim_rng rng;
        swim_rng_seed(&rng, 21);
        double nees = 0;
        const int runs = 300;
        for (int run = 0; run < runs; run++) {
            swim_estimator f;
            swim_estimator_init(&f, &es);
            if (poses)
                swim_estimator_tracker_noise(&f, pose);
            double psi = 0, last = 0, nx = 0, ny = 0;
            for (int k = 0; k < 40; k++) {
                swim_est_prediction p = {sin(0.3 * k) > 0 ? 0.25 : -0.25, 0.08, 0.005, 1.2, 0};
                psi += truth[SWIM_EST_TURN_SCALE] * p.increment + truth[SWIM_EST_TURN_OFFSET];
                double seen = psi + es.heading_sigma * swim_rng_gaussian(&rng);
                double a = psi - truth[SWIM_EST_HEADING_BIAS], ks = truth[SWIM_EST_SPEED_SCALE];
                double mx = pose * swim_rng_gaussian(&rng), my = pose * swim_rng_gaussian(&rng);
                swim_est_measurement m = {
                    k ? seen - last : seen, seen,
                    ks * (-sin(a) * p.forward + cos(a) * p.lateral) + p.period * truth[SWIM_EST_CX] +
                        white * swim_rng_gaussian(&rng) + mx - nx,
                    ks * (cos(a) * p.forward + sin(a) * p.lateral) + p.period * truth[SWIM_EST_CY] +
                        white * swim_rng_gaussian(&rng) + my - ny,
                    1};
                nx = mx;
                ny = my;
                last = seen;
                if (k)
                    swim_estimator_update(&f, &p, &m);
            }
            /* e' P^-1 e by Cholesky */
            double L[SWIM_EST_N][SWIM_EST_N] = {{0}}, e[SWIM_EST_N], z[SWIM_EST_N];
            for (int i = 0; i < n; i++) {
                e[i] = f.x[i] - truth[i];
                for (int j = 0; j <= i; j++) {
                    double v = f.P[i][j];
                    for (int q = 0; q < j; q++)
                        v -= L[i][q] * L[j][q];
                    L[i][j] = i == j ? sqrt(v) : v / L[j][j];
                }
            }
            for (int i = 0; i < n; i++) {
                z[i] = e[i];
                for (int q = 0; q < i; q++)
                    z[i] -= L[i][q] * z[q];
                z[i] /= L[i][i];
                nees += z[i] * z[i] / runs;
            }
        }
        if (!(nees > 0.92 * n && nees < 1.2 * n))
            fail_msg("variant %d: mean normalised error %.2f, want about %d", variant, nees, n);
    }
}

/* The filter fed its own model's cycles: a tracker's white noise on
 * positions (m), a heading sensor's (rad), a map's error that alternates
 * from cycle to cycle (m, along x), a current that steps at step_at. */
typedef struct {
    double tracker, heading, alternating, step_at;
    int tune;
    double told;    /* m: the tracker's noise as measured at rest (0: not told) */
    int cycles;     /* 0: 200 */
} feed_noise;

static swim_estimate fed(const feed_noise *w, unsigned long seed)
{
    swim_estimator_settings es;
    swim_estimator_settings_default(&es);
    es.tune_noise = w->tune;
    swim_estimator f;
    swim_estimator_init(&f, &es);
    swim_estimator_tracker_noise(&f, w->told);
    swim_rng rng;
    swim_rng_seed(&rng, seed);
    double psi = 0, nx = 0, ny = 0, nh = 0;
    for (int k = 0; k < (w->cycles ? w->cycles : 200); k++) {
        swim_est_prediction p = {sin(0.3 * k) > 0 ? 0.25 : -0.25, 0.08, 0.005, 1.2, 0};
        psi += p.increment;
        double cx = k >= w->step_at ? 0.02 : 0, mx = w->tracker * swim_rng_gaussian(&rng),
               my = w->tracker * swim_rng_gaussian(&rng), mh = w->heading * swim_rng_gaussian(&rng);
        swim_est_measurement m = {p.increment + mh - nh, psi + mh,
                                  -sin(psi) * p.forward + cos(psi) * p.lateral + p.period * cx +
                                      mx - nx + (k % 2 ? w->alternating : -w->alternating),
                                  cos(psi) * p.forward + sin(psi) * p.lateral + my - ny, 1};
        nx = mx;
        ny = my;
        nh = mh;
        swim_estimator_update(&f, &p, &m);
    }
    swim_estimate e;
    swim_estimator_get(&f, &e);
    return e;
}

/* The noise measured from the innovations' autocovariance: a tracker's
 * 15 mm (where position_sigma says 5) about sqrt(2) x 15 mm a
 * displacement (up to a third more: the filter's own gain, which the
 * noise pulls, adds to the negative covariance); a heading sensor's 4 deg
 * (where heading_sigma says 1) about 4 deg (down to 70 %: the turn offset
 * the filter learns from the noise takes some); neither a current that steps
 * (persistent) nor a map's error of 10 mm that alternates cycle to cycle
 * (lag 1 -a^2, lag 2 +a^2) is taken for noise. */
static void a_noisy_tracker_is_measured(void **state)
{
    (void)state;
    swim_estimate e = fed(&(feed_noise){0.015, 0, 0, 1e9, 1, 0, 0}, 3);
    if (!(e.displacement_sigma > 0.9 * sqrt(2) * 0.015 &&
          e.displacement_sigma < 1.35 * sqrt(2) * 0.015))
        fail_msg("measured %.4f m, want %.4f", e.displacement_sigma, sqrt(2) * 0.015);
    e = fed(&(feed_noise){0, 4 * DEG, 0, 1e9, 1, 0, 0}, 3);
    if (!(e.heading_noise > 0.7 * 4 * DEG && e.heading_noise < 1.25 * 4 * DEG))
        fail_msg("measured %.2f deg of heading noise, want 4", e.heading_noise / DEG);
    e = fed(&(feed_noise){0, 0, 0, 100, 1, 0, 0}, 3);
    if (!(e.displacement_sigma < 0.002))
        fail_msg("a current's step measured as %.4f m of noise", e.displacement_sigma);
    e = fed(&(feed_noise){0, 0, 0.010, 1e9, 1, 0, 0}, 3);
    if (!(e.displacement_sigma < 0.004))
        fail_msg("an alternating map error measured as %.4f m of noise", e.displacement_sigma);
}

/* The tracker's noise measured at rest (a live drive's poses before the
 * run): a displacement's, sqrt 2 x 15 mm, taken from the first cycle, so
 * that the first ten cycles in a 20 mm/s current, before the innovations
 * tell the noise, weigh the 15 mm poses as they are: the current after
 * them 3.0 mm/s off in the mean of 20 seeds, against 6.3 mm/s told
 * nothing; told 3 mm, under twice position_sigma, a displacement's noise
 * stays position_sigma (of which the state then carries the 3 mm, as the
 * poses' errors). */
static void a_noise_told_at_rest_is_taken_at_once(void **state)
{
    (void)state;
    swim_estimator_settings es;
    swim_estimator_settings_default(&es);
    swim_estimator f;
    swim_estimator_init(&f, &es);
    swim_estimator_tracker_noise(&f, 0.003);
    assert_true(swim_estimator_position_sigma(&f) == es.position_sigma);
    swim_estimator_tracker_noise(&f, 0.015);
    assert_near(swim_estimator_position_sigma(&f), sqrt(2) * 0.015, 1e-15);
    es.tune_noise = 0;
    swim_estimator_init(&f, &es);
    swim_estimator_tracker_noise(&f, 0.015);
    assert_true(swim_estimator_position_sigma(&f) == es.position_sigma);
    double et = 0, em = 0;
    for (unsigned long seed = 3; seed < 23; seed++) {
        swim_estimate told = fed(&(feed_noise){0.015, 0, 0, 0, 1, 0.015, 10}, seed);
        swim_estimate measured = fed(&(feed_noise){0.015, 0, 0, 0, 1, 0, 10}, seed);
        et += hypot(told.current_x - 0.02, told.current_y) / 20;
        em += hypot(measured.current_x - 0.02, measured.current_y) / 20;
        assert_near(told.rest_noise, 0.015, 1e-15);
    }
    if (!(et < 0.004 && 2 * et < em))
        fail_msg("current after 10 cycles %.4f m/s off told, %.4f measured", et, em);
}

/* Taken (tune_noise): the 15 mm tracker no longer sets the change
 * detector off (a fifth of the detections or fewer in 200 cycles; none in
 * the first ten, before the noise is measured; without the robot's
 * scales started again once it is, learnt until then from poses weighed
 * as far better than they are, 18 of 57 on seed 4), and the current is
 * nearer the truth. */
static void a_measured_noise_is_taken(void **state)
{
    (void)state;
    for (unsigned long seed = 3; seed < 6; seed++) {
        swim_estimate kept = fed(&(feed_noise){0.015, 0, 0, 1e9, 0, 0, 0}, seed);
        swim_estimate taken = fed(&(feed_noise){0.015, 0, 0, 1e9, 1, 0, 0}, seed);
        if (!(5 * taken.changes <= kept.changes && kept.changes >= 10))
            fail_msg("seed %lu: %ld detections taken, %ld kept", seed, taken.changes,
                     kept.changes);
        assert_true(hypot(taken.current_x, taken.current_y) <
                    hypot(kept.current_x, kept.current_y));
    }
}

/* A pose 0.3 s old: the next start is the pose brought forward by that
 * share of the cycle's displacement as the estimates predict it (a second
 * path: the filter's own prediction); a pose of no age is the start. */
static void a_late_pose_is_brought_forward(void **state)
{
    (void)state;
    swim_estimator_settings es;
    swim_estimator_settings_default(&es);
    swim_belief fresh, late;
    swim_belief_init(&fresh, &map, &es);
    swim_belief_init(&late, &map, &es);
    swim_belief_reset(&fresh, 0, 0, 0.4);
    swim_belief_reset(&late, 0, 0, 0.4);
    double x = 0, y = 0, w = 7.0;
    for (int k = 0; k < 6; k++) {
        swim_belief_swim(&fresh, w, w);
        swim_belief_swim(&late, w, w);
        x += -sin(0.4) * 0.05;
        y += cos(0.4) * 0.05;
        swim_belief_observe(&fresh, 0.4, x, y);
        swim_belief_observe_aged(&late, 0.4, x, y, 0.3);
    }
    double T = swim_gait_period(w, w), v[SWIM_TR_NFIELDS], dx, dy;
    swim_map_transient_all(&map, w, w, late.start.h0, v, NULL, NULL, NULL);
    swim_est_prediction p = {0, v[SWIM_TR_DFORWARD], v[SWIM_TR_DLATERAL], T, 0};
    swim_estimator_predict_displacement(&late.filter, &p, 0.4, &dx, &dy);
    assert_near(late.start.x - x, 0.3 / T * dx, 1e-12);
    assert_near(late.start.y - y, 0.3 / T * dy, 1e-12);
    assert_true(hypot(dx, dy) > 0.01);
    assert_true(fresh.start.x == x && fresh.start.y == y);
}

/* The first cycles, from rest, through the full model: a current across
 * the start heading is known after the first cycle (within 12 % of 20
 * mm/s or of 45, where the share a robot at rest takes up differs and the
 * filter linearises again; the speed scale held at 1), and after a second
 * cycle of another
 * period a current along the heading too (within 3 mm/s: a current adds
 * in proportion to the period, the robot's own stroke does not); the map
 * alone, fed the same cycles, is far off. */
static void the_first_cycles_know_the_water(void **state)
{
    (void)state;
    const double w[2] = {7, 4},
                 currents[4][2] = {{0.02, 0}, {0, 0.02}, {0, -0.02}, {-0.045, 0}};
    for (int q = 0; q < 4; q++) {
        swim_sim_settings ss;
        swim_sim_settings_default(&ss);
        ss.sample_dt = 0;
        ss.current_x = currents[q][0];
        ss.current_y = currents[q][1];
        swim_sim sim;
        assert_int_equal(swim_sim_init(&sim, &paper, A45, &ss, (swim_pose){0, 0, 0}), SWIM_OK);
        swim_estimator_settings es;
        swim_estimator_settings_default(&es);
        swim_belief t;
        swim_belief_init(&t, &map, &es);
        swim_belief_reset(&t, 0, 0, 0);
        for (int k = 0; k < 2; k++) {
            swim_belief_swim(&t, w[k], w[k]);
            swim_cycle c;
            assert_int_equal(swim_sim_cycle(&sim, w[k], w[k], NULL, &c), SWIM_OK);
            swim_belief_observe(&t, c.theta_mean, c.state_end[SWIM_S_X], c.state_end[SWIM_S_Y]);
            if (k == 0) {
                assert_true(t.est.speed_scale == 1);
                /* the prior's pull is about 7 % (a cycle from rest tells the
                 * current to about 8 mm/s, the prior 30): 12 % for a linearisation
                 * short of the root */
                if ((q == 0 || q == 3) &&
                    !(fabs(t.est.current_x - currents[q][0]) < 0.12 * fabs(currents[q][0])))
                    fail_msg("%g across after one cycle: %g m/s", currents[q][0],
                             t.est.current_x);
            }
        }
        double miss = hypot(t.est.current_x - currents[q][0], t.est.current_y - currents[q][1]);
        if (!(miss < 0.003))
            fail_msg("current (%g, %g) after two cycles: (%g, %g)", currents[q][0],
                     currents[q][1], t.est.current_x, t.est.current_y);
        swim_sim_free(&sim);
    }
}

/* The robot moved by d: the current at it is c + G d, and the covariance
 * F P F^T for F the identity but d in the current's gradient columns, as
 * the full products give it. */
static void a_move_carries_the_current_along_the_gradient(void **state)
{
    (void)state;
    swim_estimator_settings es;
    swim_estimator_settings_default(&es);
    swim_estimator f;
    swim_estimator_init(&f, &es);
    const int n = SWIM_EST_N;
    for (int i = 0; i < n; i++) /* a covariance with every correlation */
        for (int j = 0; j < n; j++)
            f.P[i][j] = (i == j ? 1.0 : 0.3 / (1 + abs(i - j))) * 1e-4;
    f.x[SWIM_EST_CX] = 0.01;
    f.x[SWIM_EST_CY] = -0.02;
    const double G[4] = {0.01, -0.02, 0.03, 0.005}, dx = 0.04, dy = -0.03;
    for (int i = 0; i < 4; i++)
        f.x[SWIM_EST_GXX + i] = G[i];
    double F[SWIM_EST_N][SWIM_EST_N] = {{0}}, FP[SWIM_EST_N][SWIM_EST_N], want[SWIM_EST_N][SWIM_EST_N];
    for (int i = 0; i < n; i++)
        F[i][i] = 1;
    F[SWIM_EST_CX][SWIM_EST_GXX] = F[SWIM_EST_CY][SWIM_EST_GYX] = dx;
    F[SWIM_EST_CX][SWIM_EST_GXY] = F[SWIM_EST_CY][SWIM_EST_GYY] = dy;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            FP[i][j] = 0;
            for (int k = 0; k < n; k++)
                FP[i][j] += F[i][k] * f.P[k][j];
        }
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            want[i][j] = 0;
            for (int k = 0; k < n; k++)
                want[i][j] += FP[i][k] * F[j][k];
        }
    swim_estimator_moved(&f, dx, dy);
    assert_near(f.x[SWIM_EST_CX], 0.01 + G[0] * dx + G[1] * dy, 1e-15);
    assert_near(f.x[SWIM_EST_CY], -0.02 + G[2] * dx + G[3] * dy, 1e-15);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            assert_near(f.P[i][j], want[i][j], 1e-18);
}

/* The first cycle's mean heading against the model's, from a pose at rest
 * that is the robot's: a sensor 10 deg off is told at once (the bias
 * within 1 deg of it: heading_sigma 1 deg against a prior of 5); the
 * robot of mismatch_strong, whose lagged flaps turn its first cycle 8 deg
 * otherwise, is told by where it went, leaves the bias at 0 and its
 * stroke is taken along the heading it had; a difference of 2 deg, under
 * three heading_sigma, leaves the bias at 0. */
static swim_estimate first_cycle(const swim_robot *plant, double heading_error)
{
    swim_sim_settings ss;
    swim_sim_settings_default(&ss);
    ss.sample_dt = 0;
    swim_sim sim;
    assert_int_equal(swim_sim_init(&sim, plant, A45, &ss, (swim_pose){0, 0, 0}), SWIM_OK);
    swim_estimator_settings es;
    swim_estimator_settings_default(&es);
    swim_belief t;
    swim_belief_init(&t, &map, &es);
    swim_belief_reset(&t, 0, 0, 0);
    swim_belief_swim(&t, 6, 6);
    swim_cycle c;
    assert_int_equal(swim_sim_cycle(&sim, 6, 6, NULL, &c), SWIM_OK);
    swim_belief_observe(&t, c.theta_mean + heading_error, c.state_end[SWIM_S_X],
                        c.state_end[SWIM_S_Y]);
    swim_sim_free(&sim);
    return t.est;
}

static void the_first_cycle_tells_a_sensor_bias(void **state)
{
    (void)state;
    swim_estimate e = first_cycle(&paper, 10 * DEG);
    if (!(fabs(e.heading_bias - 10 * DEG) < 1 * DEG))
        fail_msg("a 10 deg bias after one cycle: %.2f deg", e.heading_bias / DEG);
    swim_robot lagged = paper;
    lagged.lift_coeff = 1.56;
    lagged.drag_coeff = 1.3;
    lagged.inertia_ratio = 0.9647;
    lagged.mass = 1.339;
    lagged.flap_open_time = 0.2;
    e = first_cycle(&lagged, 0);
    if (!(e.heading_bias == 0))
        fail_msg("a robot that turns otherwise taken for a %.2f deg bias", e.heading_bias / DEG);
    /* and its stroke is taken along the heading it had, not for a current
     * across (8 mm/s along the model's heading) */
    if (!(hypot(e.current_x, e.current_y) < 0.003))
        fail_msg("a robot that turns otherwise taken for a current of (%.4f, %.4f) m/s",
                 e.current_x, e.current_y);
    e = first_cycle(&paper, 2 * DEG);
    assert_true(e.heading_bias == 0);
}

/* The iterated update of a linear model is the Kalman filter's, per
 * parameter in closed form (each measured alone, through its own row):
 * x = P h z / (h^2 P + r^2), P' = P r^2 / (h^2 P + r^2), with P the prior
 * grown by its random walk; iterating changes nothing; a held parameter
 * keeps its value and its variance. */
static swim_status linear_rows(void *ctx, const double *x, double h[3], double H[3][SWIM_EST_N])
{
    (void)ctx;
    memset(H, 0, sizeof(double) * 3 * SWIM_EST_N);
    H[0][SWIM_EST_TURN_OFFSET] = 1;
    H[1][SWIM_EST_CX] = 2;
    H[2][SWIM_EST_CY] = 3;
    h[0] = x[SWIM_EST_TURN_OFFSET];
    h[1] = 2 * x[SWIM_EST_CX];
    h[2] = 3 * x[SWIM_EST_CY];
    return SWIM_OK;
}

static void the_iterated_update_is_kalmans_when_linear(void **state)
{
    (void)state;
    swim_estimator_settings es;
    swim_estimator_settings_default(&es);
    const double z[3] = {0.01, 0.05, -0.02}, r = 0.004;
    const double R[3][3] = {{r * r, 0, 0}, {0, r * r, 0}, {0, 0, r * r}};
    const double gain[3] = {1, 2, 3};
    const int which[3] = {SWIM_EST_TURN_OFFSET, SWIM_EST_CX, SWIM_EST_CY};
    const double prior[3] = {es.turn_offset_sigma, es.current_sigma, es.current_sigma};
    for (int iterations = 1; iterations <= 3; iterations += 2) {
        swim_estimator f;
        swim_estimator_init(&f, &es);
        int held[SWIM_EST_N] = {0};
        held[SWIM_EST_TURN_OFFSET] = 1;
        assert_int_equal(swim_estimator_update_iterated(&f, z, R, held, linear_rows, NULL,
                                                        iterations), SWIM_OK);
        for (int a = 0; a < 3; a++) {
            double P = prior[a] * prior[a] * (1 + 1 / es.memory_cycles), g = gain[a];
            int i = which[a];
            if (held[i]) {
                assert_true(f.x[i] == 0);
                assert_near(f.P[i][i], P, 1e-15);
                continue;
            }
            assert_near(f.x[i], P * g * z[a] / (g * g * P + r * r), 1e-12);
            assert_near(f.P[i][i], P * r * r / (g * g * P + r * r), 1e-15);
        }
        assert_int_equal(f.updates, 1);
    }
}

/* The first cycles' prediction is the full model's run from rest: the
 * second cycle's displacement between poses 0.3 s old is the one a plain
 * run samples at those instants, and without age its cycle ends'. */
typedef struct {
    double x[2], y[2];
    int n;
} two_samples;

static void keep_two(void *user, const swim_sample *s)
{
    two_samples *p = user;
    if (p->n < 2) {
        p->x[p->n] = s->x;
        p->y[p->n] = s->y;
        p->n++;
    }
}

static void the_rest_cycles_are_the_full_models(void **state)
{
    (void)state;
    swim_sim_settings ss;
    swim_sim_settings_default(&ss);
    ss.sample_dt = 0;
    ss.current_x = 0.01;
    ss.current_y = -0.02;
    const double T0 = swim_gait_period(7, 6), T1 = swim_gait_period(5.5, 5.5);
    double times[2] = {T0 - 0.3, T0 + T1 - 0.3};
    two_samples seen = {{0}, {0}, 0};
    swim_observer obs = {keep_two, NULL, &seen, NULL};
    swim_sim sim;
    assert_int_equal(swim_sim_init(&sim, &paper, A45, &ss, (swim_pose){0, 0, 0.3}), SWIM_OK);
    swim_sim_sample_at(&sim, times, 2);
    swim_cycle c[2];
    assert_int_equal(swim_sim_cycle(&sim, 7, 6, &obs, &c[0]), SWIM_OK);
    assert_int_equal(swim_sim_cycle(&sim, 5.5, 5.5, &obs, &c[1]), SWIM_OK);
    swim_sim_free(&sim);
    assert_int_equal(seen.n, 2);
    double dx, dy, hm;
    swim_rest_cycle aged = {&map, 2, {7, 5.5}, {6, 5.5}, 0.3, 0.3};
    assert_int_equal(swim_rest_cycle_displacement(&aged, 0.01, -0.02, &dx, &dy, &hm), SWIM_OK);
    assert_near(dx, seen.x[1] - seen.x[0], 1e-12);
    assert_near(dy, seen.y[1] - seen.y[0], 1e-12);
    assert_near(hm, c[1].theta_mean, 1e-12);
    swim_rest_cycle fresh = aged;
    fresh.age = 0;
    assert_int_equal(swim_rest_cycle_displacement(&fresh, 0.01, -0.02, &dx, &dy, &hm), SWIM_OK);
    assert_near(dx, c[1].state_end[SWIM_S_X] - c[0].state_end[SWIM_S_X], 1e-12);
    assert_near(dy, c[1].state_end[SWIM_S_Y] - c[0].state_end[SWIM_S_Y], 1e-12);
    /* the first alone, 0.3 s old: from rest to that instant */
    swim_rest_cycle first = {&map, 1, {7}, {6}, 0.3, 0.3};
    assert_int_equal(swim_rest_cycle_displacement(&first, 0.01, -0.02, &dx, &dy, &hm), SWIM_OK);
    assert_near(dx, seen.x[0], 1e-12);
    assert_near(dy, seen.y[0], 1e-12);
    /* a steady cycle takes a period's worth of a current; the first, from
     * rest, about half */
    swim_rest_cycle still = {&map, 1, {7}, {6}, 0.3, 0};
    double rx, ry, qx, qy;
    assert_int_equal(swim_rest_cycle_displacement(&still, 0, 0, &rx, &ry, &hm), SWIM_OK);
    assert_int_equal(swim_rest_cycle_displacement(&still, 0.01, 0, &qx, &qy, &hm), SWIM_OK);
    double share = (qx - rx) / (0.01 * T0);
    if (!(share > 0.3 && share < 0.8))
        fail_msg("the first cycle takes %g of a period's current", share);
}

/* One wild measurement (a heading 40 deg off) moves the estimate by far
 * less than it would without the Huber weight. */
static void a_stray_cycle_is_down_weighted(void **state)
{
    (void)state;
    swim_estimator_settings es;
    swim_estimator_settings_default(&es);
    swim_estimator f;
    swim_estimator_init(&f, &es);
    swim_est_prediction p = {0.2, 0.08, 0, 1.2, 0};
    swim_est_measurement good = {0.2, 0.2, -sin(0.2) * 0.08, cos(0.2) * 0.08, 1};
    for (int k = 0; k < 20; k++)
        swim_estimator_update(&f, &p, &good);
    swim_estimator before = f;
    swim_est_measurement wild = good;
    wild.heading_change += 40 * DEG;
    wild.heading += 40 * DEG;
    swim_estimator_update(&f, &p, &wild);
    swim_estimate e, moved;
    swim_estimator_get(&before, &e);
    swim_estimator_get(&f, &moved);
    /* a full-weight update would take most of 40 deg / 0.2 rad into the
     * turn scale or offset; the down-weighted one moves it a few percent */
    assert_true(fabs(moved.turn_scale - e.turn_scale) < 0.05);
    assert_true(fabs(moved.turn_offset - e.turn_offset) < 1 * DEG);
}

static void settings_out_of_range_are_refused(void **state)
{
    (void)state;
    swim_estimator_settings es;
    const char *bad;
    char why[200];
    swim_estimator_settings_default(&es);
    assert_int_equal(swim_estimator_settings_validate(&es, &bad, why, sizeof why), SWIM_OK);
    es.heading_sigma = -1;
    assert_int_equal(swim_estimator_settings_validate(&es, &bad, why, sizeof why),
                     SWIM_ERR_INVALID);
    assert_string_equal(bad, "heading_sigma_deg");
    swim_estimator_settings_default(&es);
    es.memory_cycles = NAN;
    assert_int_equal(swim_estimator_settings_validate(&es, &bad, why, sizeof why),
                     SWIM_ERR_INVALID);
    assert_string_equal(bad, "memory_cycles");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(a_constant_current_is_recovered),
        cmocka_unit_test(a_turn_scale_is_recovered),
        cmocka_unit_test(a_shear_is_learnt_as_water),
        cmocka_unit_test(a_move_carries_the_current_along_the_gradient),
        cmocka_unit_test(noise_does_not_make_it_diverge),
        cmocka_unit_test(the_filter_inverts_its_model),
        cmocka_unit_test(it_forgets_over_its_memory),
        cmocka_unit_test(a_gusty_current_has_its_own_memory),
        cmocka_unit_test(a_fleets_current_is_taken_where_it_knows_better),
        cmocka_unit_test(a_change_found_is_taken_back_to_its_start),
        cmocka_unit_test(a_stray_pose_is_no_change),
        cmocka_unit_test(lost_poses_drift_into_the_next_seen),
        cmocka_unit_test(its_covariance_is_honest),
        cmocka_unit_test(a_stray_cycle_is_down_weighted),
        cmocka_unit_test(a_noisy_tracker_is_measured),
        cmocka_unit_test(a_measured_noise_is_taken),
        cmocka_unit_test(a_noise_told_at_rest_is_taken_at_once),
        cmocka_unit_test(a_late_pose_is_brought_forward),
        cmocka_unit_test(the_first_cycles_know_the_water),
        cmocka_unit_test(the_first_cycle_tells_a_sensor_bias),
        cmocka_unit_test(the_iterated_update_is_kalmans_when_linear),
        cmocka_unit_test(the_rest_cycles_are_the_full_models),
        cmocka_unit_test(settings_out_of_range_are_refused),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
