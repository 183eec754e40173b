/* The planner's geometry, the MPC's choices in cases with a known answer,
 * its gradient and its fallback, and short closed loops against the full
 * model that assert the heading targets. */
#include "support.h"

#include <stdlib.h>
#include <string.h>

#include "swim_course.h"
#include "swim_board_watch.h"
#include "swim_loop.h"
#include "swim_mpc_testing.h"
#include "swim_plan.h"
#include "swim_plant_sensed.h"
#include "swim_rng.h"
#include "swim_route.h"
#include "swim_route_bound.h"

#define A45 (45 * DEG)

static swim_map map;
static swim_turn_table table;
static swim_robot paper;

static int setup(void **state)
{
    (void)state;
    if (test_paper_map(&paper, 21, 9, &map) != SWIM_OK)
        return 1;
    return swim_turn_table_build(&table, &map) != SWIM_OK;
}

static int teardown(void **state)
{
    (void)state;
    swim_map_free(&map);
    return 0;
}

/* ---- planner ------------------------------------------------------------ */

static void headings_follow_the_model_convention(void **state)
{
    (void)state;
    assert_near(swim_heading_of(0, 1), 0, 0);          /* +y */
    assert_near(swim_heading_of(-1, 0), M_PI / 2, 1e-15); /* counter-clockwise: -x */
    assert_near(swim_heading_of(1, 0), -M_PI / 2, 1e-15);
    assert_near(fabs(swim_heading_of(0, -1)), M_PI, 1e-15);
    assert_near(swim_wrap_angle(3 * M_PI / 2), -M_PI / 2, 1e-15);
    assert_near(swim_wrap_angle(-190 * DEG), 170 * DEG, 1e-12);
}

static void line_of_sight_points_back_to_the_leg(void **state)
{
    (void)state;
    swim_route r;
    swim_route_settings s = {0.1, 0.4, 0};
    swim_point start = {0, 0}, wp[2] = {{0, 2}, {-2, 2}};
    assert_int_equal(swim_route_init(&r, &s, start, wp, 2), SWIM_OK);
    /* 0.1 m to the right of a leg along +y: turn left, atan(0.1 / 0.4) */
    swim_point p = {0.1, 0.5};
    double cross, along;
    swim_route_errors(&r, p, &cross, &along);
    assert_near(cross, -0.1, 1e-15);
    assert_near(along, 0.5, 1e-15);
    assert_near(swim_route_reference(&r, p), atan2(0.1, 0.4), 1e-15);
    /* on the leg: straight along it */
    swim_point on = {0, 1};
    assert_near(swim_route_reference(&r, on), 0, 1e-15);
    assert_near(swim_route_length(&r), 4, 1e-15);
}

static void legs_switch_on_radius_or_finish_line(void **state)
{
    (void)state;
    swim_route r;
    swim_route_settings s = {0.1, 0.3, 0};
    swim_point start = {0, 0}, wp[3] = {{0, 1}, {1, 1}, {1, 0}};
    swim_route_init(&r, &s, start, wp, 3);
    swim_point far = {0.3, 0.8};
    assert_int_equal(swim_route_update(&r, far), 0);
    swim_point inside = {0.05, 0.95};
    assert_int_equal(swim_route_update(&r, inside), 1);
    assert_int_equal(swim_route_target(&r), 1);
    /* past waypoint 2's finish line (x > 1) though 0.4 m from it */
    swim_point past = {1.05, 1.4};
    assert_int_equal(swim_route_update(&r, past), 1);
    assert_int_equal(swim_route_reached(&r), 2);
    assert_near(swim_route_worst_miss(&r), hypot(0.05, 1.4 - 1), 1e-12);
    /* the last one, then the last leg's heading is held */
    swim_point end = {1.0, 0.02};
    assert_int_equal(swim_route_update(&r, end), 1);
    assert_true(swim_route_done(&r));
    swim_point off = {1.5, -0.5};
    assert_near(fabs(swim_route_reference(&r, off)), M_PI, 1e-12); /* along -y */
}

/* Progress is what is left to reach the waypoint, by its circle or its
 * finish line: a robot passing 0.5 m beside it gets 1 cm/s closer to the
 * line where its distance to the point shrinks 0.2 cm/s and less. */
static void progress_counts_the_finish_line(void **state)
{
    (void)state;
    swim_goal g = {0};
    g.leg = (swim_line){0, 0, 0, 1};
    g.waypoint = (swim_point){0, 1};
    g.accept_radius = 0.1;
    g.distance = hypot(0.5, 0.5);
    assert_near(swim_goal_to_go(&g, 0.5, 0.5), 0.5, 1e-12); /* the line is nearer */
    g.distance = 0.5;
    assert_near(swim_goal_to_go(&g, 0, 0.5), 0.4, 1e-12); /* the circle is */
    g.distance = hypot(0.5, 0.2);
    assert_near(swim_goal_to_go(&g, 0.5, 1.2), 0, 1e-12);   /* past the line */
    swim_loop_settings s;
    swim_loop_settings_default(&s);
    s.progress_window = 10;
    s.progress_min = 0.05;
    swim_loop_progress pr = {-1, INFINITY, 0};
    swim_loop_result out = {0};
    for (double t = 0; t <= 35; t += 1) {
        double y = 0.6 + 0.01 * t;
        g.distance = hypot(0.5, 1 - y);
        assert_false(swim_loop_stalled(&pr, &s, &g, 1, 0.5, y, t, &out));
    }
    /* still beside it, going nowhere: stalled after the window */
    int stalled = 0;
    for (double t = 36; t <= 50 && !stalled; t += 1)
        stalled = swim_loop_stalled(&pr, &s, &g, 1, 0.5, 0.95, t, &out);
    assert_true(stalled);
}

/* A leg along -y: the reference lives at +-180 deg and must wrap. */
static void reference_wraps_around_180(void **state)
{
    (void)state;
    swim_route r;
    swim_route_settings s = {0.1, 0.5, 0};
    swim_point start = {0, 0}, wp[1] = {{0, -3}};
    swim_route_init(&r, &s, start, wp, 1);
    swim_point left = {0.1, -1}, right = {-0.1, -1}; /* travelling -y: +x is left */
    double a = swim_route_reference(&r, left), b = swim_route_reference(&r, right);
    /* left of the leg turns right (theta down), right of it turns left */
    assert_near(swim_wrap_angle(a - M_PI), -atan2(0.1, 0.5), 1e-12);
    assert_near(swim_wrap_angle(b - M_PI), atan2(0.1, 0.5), 1e-12);
}

static void bad_routes_are_refused(void **state)
{
    (void)state;
    swim_route r;
    swim_route_settings s;
    swim_route_settings_default(&s);
    swim_point start = {0, 0};
    assert_int_equal(swim_route_init(&r, &s, start, NULL, 0), SWIM_ERR_INVALID);
}

/* The shortest path through the routes' half-planes: analytic cases (a
 * straight, a corner cut through both circles' half-planes at once, an
 * out-and-back), tight and never above the truth; and never above the
 * polyline, which completes any route. */
static void min_length_is_a_certified_bound(void **state)
{
    (void)state;
    swim_route_settings s = {0.1, 0.3, 0};
    swim_point o = {0, 0};
    struct {
        swim_point wp[3];
        int n;
        double want;
    } cases[] = {
        {{{0, 2}}, 1, 1.9},
        {{{0, 1}, {-1, 1}}, 2, M_SQRT2 * 0.9},
        {{{0, 1}, {0, 0}}, 2, 0.9 + 0.8},
    };
    for (int c = 0; c < 3; c++) {
        swim_route r;
        assert_int_equal(swim_route_init(&r, &s, o, cases[c].wp, cases[c].n), SWIM_OK);
        double b = swim_route_min_length(&r);
        assert_true(b <= cases[c].want + 1e-12);
        assert_near(b, cases[c].want, 1e-3);
        /* a solver stopped early: looser, still a bound */
        for (int it = 1; it <= 30; it += 7)
            assert_true(swim_route_min_length_iterations(&r, it) <= cases[c].want + 1e-12);
    }
    swim_rng rng;
    swim_rng_seed(&rng, 4);
    for (int t = 0; t < 50; t++) {
        swim_point wp[6];
        for (int i = 0; i < 6; i++)
            wp[i] = (swim_point){4 * swim_rng_uniform(&rng) - 2, 4 * swim_rng_uniform(&rng) - 2};
        swim_route r;
        assert_int_equal(swim_route_init(&r, &s, o, wp, 6), SWIM_OK);
        double b = swim_route_min_length(&r);
        assert_true(b > 0 && b <= swim_route_length(&r));
        for (int it = 1; it <= 30; it += 7)
            assert_true(swim_route_min_length_iterations(&r, it) <= b + 1e-3);
    }
}

