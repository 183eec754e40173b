/* A measured phi through the full model (model/swim_phi_follow.c): the
 * servo's path between the samples gives back the pulses' own replay, an
 * offset is taken out by phi_offset, and a tracker's noise moves the robot
 * a fraction of what a curve through the noisy samples alone does. */
#include <stdlib.h>

#include "support.h"
#include "swim_rng.h"
#include "swim_servo_model.h"

#define AMPLITUDE (45 * DEG)
#define MAX_RATE 5.8
#define SECONDS 12.0
#define OMEGA1 7.0 /* rad/s: a turning gait, so the heading tells the lobes apart */
#define OMEGA2 5.5

/* A board's pulses every 20 ms for the two lobes of the gait, each
 * commanding the lobe's sine at its end, as the runtime does. */
static long gait_pulses(swim_servo_pulse *p, long cap)
{
    long n = 0;
    double t = 0, lobe_t = 0;
    int lobe = 0;
    for (; n < cap && t < SECONDS; n++, t += 0.02) {
        double w = lobe ? OMEGA2 : OMEGA1, len = M_PI / w;
        while (t + 0.02 - lobe_t >= len) { /* the lobe ends before this pulse's command */
            lobe_t += len;
            lobe ^= 1;
            w = lobe ? OMEGA2 : OMEGA1;
            len = M_PI / w;
        }
        double phi = AMPLITUDE * sin(w * (t + 0.02 - lobe_t)) * (lobe ? -1 : 1);
        p[n] = (swim_servo_pulse){t, 1500e-6 + phi / M_PI * 2000e-6, phi};
    }
    return n;
}

typedef struct {
    double x, y, theta;
} pose;

static pose end_of(swim_sim *sim)
{
    double s[SWIM_S_COUNT];
    swim_sim_state_si(sim, s);
    return (pose){s[SWIM_S_X], s[SWIM_S_Y], s[SWIM_S_THETA]};
}

typedef struct {
    swim_robot robot;
    swim_sim_settings set;
    swim_servo_pulse pulse[700];
    long n_pulse;
    double t[1300], phi[1300]; /* the tracker's samples */
    long n;
    pose replay;               /* the pulses' own replay */
} bench;

static void setup(bench *b, double rate_hz)
{
    test_setup_paper(&b->robot, &b->set, 1e-10);
    b->n_pulse = gait_pulses(b->pulse, 700);
    swim_sim sim;
    swim_pose start = {0, 0, 0};
    assert_int_equal(swim_sim_init(&sim, &b->robot, AMPLITUDE, &b->set, start), SWIM_OK);
    swim_observer obs = {0};
    assert_int_equal(swim_servo_model_replay(&sim, MAX_RATE, SWIM_SERVO_MAX_WIDTH, b->pulse,
                                             b->n_pulse, SECONDS, &obs),
                     SWIM_OK);
    b->replay = end_of(&sim);
    swim_sim_free(&sim);
    /* the servo's phi at the tracker's instants, off the pulses' grid */
    swim_servo_path path;
    assert_int_equal(swim_servo_model_path(MAX_RATE, SWIM_SERVO_MAX_WIDTH, b->pulse, b->n_pulse,
                                           SECONDS, &path),
                     SWIM_OK);
    b->n = 0;
    long at = 0;
    for (double t = 0.0037; t < SECONDS && b->n < 1300; t += 1 / rate_hz) {
        while (at + 1 < path.n && path.t[at + 1] <= t)
            at++;
        double f = (t - path.t[at]) / (path.t[at + 1] - path.t[at]);
        b->t[b->n] = t;
        b->phi[b->n++] = path.phi[at] + f * (path.phi[at + 1] - path.phi[at]);
    }
    swim_servo_path_free(&path);
}

typedef enum { SHAPED, SAMPLES_ALONE } follower;

static pose follow(const bench *b, const double *phi, double offset, follower how)
{
    swim_sim sim;
    swim_pose start = {0, 0, 0};
    assert_int_equal(swim_sim_init(&sim, &b->robot, AMPLITUDE, &b->set, start), SWIM_OK);
    swim_observer obs = {0};
    swim_status st = how == SHAPED
                         ? swim_sim_follow_shaped(&sim, MAX_RATE, SWIM_SERVO_MAX_WIDTH, b->pulse,
                                                  b->n_pulse, b->t, phi, b->n, offset, SECONDS,
                                                  &obs)
                         : swim_sim_follow_measured(&sim, b->t, phi, b->n, offset, SECONDS, &obs);
    assert_int_equal(st, SWIM_OK);
    pose p = end_of(&sim);
    swim_sim_free(&sim);
    return p;
}

static double miss(pose a, pose b)
{
    return hypot(a.x - b.x, a.y - b.y);
}

/* Samples of the servo's own path: the shaped follow is the replay. */
static void the_servo_path_between_its_samples_is_the_replay(void **state)
{
    (void)state;
    static bench b;
    setup(&b, 30);
    pose p = follow(&b, b.phi, 0, SHAPED);
    assert_near(p.x, b.replay.x, 1e-7);
    assert_near(p.y, b.replay.y, 1e-7);
    assert_near(p.theta, b.replay.theta, 1e-6);
    /* a curve through the same 30 samples a second misses the corners:
     * 1.6 mm in 12 s */
    assert_true(miss(follow(&b, b.phi, 0, SAMPLES_ALONE), b.replay) > 5e-4);
}

/* A marker 3 deg off: phi_offset takes it out again. */
static void an_offset_is_taken_out(void **state)
{
    (void)state;
    static bench b;
    static double off[1300];
    setup(&b, 100);
    for (long k = 0; k < b.n; k++)
        off[k] = b.phi[k] + 3 * DEG;
    pose p = follow(&b, off, -3 * DEG, SHAPED);
    assert_near(p.x, b.replay.x, 1e-7);
    assert_near(p.theta, b.replay.theta, 1e-6);
    pose q = follow(&b, off, 0, SHAPED);
    assert_true(fabs(q.theta - b.replay.theta) > 1e-3);
}

/* A tracker's 0.5 deg of noise at 100 Hz: the shaped follow stays near
 * the replay, where a curve through the noisy samples alone swims off. */
static void noise_moves_the_robot_little(void **state)
{
    (void)state;
    static bench b;
    static double noisy[1300];
    setup(&b, 100);
    swim_rng rng;
    swim_rng_seed(&rng, 11);
    for (long k = 0; k < b.n; k++)
        noisy[k] = b.phi[k] + 0.5 * DEG * swim_rng_gaussian(&rng);
    double shaped = miss(follow(&b, noisy, 0, SHAPED), b.replay);
    double alone = miss(follow(&b, noisy, 0, SAMPLES_ALONE), b.replay);
    assert_true(shaped < 0.002);
    assert_true(shaped < alone / 3);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(the_servo_path_between_its_samples_is_the_replay),
        cmocka_unit_test(an_offset_is_taken_out),
        cmocka_unit_test(noise_moves_the_robot_little),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