static void plan_steps_parse_and_expand(void **state)
{
    (void)state;
    swim_plan p;
    swim_plan_init(&p);
    assert_int_equal(swim_plan_add(&p, SWIM_PLAN_FORWARD, 3), SWIM_OK);
    assert_int_equal(swim_plan_add(&p, SWIM_PLAN_OUT_AND_BACK, 2), SWIM_OK);
    assert_int_equal(swim_plan_add(&p, SWIM_PLAN_TURN, -90), SWIM_OK);
    assert_int_equal(p.n, 5); /* out_and_back: forward, turn by 180, forward */
    assert_int_equal(p.step[2].kind, SWIM_STEP_TURN);
    assert_true(p.step[2].relative);
    assert_near(p.step[4].heading, -M_PI / 2, 1e-15);
    assert_int_equal(swim_plan_forward_cycles(&p), 7);
    assert_int_equal(swim_plan_add(&p, SWIM_PLAN_FORWARD, 2.5), SWIM_ERR_INVALID);
    assert_int_equal(swim_plan_add(&p, (swim_primitive)7, 3), SWIM_ERR_INVALID);
    assert_int_equal(swim_plan_add(&p, SWIM_PLAN_TURN, NAN), SWIM_ERR_INVALID);
    assert_int_equal(swim_plan_add(&p, SWIM_PLAN_TURN, 3600.5), SWIM_ERR_INVALID);
    assert_int_equal(swim_plan_add(&p, SWIM_PLAN_FORWARD, 0), SWIM_ERR_INVALID);
    assert_int_equal(p.n, 5); /* nothing added by a refusal */
    /* the primitives by name, as a [plan] step names them */
    const swim_primitive_def *d = swim_names_find(&swim_plan_primitives, "out_and_back");
    assert_non_null(d);
    assert_int_equal(d->primitive, SWIM_PLAN_OUT_AND_BACK);
    assert_int_equal(d->steps, 3);
    assert_null(swim_names_find(&swim_plan_primitives, "jump"));
    /* a full plan takes nothing more, not even one of three steps */
    while (p.n < SWIM_PLAN_MAX - 2)
        assert_int_equal(swim_plan_add(&p, SWIM_PLAN_FORWARD, 1), SWIM_OK);
    assert_int_equal(swim_plan_add(&p, SWIM_PLAN_OUT_AND_BACK, 1), SWIM_ERR_INVALID);
    assert_int_equal(p.n, SWIM_PLAN_MAX - 2);
}

static void plan_runs_step_by_step(void **state)
{
    (void)state;
    swim_plan p;
    swim_plan_init(&p);
    swim_plan_add(&p, SWIM_PLAN_FORWARD, 2);
    swim_plan_add(&p, SWIM_PLAN_TURN, 90);
    swim_plan_add(&p, SWIM_PLAN_FORWARD, 1);
    swim_point at = {0, 0}, from;
    double ref, ux, uy;
    swim_plan_start(&p, at, 0.1);
    /* forward: two cycles along the start heading, on the line from the start */
    for (int k = 0; k < 2; k++) {
        assert_int_equal(swim_plan_next(&p, at, 0.1, &ref, &from, &ux, &uy), 0);
        assert_near(ref, 0.1, 0);
        at.y += 0.05;
        assert_near(from.y, 0, 0);
    }
    /* the turn: 90 deg until the measured heading is within 5 deg */
    assert_int_equal(swim_plan_next(&p, at, 0.1, &ref, &from, &ux, &uy), 0);
    assert_near(ref, M_PI / 2, 1e-15);
    assert_near(ux, -1, 1e-15); /* +90 deg faces -x */
    assert_int_equal(swim_plan_next(&p, at, 60 * DEG, &ref, &from, &ux, &uy), 0);
    assert_int_equal(swim_plan_steps_done(&p), 1);
    assert_int_equal(swim_plan_next(&p, at, 88 * DEG, &ref, &from, &ux, &uy), 0);
    assert_int_equal(swim_plan_steps_done(&p), 2); /* now the last forward */
    assert_int_equal(swim_plan_next(&p, at, 89 * DEG, &ref, &from, &ux, &uy), 1);
    /* a turn that never settles ends at its timeout */
    swim_plan q;
    swim_plan_init(&q);
    q.timeout = 4;
    swim_plan_add(&q, SWIM_PLAN_TURN, 180);
    swim_plan_start(&q, at, 0);
    int cycles = 0;
    while (!swim_plan_next(&q, at, 0, &ref, &from, &ux, &uy))
        cycles++;
    assert_int_equal(cycles, 4);
}

/* A peek is what next would say now, and leaves the course as it was: the
 * integral of integral LOS, the leg, a plan's step counters. */
static void peeking_does_not_move_the_course(void **state)
{
    (void)state;
    swim_route r;
    swim_route_settings s = {0.1, 0.3, 0.5};
    swim_point start = {0, 0}, wp[2] = {{0, 1}, {1, 1}};
    swim_route_init(&r, &s, start, wp, 2);
    swim_goal peeked, next;
    int t_peek, t_next;
    for (int k = 0; k < 5; k++) { /* left of the leg: the integral grows each cycle */
        double x = -0.05, y = 0.2 * k + 0.1;
        for (int i = 0; i < 3; i++)
            assert_int_equal(swim_course_peek_route(&r, x, y, 0, &peeked, &t_peek), 0);
        assert_int_equal(swim_course_from_route(&r, x, y, 0, &next, &t_next), 0);
        assert_near(peeked.heading_ref, next.heading_ref, 0);
        assert_int_equal(t_peek, t_next);
    }
    assert_near(r.integral, 5 * 0.05, 1e-15); /* five cycles' worth, not twenty */
    /* at the waypoint, a peek sees the next leg but does not take it */
    assert_int_equal(swim_course_peek_route(&r, 0, 1, 0, &peeked, &t_peek), 0);
    assert_int_equal(t_peek, 1);
    assert_int_equal(swim_route_target(&r), 0);
    swim_plan p;
    swim_plan_init(&p);
    swim_plan_add(&p, SWIM_PLAN_FORWARD, 2);
    swim_plan_start(&p, start, 0);
    for (int k = 0; k < 2; k++) {
        assert_int_equal(swim_course_peek_plan(&p, 0, 0, 0, &peeked, &t_peek), 0);
        assert_int_equal(swim_course_from_plan(&p, 0, 0, 0, &next, &t_next), 0);
    }
    assert_int_equal(swim_course_peek_plan(&p, 0, 0, 0, &peeked, &t_peek), 1);
    assert_int_equal(swim_course_from_plan(&p, 0, 0, 0, &next, &t_next), 1);
}

/* ---- MPC ---------------------------------------------------------------- */

static swim_mpc *new_mpc(const swim_mpc_settings *set, const swim_estimator_settings *est)
{
    swim_mpc *m;
    char why[300];
    assert_int_equal(swim_mpc_new(&map, &table, set, est, &m, why, sizeof why), SWIM_OK);
    return m;
}

static void quiet_settings(swim_mpc_settings *set)
{
    swim_mpc_settings_default(set);
    set->max_time = 0; /* decisions independent of the machine's load */
}

/* Runs the MPC against the map itself for `cycles` cycles along a leg. */
static void mpc_on_the_map(swim_mpc *m, double ref, swim_line leg, int cycles,
                           swim_mpc_decision *last)
{
    swim_map_start s;
    swim_map_start_rest(leg.ax, leg.ay, ref, &s);
    swim_mpc_reset(m, leg.ax, leg.ay, ref);
    swim_goal goal = swim_goal_plain(ref, leg);
    for (int k = 0; k < cycles; k++) {
        assert_int_equal(swim_mpc_decide(m, &goal, last), SWIM_OK);
        double hm;
        swim_map_step(&map, &s, last->omega1, last->omega2, &hm, &s);
        swim_mpc_observe(m, hm, s.x, s.y);
    }
}

/* A goal that asks for a speed: the MPC swims a straight gait that slow
 * (on the map, within 4 %), and without one the cruise gait as before.
 * Over 12 cycles along +y the robot covers its speed's worth. */
static void a_speed_asked_is_swum(void **state)
{
    (void)state;
    swim_mpc_settings set;
    quiet_settings(&set);
    for (int half = 0; half < 2; half++) {
        swim_mpc *m = new_mpc(&set, NULL);
        swim_line leg = {0, 0, 0, 1};
        swim_map_start s;
        swim_map_start_rest(0, 0, 0, &s);
        swim_mpc_reset(m, 0, 0, 0);
        swim_goal goal = swim_goal_plain(0, leg);
        goal.speed = half ? 0.5 * table.top_speed : 0;
        swim_mpc_decision d;
        double t = 0, y0 = 0, t0 = 0;
        for (int k = 0; k < 12; k++) {
            assert_int_equal(swim_mpc_decide(m, &goal, &d), SWIM_OK);
            if (k == 2) {
                y0 = s.y;
                t0 = t;
            }
            double hm;
            t += swim_gait_period(d.omega1, d.omega2);
            swim_map_step(&map, &s, d.omega1, d.omega2, &hm, &s);
            swim_mpc_observe(m, hm, s.x, s.y);
        }
        double w = 0.5 * (d.omega1 + d.omega2);
        double v = swim_map_eval(&map, SWIM_MAP_DFORWARD, w, w, NULL, NULL) /
                   swim_map_eval(&map, SWIM_MAP_PERIOD, w, w, NULL, NULL);
        double want = half ? 0.5 * table.top_speed : table.top_speed;
        if (!(fabs(v / want - 1) < 0.04 && fabs((s.y - y0) / (t - t0) / want - 1) < 0.06))
            fail_msg("asked %g m/s: the gait's %g, swum %g", want, v, (s.y - y0) / (t - t0));
        assert_true(fabs(d.omega1 - d.omega2) < 0.05 * w);
        swim_mpc_free(m);
    }
}

/* A goal whose heading is already the heading through the water (a
 * fleet's, crabbed = 1) is swum as given: in an estimated 2 cm/s current
 * across, asked 30 deg at 4 cm/s to hold a course along +y, the robot
 * holds 30 deg; crabbing it again would turn it some 30 deg further. */
static void a_crabbed_goal_is_not_crabbed_again(void **state)
{
    (void)state;
    swim_mpc_settings set;
    quiet_settings(&set);
    swim_estimator_settings es;
    swim_estimator_settings_default(&es);
    es.enabled = 0; /* the estimate set below holds */
    swim_mpc *m = new_mpc(&set, &es);
    swim_estimate e;
    swim_estimate_neutral(&e);
    e.current_x = 0.02;
    double h = swim_heading_of(-0.02, sqrt(0.04 * 0.04 - 0.02 * 0.02));
    swim_map_start s;
    swim_map_start_rest(0, 0, h, &s);
    swim_mpc_reset(m, 0, 0, h);
    swim_mpc_testing_set_estimate(m, &e);
    double hm = h, sum = 0;
    for (int k = 0; k < 14; k++) {
        swim_goal goal = swim_goal_plain(h, (swim_line){s.x, s.y, 0, 1});
        goal.crabbed = 1;
        goal.speed = 0.04;
        swim_mpc_decision d;
        assert_int_equal(swim_mpc_decide(m, &goal, &d), SWIM_OK);
        swim_map_step(&map, &s, d.omega1, d.omega2, &hm, &s);
        swim_mpc_observe(m, hm, s.x, s.y);
        if (k >= 6)
            sum += hm / 8;
    }
    if (!(fabs(sum - h) < 3 * DEG))
        fail_msg("asked %.1f deg, swum %.1f deg", h / DEG, sum / DEG);
    swim_mpc_free(m);
}

static void no_error_swims_straight_and_fast(void **state)
{
    (void)state;
    swim_mpc_settings set;
    quiet_settings(&set);
    swim_mpc *m = new_mpc(&set, NULL);
    swim_line leg = {0, 0, 0, 1};
    swim_mpc_decision d;
    mpc_on_the_map(m, 0, leg, 12, &d);
    assert_false(d.fallback);
    assert_near(d.omega1, d.omega2, 0.05);            /* symmetric */
    assert_near(0.5 * (d.omega1 + d.omega2), table.cruise, 0.2);
    swim_mpc_free(m);
}

static void large_errors_turn_hardest_the_right_way(void **state)
{
    (void)state;
    swim_mpc_settings set;
    quiet_settings(&set);
    double lo = map.grid.omega_min, hi = map.grid.omega_max;
    for (int side = -1; side <= 1; side += 2) {
        swim_mpc *m = new_mpc(&set, NULL);
        swim_line straight = {0, 0, 0, 1};
        swim_mpc_decision d;
        mpc_on_the_map(m, 0, straight, 8, &d); /* cruising along +y */
        /* then a new leg 143 deg to the left (side +1) or right: the
         * strongest turn */
        swim_goal goal = swim_goal_plain(side * 2.5, swim_line_along(0, 0.4, side * 2.5));
        assert_int_equal(swim_mpc_decide(m, &goal, &d), SWIM_OK);
        assert_false(d.fallback);
        if (side > 0) { /* left = counter-clockwise: the slow lobe first */
            assert_near(d.omega1, lo, 0.05);
            assert_near(d.omega2, hi, 0.05);
        } else {
            assert_near(d.omega1, hi, 0.05);
            assert_near(d.omega2, lo, 0.05);
        }
        swim_mpc_free(m);
    }
}

/* A goal with two legs ahead, the robot at (x, y) on the first, which
 * ends at (0, 1) and turns left. */
static swim_goal corner_goal(double x, double y)
{
    swim_goal g = swim_goal_plain(0.05, (swim_line){0, 0, 0, 1});
    g.waypoint = (swim_point){0, 1};
    g.accept_radius = 0.1;
    g.distance = hypot(x - 0, y - 1);
    g.n_ahead = 2;
    g.ahead[0] = (swim_line){0, 1, -1, 0};
    g.ahead_length[0] = 0.3;
    g.ahead[1] = (swim_line){-0.3, 1, 0, -1};
    g.ahead_length[1] = 1;
    return g;
}

/* Exact for the interpolant: neutral and non-neutral estimates (the
 * current's gradient too), the legs ahead, the cross-track cost quadratic
 * and saturated. */
static void gradient_matches_differences(void **state)
{
    (void)state;
    swim_mpc_settings set;
    quiet_settings(&set);
    set.w_change = 0.3;
    set.w_effort = 0.2;
    swim_estimate est;
    swim_estimate_neutral(&est);
    for (int c = 0; c < 4; c++) {
        set.cross_saturation = c == 1 ? 0 : 0.3;
        swim_mpc *m = new_mpc(&set, NULL);
        swim_mpc_reset(m, 0.1, 0.6, 0.3);
        if (c >= 2) {
            est = (swim_estimate){.current_x = 0.012, .current_y = -0.02, .turn_scale = 1.2,
                                  .turn_offset = 0.02, .speed_scale = 0.85,
                                  .heading_bias = 0.07, .updates = 5,
                                  .gradient = {0.01, -0.02, 0.015, 0.005},
                                  .displacement_sigma = NAN, .heading_noise = NAN};
            swim_mpc_testing_set_estimate(m, &est);
        }
        swim_goal goal = c == 3 ? corner_goal(0.1, 0.6)
                                : swim_goal_plain(0.9, (swim_line){0, 0, 0.6, 0.8});
        double u[12], g[12];
        for (int q = 0; q < 12; q++)
            u[q] = 1.5 + 5.0 * fmod(0.37 * (q + 1) * (q + 3), 1.0);
        swim_mpc_cost(m, &goal, u, g);
        for (int q = 0; q < 12; q++) {
            double e = 1e-6, keep = u[q];
            u[q] = keep + e;
            double jp = swim_mpc_cost(m, &goal, u, NULL);
            u[q] = keep - e;
            double jm = swim_mpc_cost(m, &goal, u, NULL);
            u[q] = keep;
            assert_near(g[q], (jp - jm) / (2 * e), 1e-5 * fmax(1, fabs(g[q])));
        }
        swim_mpc_free(m);
    }
}

/* No cross-track error can swamp the cost: far off the leg the cross-track
 * term is at most w_cross d^2 a cycle (plain c^2 grows without bound). */
static void cross_track_cost_is_bounded(void **state)
{
    (void)state;
    swim_mpc_settings set;
    quiet_settings(&set);
    set.w_heading = set.w_cruise = set.w_time = 0;
    double u[12], J[2][2];
    for (int q = 0; q < 12; q++)
        u[q] = table.cruise;
    for (int sat = 0; sat < 2; sat++) {
        set.cross_saturation = sat ? 0.3 : 0;
        swim_mpc *m = new_mpc(&set, NULL);
        for (int far = 0; far < 2; far++) {
            swim_mpc_reset(m, far ? 100 : 10, 0, 0);
            swim_goal goal = swim_goal_plain(0, (swim_line){0, 0, 0, 1});
            J[sat][far] = swim_mpc_cost(m, &goal, u, NULL);
        }
        swim_mpc_free(m);
    }
    assert_near(J[0][1] / J[0][0], 100, 1); /* c^2: 10 times farther, 100 times the cost */
    assert_true(J[1][1] <= 6 * set.w_cross * 0.09 * (1 + 1e-12));
    assert_near(J[1][1], J[1][0], 1e-3 * J[1][0]);
}

static void a_failing_solver_falls_back_and_is_counted(void **state)
{
    (void)state;
    swim_mpc_settings set;
    quiet_settings(&set);
    swim_mpc *m = new_mpc(&set, NULL);
    swim_mpc_testing_stop_after(m, 1);
    swim_mpc_reset(m, 0, 0, 0);
    swim_goal goal = swim_goal_plain(1.0, (swim_line){0, 0, 0, 1});
    swim_mpc_decision d;
    for (int k = 0; k < 3; k++) {
        assert_int_equal(swim_mpc_decide(m, &goal, &d), SWIM_OK);
        assert_true(d.fallback);
        assert_int_equal(d.result, NLOPT_FORCED_STOP);
        assert_true(swim_map_admissible(&map, d.omega1, d.omega2));
    }
    assert_int_equal(swim_mpc_fallbacks(m), 3);
    long r[SWIM_MPC_RESULT_SLOTS];
    swim_mpc_results(m, r);
    assert_int_equal(r[NLOPT_FORCED_STOP + SWIM_MPC_RESULT_BASE], 3);
    /* the baseline turns left for a left error */
    assert_true(d.omega2 > d.omega1);
    swim_mpc_free(m);
}

/* NLopt ending in FAILURE or ROUNDOFF_LIMITED: the best point it evaluated
 * is used (not the baseline), and the ending is counted. */
static void a_failure_with_a_best_point_uses_it(void **state)
{
    (void)state;
    swim_mpc_settings set;
    quiet_settings(&set);
    swim_goal goal = swim_goal_plain(1.0, (swim_line){0, 0, 0, 1});
    swim_mpc_decision ok, d;
    swim_mpc *ref = new_mpc(&set, NULL);
    assert_int_equal(swim_mpc_decide(ref, &goal, &ok), SWIM_OK);
    nlopt_result ends[2] = {NLOPT_FAILURE, NLOPT_ROUNDOFF_LIMITED};
    for (int i = 0; i < 2; i++) {
        swim_mpc *m = new_mpc(&set, NULL);
        swim_mpc_testing_end_with(m, ends[i]);
        assert_int_equal(swim_mpc_decide(m, &goal, &d), SWIM_OK);
        assert_false(d.fallback);
        assert_true(d.rescued);
        assert_int_equal(d.result, ends[i]);
        /* the best point evaluated is where NLopt's runs ended */
        assert_near(d.omega1, ok.omega1, 1e-6);
        assert_near(d.omega2, ok.omega2, 1e-6);
        long r[SWIM_MPC_RESULT_SLOTS];
        swim_mpc_results(m, r);
        assert_int_equal(r[ends[i] + SWIM_MPC_RESULT_BASE], set.starts);
        assert_int_equal(swim_mpc_fallbacks(m), 0);
        swim_mpc_free(m);
    }
    swim_mpc_free(ref);
}

/* Swims a hairpin on the map (up 1.2 m, 0.12 m across, back down), the
 * route switching legs in its acceptance circles, and returns the worst
 * distance from the return lane while the robot aims at its end. */
static double hairpin_exit_miss(const swim_mpc_settings *set)
{
    swim_mpc *m = new_mpc(set, NULL);
    swim_route_settings rs;
    swim_route_settings_default(&rs);
    rs.acceptance_radius = 0.1;
    swim_point wp[] = {{0, 1.2}, {-0.12, 1.2}, {-0.12, 0}, {-0.24, 0}};
    swim_route r;
    assert_int_equal(swim_route_init(&r, &rs, (swim_point){0, 0}, wp, 4), SWIM_OK);
    swim_map_start s;
    swim_map_start_rest(0, 0, 0, &s);
    swim_mpc_reset(m, 0, 0, 0);
    double worst = 0;
    int on_lane = 0;
    for (int k = 0; k < 100; k++) {
        swim_point p = {s.x, s.y};
        swim_route_update(&r, p);
        if (swim_route_target(&r) >= 3)
            break;
        swim_goal goal;
        swim_route_goal(&r, p, &goal);
        swim_mpc_decision d;
        assert_int_equal(swim_mpc_decide(m, &goal, &d), SWIM_OK);
        double hm;
        swim_map_step(&map, &s, d.omega1, d.omega2, &hm, &s);
        swim_mpc_observe(m, hm, s.x, s.y);
        if (swim_route_target(&r) == 2) {
            worst = fmax(worst, fabs(s.x + 0.12));
            on_lane++;
        }
    }
    swim_mpc_free(m);
    assert_true(on_lane > 15); /* it swam down the return lane */
    return worst;
}

/* Leg preview: in a hairpin narrower than the turning circle, the MPC that
 * sees the two legs ahead comes out of the turn on the return lane; the
 * one that does not swings 2-3 cm past it. A preview limit below the
 * corners' 90 deg is the same as no preview, decision for decision. */
static void preview_turns_in_time(void **state)
{
    (void)state;
    swim_mpc_settings set;
    quiet_settings(&set);
    double with = hairpin_exit_miss(&set);
    set.preview_max_turn = 60 * DEG;
    double limited = hairpin_exit_miss(&set);
    set.preview = 0;
    double without = hairpin_exit_miss(&set);
    assert_true(with < 0.01);
    assert_true(with < 0.5 * without);
    assert_true(limited == without);
}

/* A bad horizon and an algorithm NLopt refuses are invalid, not out of memory. */
static void bad_mpc_settings_are_invalid(void **state)
{
    (void)state;
    swim_mpc_settings set;
    swim_mpc_settings_default(&set);
    swim_mpc *m = (swim_mpc *)&set;
    char why[300];
    set.horizon = SWIM_MPC_MAX_HORIZON + 1;
    assert_int_equal(swim_mpc_new(&map, &table, &set, NULL, &m, why, sizeof why),
                     SWIM_ERR_INVALID);
    assert_null(m);
    assert_non_null(strstr(why, "[controller] horizon")); /* the reason, with its key */
    swim_mpc_settings_default(&set);
    set.algorithm = NLOPT_LD_AUGLAG;
    assert_int_equal(swim_mpc_new(&map, &table, &set, NULL, &m, why, sizeof why),
                     SWIM_ERR_INVALID);
    assert_non_null(strstr(why, "[controller] algorithm"));
    swim_mpc_settings_default(&set);
    set.xtol_rel = 0;
    assert_int_equal(swim_mpc_new(&map, &table, &set, NULL, &m, why, sizeof why),
                     SWIM_ERR_INVALID);
    assert_non_null(strstr(why, "[controller] xtol_rel"));
    swim_mpc_settings_default(&set);
    swim_estimator_settings est;
    swim_estimator_settings_default(&est);
    est.memory_cycles = 0;
    assert_int_equal(swim_mpc_new(&map, &table, &set, &est, &m, why, sizeof why),
                     SWIM_ERR_INVALID);
    assert_non_null(strstr(why, "[estimator] memory_cycles"));
}

/* ---- the controller interface ------------------------------------------- */

static void every_kind_is_in_the_table_by_name(void **state)
{
    (void)state;
    int n = 0;
    for (const swim_controller_type *const *t = swim_controller_types; *t; t++, n++)
        assert_ptr_equal(swim_controller_type_find((*t)->name), *t);
    assert_int_equal(n, SWIM_CTRL_KINDS);
    assert_int_equal(swim_controller_names.count, SWIM_CTRL_KINDS);
    assert_null(swim_controller_type_find("lqr"));
    assert_null(swim_controller_type_find("firmware")); /* a plant that decides, not a kind */
    /* a kind without what it needs refuses to start, saying what is missing */
    swim_ctrl_config cfg = {0};
    swim_controller *c;
    char why[200];
    for (const swim_controller_type *const *t = swim_controller_types; *t; t++) {
        assert_int_equal(swim_controller_new(*t, &cfg, NULL, &c, why, sizeof why),
                         SWIM_ERR_INVALID);
        assert_null(c);
        assert_non_null(strstr(why, (*t)->name));
    }
}

/* Each kind owns its settings: their defaults pass their own checks, every
 * part names its section, and a bad value is blamed on its section and
 * key; the slots of a swim_ctrl_settings hold each kind's defaults. */
static void kinds_own_their_settings(void **state)
{
    (void)state;
    swim_ctrl_settings all;
    swim_ctrl_settings_default(&all);
    for (const swim_controller_type *const *t = swim_controller_types; *t; t++) {
        assert_true((*t)->settings_size <= SWIM_CTRL_SETTINGS_MAX);
        const char *section, *key;
        char why[200];
        void *s = swim_ctrl_settings_of(&all, *t);
        assert_true(((*t)->settings_size == 0) == (s == NULL));
        if (s)
            assert_int_equal(swim_ctrl_settings_validate(*t, s, &section, &key, why, sizeof why),
                             SWIM_OK);
    }
    assert_int_equal(swim_ctrl_mpc.n_parts, 2);
    assert_string_equal(swim_ctrl_mpc.parts[1].part->section, "estimator");
    assert_true(swim_ctrl_mpc.solves && !swim_ctrl_pid.solves);
    swim_ctrl_mpc_settings *m = swim_ctrl_settings_of(&all, &swim_ctrl_mpc);
    swim_mpc_settings d;
    swim_mpc_settings_default(&d);
    assert_int_equal(m->mpc.horizon, d.horizon);
    assert_true(m->estimator.enabled);
    const char *section, *key;
    char why[200];
    m->estimator.memory_cycles = 0;
    assert_int_equal(swim_ctrl_settings_validate(&swim_ctrl_mpc, m, &section, &key, why,
                                                 sizeof why), SWIM_ERR_INVALID);
    assert_string_equal(section, "estimator");
    assert_string_equal(key, "memory_cycles");
    swim_pid_gains *g = swim_ctrl_settings_of(&all, &swim_ctrl_pid);
    assert_near(g->kp, 0.7, 0);
    g->kd = -1;
    assert_int_equal(swim_ctrl_settings_validate(&swim_ctrl_pid, g, &section, &key, why,
                                                 sizeof why), SWIM_ERR_INVALID);
    assert_string_equal(section, "controller");
    assert_string_equal(key, "kd");
}

/* open swims its schedule segment by segment, the last one repeated. */
static void open_follows_its_schedule(void **state)
{
    (void)state;
    static swim_gait g;
    g.amplitude = A45;
    swim_gait_add(&g, 5.0, 5.0, 2);
    swim_gait_add(&g, 6.0, 3.0, 1);
    swim_ctrl_config cfg = {0};
    cfg.schedule = &g;
    swim_controller *c;
    char why[100];
    assert_int_equal(swim_controller_new(&swim_ctrl_open, &cfg, NULL, &c, why, sizeof why),
                     SWIM_OK);
    double want[5][2] = {{5, 5}, {5, 5}, {6, 3}, {6, 3}, {6, 3}};
    swim_goal goal = swim_goal_plain(0.7, (swim_line){0, 0, 0, 1});
    for (int k = 0; k < 5; k++) {
        swim_ctrl_decision d;
        assert_int_equal(swim_controller_decide(c, &goal, &d), SWIM_OK);
        assert_near(d.omega1, want[k][0], 0);
        assert_near(d.omega2, want[k][1], 0);
        assert_string_equal(d.status, "open");
    }
    swim_pose p = {0, 0, 0};
    swim_controller_reset(c, p);
    swim_ctrl_decision d;
    swim_controller_decide(c, &goal, &d);
    assert_near(d.omega1, 5, 0); /* a reset starts the schedule again */
    swim_controller_free(c);
}

/* ---- the loop on a scripted plant ---------------------------------------- */

/* A plant that swims known cycles: cycle k ends at (-c_k, y_k) on the leg
 * from (0, 0) to (0, 1) (cross-track c_k, positive to the left of +y) with
 * a true mean heading e_k off the reference it was given, and fails when
 * told to. A plant that decides asks the guide where the reference stands. */
typedef struct {
    int k, n_fail;          /* n_fail: the advance that fails (0: none) */
    double c[16], e[16], y[16];
    int w[16];              /* the cycles each report stands for (0: 1) */
    double t;
    double guided[16];      /* what the guide said at each cycle (deciding) */
    int stopped, started;
} script;

static swim_status script_start(void *state, swim_pose p)
{
    (void)p;
    script *s = state;
    s->started++;
    s->k = 0;
    s->t = 0;
    return SWIM_OK;
}

static swim_status script_advance(void *state, const swim_plant_command *cmd,
                                  swim_plant_cycle *out)
{
    script *s = state;
    if (s->n_fail && s->k + 1 == s->n_fail)
        return SWIM_ERR_IO;
    int k = s->k++;
    s->t += 2;
    double ref = cmd->heading_ref;
    if (cmd->guide)
        cmd->guide->reference(cmd->guide->user, -s->c[k], s->y[k], &s->guided[k]);
    *out = (swim_plant_cycle){.cycles = s->w[k] ? s->w[k] : 1, .t = s->t, .x = -s->c[k],
                              .y = s->y[k], .x_seen = NAN, .y_seen = NAN, .x_meas = -s->c[k],
                              .y_meas = s->y[k], .current_x = NAN,
                              .current_y = NAN, .heading_meas = ref - s->e[k] + cmd->sensor_bias,
                              .heading_true = ref - s->e[k], .heading_ref = ref, .omega1 = 4,
                              .omega2 = 4, .status = "scripted"};
    return SWIM_OK;
}

static double script_time(const void *state)
{
    return ((const script *)state)->t;
}

static void script_stop(void *state)
{
    ((script *)state)->stopped++;
}

static const char *script_failure(const void *state, swim_stop_reason *reason)
{
    (void)state;
    *reason = SWIM_STOP_NO_PROGRESS; /* any reason of the plant's own */
    return "the script ran out";
}

static void script_free(void *state)
{
    (void)state;
}

static const swim_plant_type scripted = {"scripted", 0, script_start, script_advance,
                                         script_time, script_stop, NULL, script_failure,
                                         script_free, 0, NULL, NULL};
static const swim_plant_type scripted_deciding = {"scripted", 1, script_start, script_advance,
                                                  script_time, script_stop, NULL,
                                                  script_failure, script_free, 0, NULL, NULL};

typedef struct {
    int rows;
    double err[16], cross[16];
    const char *status[16];
} rows_seen;

static int keep_row(void *user, const swim_loop_cycle *c)
{
    rows_seen *r = user;
    r->err[r->rows] = c->heading_err;
    r->cross[r->rows] = c->cross;
    r->status[r->rows++] = c->status;
    return 0;
}

static swim_status swim_script(script *s, const swim_plant_type *type, int with_ctrl,
                               int hold, rows_seen *rows, swim_loop_result *r)
{
    swim_route route;
    swim_route_settings rs = {0.05, 0.3, 0};
    swim_point start = {0, 0}, wp[1] = {{0, 1}};
    swim_route_init(&route, &rs, start, wp, 1);
    swim_course course = {swim_course_from_route, &route, swim_course_peek_route,
                          swim_course_pass_route};
    /* a heading sensor with a bias, around it */
    swim_sensor_settings sensor;
    swim_sensor_settings_default(&sensor);
    sensor.heading_bias = 0.01;
    swim_plant *plant;
    assert_int_equal(swim_plant_sensed_new(swim_plant_make(type, s), &sensor, &plant), SWIM_OK);
    swim_controller *ctrl = NULL;
    static swim_gait g;
    swim_ctrl_config cc = {0};
    cc.schedule = &g;
    swim_gait_add(&g, 4, 4, 1);
    char why[100];
    if (with_ctrl)
        assert_int_equal(swim_controller_new(&swim_ctrl_open, &cc, NULL, &ctrl, why, sizeof why),
                         SWIM_OK);
    swim_loop_config cfg = {0};
    swim_loop_settings_default(&cfg.set);
    cfg.set.hold_cycles = hold;
    cfg.on_cycle = keep_row;
    cfg.user = rows;
    swim_status st = swim_loop_run(&cfg, plant, ctrl, &course, r);
    swim_controller_free(ctrl);
    swim_plant_free(plant);
    return st;
}

/* The tallies on known cycles: heading RMS and max over the course's
 * cycles, the settled RMS from cycle 5, the cross-track RMS over the same
 * cycles (hold cycles counted in none), and the course completed. */
static void loop_tallies_known_cycles(void **state)
{
    (void)state;
    script s = {0};
    const int n = 8; /* the last one reaches the waypoint */
    double sh = 0, sh5 = 0, sc = 0, mx = 0;
    for (int k = 0; k < n + 2; k++) {
        s.e[k] = 0.01 * (k + 1) * (k % 2 ? -1 : 1);
        s.c[k] = 0.002 * (k - 3);
        s.y[k] = k < n ? (k + 1.0) / n : 1.2 + 0.1 * k;
        if (k < n) {
            sh += s.e[k] * s.e[k];
            sc += s.c[k] * s.c[k];
            sh5 += k >= 5 ? s.e[k] * s.e[k] : 0;
            mx = fmax(mx, fabs(s.e[k]));
        }
    }
    rows_seen rows = {0};
    swim_loop_result r;
    assert_int_equal(swim_script(&s, &scripted, 1, 2, &rows, &r), SWIM_OK);
    assert_int_equal(r.stop, SWIM_STOP_COMPLETED);
    assert_true(r.completed);
    assert_int_equal(r.cycles, n);
    assert_int_equal(rows.rows, n + 2); /* the hold's rows are written, not tallied */
    assert_string_equal(rows.status[n], "hold");
    assert_string_equal(rows.status[0], "open");
    assert_near(r.heading_rms, sqrt(sh / n), 1e-15);
    assert_near(r.heading_rms_settled, sqrt(sh5 / (n - 5)), 1e-15);
    assert_near(r.heading_max, mx, 1e-15);
    assert_near(r.cross_rms, sqrt(sc / n), 1e-15);
    for (int k = 0; k < n; k++) {
        assert_near(rows.err[k], s.e[k], 1e-12);
        assert_near(rows.cross[k], s.c[k], 1e-12);
    }
    assert_near(r.time, 2.0 * (n + 2), 0);
    assert_int_equal(s.started, 1);
    assert_int_equal(s.stopped, 1);
    /* a report that stands for three cycles (two reports lost) counts three times */
    script s3 = s;
    s3.w[2] = 3;
    memset(&rows, 0, sizeof rows);
    assert_int_equal(swim_script(&s3, &scripted, 1, 0, &rows, &r), SWIM_OK);
    assert_int_equal(r.cycles, n + 2);
    assert_near(r.heading_rms, sqrt((sh + 2 * s.e[2] * s.e[2]) / (n + 2)), 1e-15);
    assert_near(r.cross_rms, sqrt((sc + 2 * s.c[2] * s.c[2]) / (n + 2)), 1e-15);
}

/* A plant that fails ends the run with its own account and reason; a
 * plant that decides runs without a controller (and its guide gives the
 * course's reference where the robot is), never with one. */
static void loop_plants_fail_and_decide(void **state)
{
    (void)state;
    script s = {0};
    for (int k = 0; k < 16; k++) {
        s.y[k] = 0.1 * (k + 1);
        s.c[k] = 0.01;
    }
    s.n_fail = 3;
    rows_seen rows = {0};
    swim_loop_result r;
    assert_int_equal(swim_script(&s, &scripted, 1, 0, &rows, &r), SWIM_ERR_IO);
    assert_int_equal(r.stop, SWIM_STOP_NO_PROGRESS);
    assert_string_equal(r.failure, "the script ran out");
    assert_int_equal(r.cycles, 2);
    assert_int_equal(s.stopped, 1);
    script d = s;
    d.n_fail = 0;
    d.stopped = 0;
    memset(&rows, 0, sizeof rows);
    assert_int_equal(swim_script(&d, &scripted_deciding, 0, 0, &rows, &r), SWIM_OK);
    assert_string_equal(rows.status[0], "scripted");
    assert_true(r.completed);
    /* at (-0.01, y) the LOS reference turns back to the leg: atan(0.01/0.3) */
    assert_near(d.guided[0], -atan2(0.01, 0.3), 1e-12);
    memset(&rows, 0, sizeof rows);
    assert_int_equal(swim_script(&d, &scripted_deciding, 1, 0, &rows, &r), SWIM_ERR_INVALID);
    assert_int_equal(rows.rows, 0);
}

/* The paper robot's full model (no samples) seen through the simulated
 * sensors. */
static swim_plant *sensed_paper(const swim_sensor_settings *sensor)
{
    swim_model_config mc = {0};
    mc.robot = paper;
    mc.amplitude = A45;
    swim_sim_settings_default(&mc.sim);
    mc.sim.sample_dt = 0;
    swim_plant *model, *plant;
    assert_int_equal(swim_plant_model_new(&mc, &model), SWIM_OK);
    assert_int_equal(swim_plant_sensed_new(model, sensor, &plant), SWIM_OK);
    return plant;
}

static swim_loop_result hold_with(const swim_controller_type *kind, double noise_deg,
                                  int force_stop, swim_report *report)
{
    swim_route route;
    swim_route_settings rs = {0.1, 0.5, 0};
    swim_point start = {0, 0}, wp[1] = {{0, 1.5}};
    swim_route_init(&route, &rs, start, wp, 1);
    swim_course course = {swim_course_from_route, &route, swim_course_peek_route,
                          swim_course_pass_route};
    swim_ctrl_config cc = {0};
    cc.map = &map;
    cc.turns = &table;
    swim_ctrl_settings all;
    swim_ctrl_settings_default(&all);
    swim_ctrl_mpc_settings *m = swim_ctrl_settings_of(&all, &swim_ctrl_mpc);
    m->mpc.max_time = 0; /* the same decisions under valgrind as without */
    swim_controller *ctrl;
    char why[200];
    assert_int_equal(swim_controller_new(kind, &cc, swim_ctrl_settings_get(&all, kind), &ctrl, why,
                                         sizeof why), SWIM_OK);
    if (force_stop)
        swim_ctrl_mpc_testing_stop_after(ctrl, force_stop);
    swim_sensor_settings sensor;
    swim_sensor_settings_default(&sensor);
    sensor.heading_noise = noise_deg * DEG;
    sensor.seed = 11;
    swim_plant *plant = sensed_paper(&sensor);
    swim_loop_config s = {0};
    swim_loop_settings_default(&s.set);
    s.set.max_time = 100;
    swim_loop_result r;
    assert_int_equal(swim_loop_run(&s, plant, ctrl, &course, &r), SWIM_OK);
    swim_report_init(report);
    swim_controller_report(ctrl, report);
    swim_plant_free(plant);
    swim_controller_free(ctrl);
    return r;
}

static swim_loop_result hold(const swim_controller_type *kind, double noise_deg,
                             swim_report *report)
{
    return hold_with(kind, noise_deg, 0, report);
}

/* The square of scenarios/square.ini with the MPC, on the model as swim
 * run swims it or decided a cycle ahead as a live robot is; the gaits the
 * ahead plant swam, cycle by cycle, into swum (NULL: not kept). */
typedef struct {
    double omega[200][2];
    int n;
} swum_gaits;

static int keep_gait(void *user, const swim_loop_cycle *c)
{
    swum_gaits *g = user;
    if (g && g->n < 200) {
        g->omega[g->n][0] = c->omega1;
        g->omega[g->n][1] = c->omega2;
        g->n++;
    }
    return 0;
}

static swim_loop_result square_with(int ahead, swum_gaits *gaits)
{
    swim_route route;
    swim_route_settings rs = {0.1, 0.3, 0};
    swim_point start = {0, 0}, wp[4] = {{0, 1}, {-1, 1}, {-1, 0}, {0, 0}};
    swim_route_init(&route, &rs, start, wp, 4);
    swim_course course = {swim_course_from_route, &route, swim_course_peek_route,
                          swim_course_pass_route};
    swim_ctrl_config cc = {0};
    cc.map = &map;
    cc.turns = &table;
    swim_ctrl_mpc_settings m;
    swim_ctrl_mpc.settings_default(&m);
    m.mpc.max_time = 0;
    swim_controller *ctrl;
    char why[200];
    assert_int_equal(swim_controller_new(&swim_ctrl_mpc, &cc, &m, &ctrl, why, sizeof why),
                     SWIM_OK);
    swim_model_config mc = {0};
    mc.robot = paper;
    mc.amplitude = A45;
    mc.ahead = ahead;
    swim_sim_settings_default(&mc.sim);
    mc.sim.sample_dt = 0;
    swim_plant *plant;
    assert_int_equal(swim_plant_model_new(&mc, &plant), SWIM_OK);
    assert_int_equal(swim_plant_type_of(plant)->lead, ahead);
    swim_loop_config s = {0};
    swim_loop_settings_default(&s.set);
    s.set.max_time = 300;
    s.on_cycle = keep_gait;
    s.user = gaits;
    swim_loop_result r;
    assert_int_equal(swim_loop_run(&s, plant, ctrl, &course, &r), SWIM_OK);
    assert_int_equal(swim_route_reached(&route), 4);
    swim_plant_free(plant);
    swim_controller_free(ctrl);
    return r;
}

/* A robot whose next cycle has begun when the last one's measurement
 * arrives is decided a cycle ahead: the MPC starts its horizon after the
 * committed cycle, predicted on the map, and takes the leg the course
 * will have switched to. It swims the square within 1.4 times the
 * cross-track error of a decision each cycle (measured: 1.30; without the
 * switch taken a cycle early, 2.5), and 1.2 times its heading error
 * (1.09; without, 1.8). */
static void a_robot_decided_a_cycle_ahead_swims_the_square(void **state)
{
    (void)state;
    swum_gaits g = {0};
    swim_loop_result now = square_with(0, NULL), ahead = square_with(1, &g);
    assert_true(now.completed && ahead.completed);
    assert_true(ahead.cross_rms <= 1.4 * now.cross_rms);
    assert_true(ahead.heading_rms <= 1.2 * now.heading_rms);
    /* the model swam the gait given a cycle before: at least one turn */
    int turns = 0;
    for (int k = 0; k < g.n; k++)
        turns += fabs(g.omega[k][0] - g.omega[k][1]) > 1;
    assert_true(turns >= 3);
}

/* NLopt failing every cycle: every decision falls back to the baseline,
 * each is counted, and the course is still swum. */
static void solver_failing_every_cycle_falls_back(void **state)
{
    (void)state;
    swim_report rep;
    swim_loop_result r = hold_with(&swim_ctrl_mpc, 0, 1, &rep);
    assert_true(r.completed);
    assert_int_equal(swim_report_get(&rep, "fallbacks", -1), r.cycles);
    assert_true(r.heading_rms < 5 * DEG);
}

/* The simulated tracker tells its noise as a live drive measures it on
 * the poses at rest before the run (30 of them): on the first cycle only,
 * within 30 % of position_noise; a noise-free tracker tells nothing. */
static void the_simulated_tracker_tells_its_noise_at_rest(void **state)
{
    (void)state;
    for (int noisy = 0; noisy < 2; noisy++) {
        swim_sensor_settings sensor;
        swim_sensor_settings_default(&sensor);
        sensor.position_noise = noisy ? 0.01 : 0;
        sensor.seed = 5;
        swim_plant *plant = sensed_paper(&sensor);
        assert_int_equal(swim_plant_start(plant, (swim_pose){0, 0, 0}), SWIM_OK);
        for (int k = 0; k < 3; k++) {
            swim_plant_command cmd = {.omega1 = 5, .omega2 = 5};
            swim_plant_cycle c;
            c.pose_noise = NAN;
            assert_int_equal(swim_plant_advance(plant, &cmd, &c), SWIM_OK);
            if (noisy && k == 0) {
                if (!(c.pose_noise > 0.007 && c.pose_noise < 0.013))
                    fail_msg("the tracker's noise at rest: %g m for 0.01", c.pose_noise);
            } else {
                assert_true(isnan(c.pose_noise));
            }
        }
        swim_plant_free(plant);
    }
}

/* The straight-hold target (1 deg RMS after 5 cycles) with margin,
 * MPC at least as good as PID, both with and without a noisy sensor; open
 * loop keeps the start-up offset. The MPC reports its solve times (a
 * median between 1 us and its whole NLopt budget's worth) and NLopt's
 * results, one a cycle and start; the PID reports nothing of the kind. */
static void closed_loop_holds_heading(void **state)
{
    (void)state;
    swim_report rm, rp, ro;
    swim_loop_result mpc = hold(&swim_ctrl_mpc, 0, &rm), pid = hold(&swim_ctrl_pid, 0, &rp),
                     open = hold(&swim_ctrl_open, 0, &ro);
    assert_true(mpc.completed && pid.completed);
    assert_true(mpc.heading_rms_settled < 0.8 * DEG);
    assert_true(mpc.heading_rms <= pid.heading_rms);
    assert_true(open.heading_rms_settled > 5 * DEG);
    assert_int_equal(swim_report_get(&rm, "fallbacks", -1), 0);
    double median = swim_report_get(&rm, "solve_us_median", -1);
    assert_true(median >= 1 && median < 1e6);
    assert_true(swim_report_get(&rm, "solve_us_max", -1) >= median);
    assert_int_equal(rp.n, 0); /* no solve median of 0 us, no fallbacks */
    assert_int_equal(ro.n, 0);
    long results = 0;
    for (int i = 0, in = 0; i < rm.n; i++) { /* the numbers of the group nlopt_results */
        if (rm.fig[i].kind == SWIM_FIG_BEGIN)
            in = strcmp(rm.fig[i].name, "nlopt_results") == 0;
        else if (rm.fig[i].kind == SWIM_FIG_END)
            in = 0;
        else if (in)
            results += (long)rm.fig[i].number;
    }
    assert_true(results >= mpc.cycles); /* NLopt ran every cycle, from each start */
    swim_loop_result mn = hold(&swim_ctrl_mpc, 2, &rm), pn = hold(&swim_ctrl_pid, 2, &rp);
    assert_true(mn.completed);
    assert_true(mn.heading_rms <= pn.heading_rms);
    /* 2.80 deg before the first cycles from rest; over 12 seeds of a line
     * with this noise the mean is 2.57 deg before, 2.83 after: the current
     * known sooner, a noisier heading than heading_sigma says moves the
     * bias more */
    assert_true(mn.heading_rms < 3.2 * DEG);
}

/* The watch over a board: a servo that does not rock the robot as the
 * reported gait does (the map's rocking), or pulses that do not sweep the
 * gait's range, three cycles in a row; a sensor that does not see the
 * robot's rocking, five in a row; an idle board is not judged, and a good
 * cycle starts the count again. */
static void the_watch_names_servo_and_sensor(void **state)
{
    (void)state;
    swim_watch_settings ws;
    swim_watch_settings_default(&ws, &map, A45);
    swim_board_watch w;
    swim_watch_init(&w, &ws);
    double cruise = table.cruise, rock = swim_map_eval(&map, SWIM_MAP_ROCKING, cruise, cruise,
                                                        NULL, NULL);
    swim_watch_cycle good = {1, cruise, cruise, 2 * rock, 2 * rock, 2 * A45};
    swim_watch_cycle still = good, blind = good, idle = good;
    still.seen_range = 0.3 * rock; /* rocks at 15 % of the gait's rocking */
    blind.board_range = 0;
    idle.swimming = 0;
    idle.seen_range = 0;
    char why[400];
    for (int k = 0; k < 10; k++)
        assert_int_equal(swim_watch_cycle_seen(&w, &good, why, sizeof why), SWIM_STOP_COMPLETED);
    assert_int_equal(swim_watch_cycle_seen(&w, &still, why, sizeof why), SWIM_STOP_COMPLETED);
    assert_int_equal(swim_watch_cycle_seen(&w, &still, why, sizeof why), SWIM_STOP_COMPLETED);
    assert_int_equal(swim_watch_cycle_seen(&w, &good, why, sizeof why), SWIM_STOP_COMPLETED);
    assert_int_equal(swim_watch_cycle_seen(&w, &still, why, sizeof why), SWIM_STOP_COMPLETED);
    assert_int_equal(swim_watch_cycle_seen(&w, &idle, why, sizeof why), SWIM_STOP_COMPLETED);
    for (int k = 0; k < 2; k++)
        assert_int_equal(swim_watch_cycle_seen(&w, &still, why, sizeof why), SWIM_STOP_COMPLETED);
    assert_int_equal(swim_watch_cycle_seen(&w, &still, why, sizeof why), SWIM_STOP_SERVO_MISMATCH);
    assert_non_null(strstr(why, "3 cycles in a row"));
    /* pulses that do not sweep the gait (no view of the robot at all) */
    swim_watch_init(&w, &ws);
    swim_watch_cycle held = good;
    held.seen_range = NAN;
    held.command_range = 0.2 * A45;
    for (int k = 0; k < 2; k++)
        assert_int_equal(swim_watch_cycle_seen(&w, &held, why, sizeof why), SWIM_STOP_COMPLETED);
    assert_int_equal(swim_watch_cycle_seen(&w, &held, why, sizeof why), SWIM_STOP_SERVO_MISMATCH);
    assert_non_null(strstr(why, "pulses command phi"));
    /* a blind sensor, five cycles */
    swim_watch_init(&w, &ws);
    for (int k = 0; k < 4; k++)
        assert_int_equal(swim_watch_cycle_seen(&w, &blind, why, sizeof why), SWIM_STOP_COMPLETED);
    assert_int_equal(swim_watch_cycle_seen(&w, &blind, why, sizeof why), SWIM_STOP_SENSOR_FAULT);
    assert_non_null(strstr(why, "5 cycles in a row"));
    /* the strongest turn, swum by the full model: its rocking is the map's
     * less the turn the map's range holds (no fault), and a servo that
     * does a third of it is one */
    swim_sim sim;
    swim_sim_settings ss;
    swim_sim_settings_default(&ss);
    ss.sample_dt = 0;
    assert_int_equal(swim_sim_init(&sim, &paper, A45, &ss, (swim_pose){0, 0, 0}), SWIM_OK);
    double fast = map.grid.omega_max, slow = 2.1;
    swim_watch_init(&w, &ws);
    for (int k = 0; k < 12; k++) {
        swim_cycle c;
        assert_int_equal(swim_sim_cycle(&sim, fast, slow, NULL, &c), SWIM_OK);
        double end = c.state_end[SWIM_S_THETA];
        swim_watch_cycle turn = {1, fast, slow, 0, 0, 2 * A45};
        turn.seen_range = c.theta_max - c.theta_min - fabs(end - c.theta_start);
        turn.board_range = turn.seen_range;
        if (k >= 4) /* steady (from rest the first cycles rock otherwise) */
            assert_int_equal(swim_watch_cycle_seen(&w, &turn, why, sizeof why),
                             SWIM_STOP_COMPLETED);
        if (k == 11) {
            turn.seen_range /= 3;
            assert_int_equal(swim_watch_cycle_seen(&w, &turn, why, sizeof why),
                             SWIM_STOP_COMPLETED);
            assert_int_equal(swim_watch_cycle_seen(&w, &turn, why, sizeof why),
                             SWIM_STOP_COMPLETED);
            assert_int_equal(swim_watch_cycle_seen(&w, &turn, why, sizeof why),
                             SWIM_STOP_SERVO_MISMATCH);
        }
    }
    swim_sim_free(&sim);
    /* a robot that hardly rocks (a light turn of a small range) is no sensor fault */
    swim_watch_init(&w, &ws);
    swim_watch_cycle calm = good;
    calm.seen_range = 3 * M_PI / 180;
    calm.board_range = 0;
    ws.map = NULL; /* and without the map the servo is not judged on rocking */
    swim_watch_init(&w, &ws);
    for (int k = 0; k < 10; k++)
        assert_int_equal(swim_watch_cycle_seen(&w, &calm, why, sizeof why), SWIM_STOP_COMPLETED);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(headings_follow_the_model_convention),
        cmocka_unit_test(a_speed_asked_is_swum),
        cmocka_unit_test(a_crabbed_goal_is_not_crabbed_again),
        cmocka_unit_test(a_robot_decided_a_cycle_ahead_swims_the_square),
        cmocka_unit_test(line_of_sight_points_back_to_the_leg),
        cmocka_unit_test(legs_switch_on_radius_or_finish_line),
        cmocka_unit_test(progress_counts_the_finish_line),
        cmocka_unit_test(reference_wraps_around_180),
        cmocka_unit_test(bad_routes_are_refused),
        cmocka_unit_test(min_length_is_a_certified_bound),
        cmocka_unit_test(plan_steps_parse_and_expand),
        cmocka_unit_test(plan_runs_step_by_step),
        cmocka_unit_test(peeking_does_not_move_the_course),
        cmocka_unit_test(no_error_swims_straight_and_fast),
        cmocka_unit_test(large_errors_turn_hardest_the_right_way),
        cmocka_unit_test(gradient_matches_differences),
        cmocka_unit_test(a_failing_solver_falls_back_and_is_counted),
        cmocka_unit_test(a_failure_with_a_best_point_uses_it),
        cmocka_unit_test(cross_track_cost_is_bounded),
        cmocka_unit_test(preview_turns_in_time),
        cmocka_unit_test(bad_mpc_settings_are_invalid),
        cmocka_unit_test(every_kind_is_in_the_table_by_name),
        cmocka_unit_test(kinds_own_their_settings),
        cmocka_unit_test(loop_tallies_known_cycles),
        cmocka_unit_test(loop_plants_fail_and_decide),
        cmocka_unit_test(the_watch_names_servo_and_sensor),
        cmocka_unit_test(open_follows_its_schedule),
        cmocka_unit_test(closed_loop_holds_heading),
        cmocka_unit_test(the_simulated_tracker_tells_its_noise_at_rest),
        cmocka_unit_test(solver_failing_every_cycle_falls_back),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
