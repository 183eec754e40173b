/* A fleet's parts with known answers: the assignment against every
 * permutation, the CAPT spacing of straight-line moves, a formation's
 * placement, the cells' neighbours against every pair, the fitted
 * current field against a known one, the guide's
 * reference, holds and spacing, and a fleet waypoint's keys. */
#include "support.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "swim_assign.h"
#include "swim_cells.h"
#include "swim_fleet_guide.h"
#include "swim_formation.h"
#include "swim_rng.h"
#include "swim_route.h"
#include "swim_water_field.h"

/* ---- the cells ------------------------------------------------------------- */

/* 300 points over 6 m x 4 m, negative coordinates too, in cells of 0.5 m
 * and only 4 buckets as well as enough (every bucket shared by many
 * cells): around each of 200 places, every point within a cell's side is
 * found, each once, and none from outside the nine cells. */
static void the_cells_find_every_near_point(void **state)
{
    (void)state;
    enum { N = 300 };
    double x[N], y[N];
    int head[1024], next[N], near[N];
    long cx[N], cy[N];
    swim_rng rng;
    swim_rng_seed(&rng, 11);
    for (int i = 0; i < N; i++) {
        x[i] = -3 + 6 * swim_rng_uniform(&rng);
        y[i] = -1 + 4 * swim_rng_uniform(&rng);
    }
    const unsigned masks[] = {3, swim_cells_buckets(N) - 1};
    assert_int_equal(swim_cells_buckets(N), 1024);
    for (int m = 0; m < 2; m++) {
        swim_cells c = {0.5, masks[m], head, next, cx, cy, 0};
        swim_cells_fill(&c, x, y, N);
        for (int q = 0; q < 200; q++) {
            double px = -3.5 + 7 * swim_rng_uniform(&rng), py = -1.5 + 5 * swim_rng_uniform(&rng);
            int n = swim_cells_near(&c, px, py, near, N), seen[N] = {0};
            for (int k = 0; k < n; k++) {
                int j = near[k];
                seen[j]++;
                assert_true(fabs(floor(x[j] / 0.5) - floor(px / 0.5)) <= 1 &&
                            fabs(floor(y[j] / 0.5) - floor(py / 0.5)) <= 1);
            }
            for (int j = 0; j < N; j++) {
                assert_true(seen[j] <= 1);
                if (hypot(x[j] - px, y[j] - py) < 0.5)
                    assert_int_equal(seen[j], 1);
            }
        }
    }
}

/* ---- the assignment ------------------------------------------------------- */

static double best_by_permutations(const double *cost, int n, int *perm, int k, double sum)
{
    if (k == n)
        return sum;
    double best = INFINITY;
    for (int i = k; i < n; i++) {
        int t = perm[k];
        perm[k] = perm[i];
        perm[i] = t;
        best = fmin(best, best_by_permutations(cost, n, perm, k + 1, sum + cost[k * n + perm[k]]));
        perm[i] = perm[k];
        perm[k] = t;
    }
    return best;
}

/* Random 1..7 x 7 costs (some tied): the method's total is the least of
 * all n! assignments, and it is a permutation. */
static void the_assignment_is_the_least_of_all_permutations(void **state)
{
    (void)state;
    swim_rng rng;
    swim_rng_seed(&rng, 11);
    for (int trial = 0; trial < 300; trial++) {
        int n = 1 + trial % 7;
        double cost[49];
        for (int k = 0; k < n * n; k++)
            cost[k] = trial % 3 == 0 ? floor(4 * swim_rng_uniform(&rng))
                                     : 10 * swim_rng_uniform(&rng) - 3;
        int to[7], perm[7], seen[7] = {0};
        assert_int_equal(swim_assign(cost, n, to), SWIM_OK);
        double total = 0;
        for (int i = 0; i < n; i++) {
            assert_true(to[i] >= 0 && to[i] < n && !seen[to[i]]);
            seen[to[i]] = 1;
            total += cost[i * n + to[i]];
            perm[i] = i;
        }
        assert_near(total, best_by_permutations(cost, n, perm, 0, 0), 1e-9);
    }
    double bad[4] = {1, NAN, 2, 3};
    int to[2];
    assert_int_equal(swim_assign(bad, 2, to), SWIM_ERR_INVALID);
}

/* Points at least `spacing` apart, in a 2 m square. */
static void spaced_points(swim_rng *rng, int n, double spacing, swim_point *p)
{
    for (int i = 0; i < n; i++)
        for (int tries = 0;; tries++) {
            p[i] = (swim_point){2 * swim_rng_uniform(rng), 2 * swim_rng_uniform(rng)};
            int ok = 1;
            for (int j = 0; j < i && ok; j++)
                ok = hypot(p[i].x - p[j].x, p[i].y - p[j].y) >= spacing;
            if (ok || tries > 10000)
                break;
        }
}

/* CAPT: robots assigned by the least squared distance and moved together
 * along straight lines from starts to slots, both at least d apart, never
 * come closer than d / sqrt(2); the total squared distance is the least. */
static void straight_moves_keep_their_spacing(void **state)
{
    (void)state;
    swim_rng rng;
    swim_rng_seed(&rng, 5);
    double d = 0.45, least = INFINITY;
    for (int trial = 0; trial < 200; trial++) {
        int n = 2 + trial % 6;
        swim_point a[7], b[7];
        spaced_points(&rng, n, d, a);
        spaced_points(&rng, n, d, b);
        int to[7], perm[7];
        assert_int_equal(swim_formation_assign(a, b, n, to), SWIM_OK);
        double cost[49], total = 0;
        for (int i = 0; i < n; i++) {
            perm[i] = i;
            total += pow(hypot(b[to[i]].x - a[i].x, b[to[i]].y - a[i].y), 2);
            for (int j = 0; j < n; j++)
                cost[i * n + j] = pow(hypot(b[j].x - a[i].x, b[j].y - a[i].y), 2);
        }
        assert_near(total, best_by_permutations(cost, n, perm, 0, 0), 1e-9);
        for (int s = 0; s <= 100; s++) {
            double f = s / 100.0;
            for (int i = 0; i < n; i++)
                for (int j = i + 1; j < n; j++) {
                    swim_point bi = b[to[i]], bj = b[to[j]];
                    double dx = (1 - f) * (a[i].x - a[j].x) + f * (bi.x - bj.x);
                    double dy = (1 - f) * (a[i].y - a[j].y) + f * (bi.y - bj.y);
                    least = fmin(least, hypot(dx, dy));
                }
        }
    }
    if (!(least >= d / sqrt(2) - 1e-12))
        fail_msg("two robots came within %g m (d / sqrt 2 = %g)", least, d / sqrt(2));
}

static void a_slot_is_placed_right_of_and_along_the_heading(void **state)
{
    (void)state;
    swim_point ref = {1, 2};
    swim_point p = swim_formation_place(ref, 0, (swim_point){0.5, 0.25}); /* heading +y */
    assert_near(p.x, 1.5, 1e-15);
    assert_near(p.y, 2.25, 1e-15);
    p = swim_formation_place(ref, M_PI / 2, (swim_point){0.5, 0.25}); /* heading -x */
    assert_near(p.x, 1 - 0.25, 1e-15);
    assert_near(p.y, 2 + 0.5, 1e-15);
}

/* ---- the field ------------------------------------------------------------ */

/* Samples of c(p) = (0.01 + 0.02 y, -0.005 + 0.01 x) with 2 mm/s noise
 * from four robots in a square: the fit within three of its standard
 * deviations at every point, which is under 1 mm/s; the old samples go
 * with the memory, so a current that changed is taken. */
static void the_field_recovers_a_shear(void **state)
{
    (void)state;
    swim_water_field f;
    swim_water_field_init(&f, 0, 0, 60, 0.1);
    double sx, sy, ss;
    swim_water_field_at(&f, 0, 0, &sx, &sy, &ss);
    assert_true(isinf(ss));
    swim_rng rng;
    swim_rng_seed(&rng, 3);
    double corners[4][2] = {{-0.3, -0.3}, {0.3, -0.3}, {-0.3, 0.3}, {0.3, 0.3}};
    for (int k = 0; k < 12; k++)
        for (int r = 0; r < 4; r++) {
            double x = corners[r][0] + 0.05 * swim_rng_gaussian(&rng), y = corners[r][1] + 1;
            swim_field_sample s = {5.0 * k, x, y, 0.01 + 0.02 * y + 0.002 * swim_rng_gaussian(&rng),
                                   -0.005 + 0.01 * x + 0.002 * swim_rng_gaussian(&rng), 0.002};
            assert_int_equal(swim_water_field_add(&f, &s), SWIM_OK);
        }
    assert_int_equal(swim_water_field_fit(&f, 55), SWIM_OK);
    for (double x = -0.3; x <= 0.3; x += 0.15)
        for (double y = 0.7; y <= 1.3; y += 0.15) {
            double cx, cy, s;
            swim_water_field_at(&f, x, y, &cx, &cy, &s);
            double ex = cx - (0.01 + 0.02 * y), ey = cy - (-0.005 + 0.01 * x);
            if (!(hypot(ex, ey) < 3 * sqrt(2) * s && s < 0.001))
                fail_msg("at (%g, %g): off by %g m/s, sigma %g", x, y, hypot(ex, ey), s);
        }
    /* 70 s on: only the samples after 10 s count, then a step to 3 cm/s */
    for (int r = 0; r < 4; r++) {
        swim_field_sample s = {100, corners[r][0], corners[r][1] + 1, 0.03, 0, 0.001};
        swim_water_field_add(&f, &s);
    }
    assert_int_equal(swim_water_field_fit(&f, 130), SWIM_OK);
    swim_water_field_at(&f, 0, 1, &sx, &sy, &ss);
    assert_near(sx, 0.03, 1e-3);
    assert_int_equal((int)f.used, 4);
    /* the water changed for the fleet: the samples before 100 s forgotten,
     * the field unknown until the next fit, which has only the new */
    swim_field_sample late = {110, 0, 1, 0.04, 0, 0.001};
    swim_water_field_add(&f, &late);
    swim_water_field_forget_before(&f, 100);
    assert_int_equal((int)f.n, 5);
    swim_water_field_at(&f, 0, 1, &sx, &sy, &ss);
    assert_true(isinf(ss));
    assert_int_equal(swim_water_field_fit(&f, 130), SWIM_OK);
    assert_int_equal((int)f.used, 5);
    swim_field_sample nan_sample = {0, NAN, 0, 0, 0, 0.001};
    assert_int_equal(swim_water_field_add(&f, &nan_sample), SWIM_ERR_INVALID);
    swim_water_field_free(&f);
}

/* Robots in a line along x (within 1 cm of it) say little of the
 * gradient along y: the prior keeps it near zero there, where a plain fit
 * reads the noise over 1 cm as a gradient. */
static void a_line_of_robots_reads_no_gradient_across_it(void **state)
{
    (void)state;
    swim_water_field f;
    swim_water_field_init(&f, 0, 0, 1000, 0.01);
    swim_rng rng;
    swim_rng_seed(&rng, 9);
    for (int k = 0; k < 200; k++) {
        double x = -0.75 + 0.3 * (k % 6), y = 0.01 * (2 * swim_rng_uniform(&rng) - 1);
        swim_field_sample s = {k, x, y, 0.02 + 0.002 * swim_rng_gaussian(&rng),
                               0.002 * swim_rng_gaussian(&rng), 0.002};
        swim_water_field_add(&f, &s);
    }
    assert_int_equal(swim_water_field_fit(&f, 200), SWIM_OK);
    /* with the prior 0.004 and 0.006 1/s here, without it 0.024 and 0.035 */
    assert_true(fabs(f.theta[3]) < 0.012 && fabs(f.theta[5]) < 0.012); /* d/dy */
    swim_water_field_free(&f);
}

/* ---- the guide -------------------------------------------------------------- */

static swim_fleet_settings fleet;
static swim_waypoints wps;

/* Two robots abreast 0.5 m apart, a formation of the same, the path 2 m
 * up; the second waypoint optional with a hold. */
static void two_abreast(double hold)
{
    swim_fleet_settings_default(&fleet);
    fleet.n = 2;
    fleet.x[0] = -0.25, fleet.x[1] = 0.25;
    fleet.n_formations = 1;
    snprintf(fleet.formation[0].name, SWIM_NAME_MAX, "pair");
    fleet.formation[0].n = 2;
    fleet.formation[0].slot[0] = (swim_point){-0.25, 0};
    fleet.formation[0].slot[1] = (swim_point){0.25, 0};
    memset(&wps, 0, sizeof wps);
    wps.n = hold > 0 ? 2 : 1;
    wps.point[0] = (swim_point){0, 2};
    snprintf(wps.formation[0], SWIM_NAME_MAX, "pair");
    wps.point[1] = (swim_point){0, 3};
    wps.hold[0] = hold;
}

static const swim_fleet_speeds speeds = {0.06, 0.01};

/* In their slots in still water: along the path at the formation's speed,
 * every robot on its own slot's line. Behind its slot, a robot is asked
 * for more speed and the reference slows for it. */
static void robots_in_their_slots_swim_at_the_formations_speed(void **state)
{
    (void)state;
    two_abreast(0);
    swim_fleet_guide *g = swim_fleet_guide_new(&fleet, &wps, 0.24, 0.03, speeds);
    assert_non_null(g);
    swim_goal goal;
    int target;
    for (int k = 0; k <= 10; k++) { /* robots keep up exactly */
        double t = k, y = 0.03 * t;
        swim_fleet_guide_seen(g, 0, t, -0.25, y);
        swim_fleet_guide_seen(g, 1, t, 0.25, y);
        assert_int_equal(swim_fleet_guide_goal(g, 0, t, 0, 0, &goal, &target), 0);
    }
    assert_near(goal.heading_ref, 0, 1e-9);
    assert_near(goal.speed, 0.03, 1e-9);
    assert_int_equal(target, 0);
    double ref_heading;
    swim_point ref = swim_fleet_guide_reference(g, &ref_heading);
    assert_near(ref.y, 0.3, 1e-9);
    /* robot 1 falls 0.3 m behind: it is asked for more, the reference waits */
    swim_fleet_guide_seen(g, 1, 11, 0.25, 0.33 - 0.3);
    assert_int_equal(swim_fleet_guide_goal(g, 1, 11, 0, 0, &goal, &target), 0);
    /* 0.27 m behind its slot when the reference moves on: its pace
     * 1 - (0.27 - 0.12) / 0.48; the robot's speed the slot's so slowed
     * plus its gap over pursuit_time, at most 0.6 of the top speed */
    double pace = 1 - (0.27 - 0.12) / 0.48;
    ref = swim_fleet_guide_reference(g, NULL);
    assert_near(ref.y, 0.30 + 0.03 * pace, 1e-9);
    assert_near(goal.speed, 0.03 * pace + fmin(0.6 * 0.06, (ref.y - 0.03) / fleet.pursuit_time),
                1e-9);
    swim_fleet_guide_free(g);
}

/* The start is a transition until every robot has been seen swimming in
 * its slot: a fleet just put in the water, in its slots, is not yet a
 * formation held (a live fleet's first robot decides before the others
 * have swum; it must not count their first cycles' drift as held). */
static void the_start_is_held_only_once_swum(void **state)
{
    (void)state;
    two_abreast(0);
    swim_fleet_guide *g = swim_fleet_guide_new(&fleet, &wps, 0.24, 0.03, speeds);
    swim_goal goal;
    int target;
    swim_fleet_state st;
    swim_fleet_guide_goal(g, 0, 0.01, 0, 0, &goal, &target); /* robot 1 decides at once */
    swim_fleet_guide_state(g, &st);
    assert_true(st.transition);
    swim_fleet_guide_seen(g, 0, 1.2, -0.25, 0.036); /* one has swum a cycle */
    swim_fleet_guide_goal(g, 0, 1.2, 0, 0, &goal, &target);
    swim_fleet_guide_state(g, &st);
    assert_true(st.transition);
    swim_fleet_guide_seen(g, 1, 1.3, 0.25, 0.039); /* both, in their slots */
    swim_fleet_guide_goal(g, 1, 1.3, 0, 0, &goal, &target);
    swim_fleet_guide_state(g, &st);
    assert_false(st.transition);
    swim_fleet_guide_free(g);
}

/* In a current across the path, a robot on its slot is asked for the
 * velocity through the water that holds its course: v - c, its heading
 * (crabbed already) and its speed; the line is the course's. */
static void the_current_is_in_the_speed_asked(void **state)
{
    (void)state;
    two_abreast(0);
    swim_fleet_guide *g = swim_fleet_guide_new(&fleet, &wps, 0.24, 0.03, speeds);
    swim_goal goal;
    int target;
    for (int k = 0; k <= 5; k++) {
        swim_fleet_guide_seen(g, 0, k, -0.25, 0.03 * k);
        swim_fleet_guide_seen(g, 1, k, 0.25, 0.03 * k);
        swim_fleet_guide_goal(g, 0, k, 0.02, 0, &goal, &target);
    }
    assert_near(goal.heading_ref, swim_heading_of(-0.02, 0.03), 1e-9);
    assert_true(goal.crabbed);
    assert_near(goal.leg.ux, 0, 1e-12);
    assert_near(goal.leg.uy, 1, 1e-12);
    assert_near(goal.speed, hypot(0.03, 0.02), 1e-9);
    swim_fleet_guide_free(g);
}

/* A hold: the reference stays at its waypoint for the hold's time, the
 * fleet is holding meanwhile, and the course is done after the last. */
static void a_hold_keeps_the_reference_on_station(void **state)
{
    (void)state;
    two_abreast(30);
    swim_fleet_guide *g = swim_fleet_guide_new(&fleet, &wps, 0.24, 0.05, speeds);
    swim_goal goal;
    int target, done = 0;
    double held = 0, t = 0;
    swim_fleet_state st;
    for (; t < 400 && !done; t += 0.5) {
        swim_point a = swim_fleet_guide_slot(g, 0, NULL), b = swim_fleet_guide_slot(g, 1, NULL);
        swim_fleet_guide_seen(g, 0, t, a.x, a.y); /* robots exactly in their slots */
        swim_fleet_guide_seen(g, 1, t, b.x, b.y);
        done = swim_fleet_guide_goal(g, 0, t, 0, 0, &goal, &target);
        swim_fleet_guide_state(g, &st);
        if (st.holding) {
            held += 0.5;
            swim_point r = swim_fleet_guide_reference(g, NULL);
            assert_near(r.y, 2, 1e-12);
        }
    }
    assert_true(done);
    assert_near(held, 30, 1.0);
    swim_point r = swim_fleet_guide_reference(g, NULL);
    assert_near(r.y, 3, 1e-12);
    swim_fleet_guide_free(g);
}

/* A robot swept past its neighbour (tracked at 0.6 m, its slot at -0.25,
 * the neighbour at 0.25 in its own): the way back runs through the
 * neighbour, so the guide turns them aside, each taking half; the
 * velocities they are given would not bring the two within the
 * separation for the next 6 s (the straight way back would, in 3 s). */
static void a_robot_in_the_way_is_passed_aside(void **state)
{
    (void)state;
    two_abreast(0);
    wps.point[0] = (swim_point){0, 0};
    swim_fleet_guide *g = swim_fleet_guide_new(&fleet, &wps, 0.24, 0.03, speeds);
    swim_fleet_guide_seen(g, 0, 0, -0.25, 0);
    swim_fleet_guide_seen(g, 1, 0, 0.25, 0);
    swim_fleet_guide_seen(g, 0, 1, 0.6, 0.01);
    swim_fleet_guide_seen(g, 1, 1, 0.25, 0);
    swim_goal ga, gb;
    int target;
    assert_int_equal(swim_fleet_guide_goal(g, 0, 1, 0, 0, &ga, &target), 0);
    assert_int_equal(swim_fleet_guide_goal(g, 1, 1, 0, 0, &gb, &target), 0);
    double va = ga.speed > 0 ? ga.speed : speeds.top, ax, ay;
    double vb = gb.speed > 0 ? gb.speed : speeds.top, bx, by;
    swim_heading_dir(ga.heading_ref, &ax, &ay);
    swim_heading_dir(gb.heading_ref, &bx, &by);
    double least = INFINITY, straight = INFINITY;
    for (double t = 0; t <= 6; t += 0.05) {
        least = fmin(least, hypot(0.6 + (va * ax - vb * bx) * t - 0.25,
                                  0.01 + (va * ay - vb * by) * t));
        straight = fmin(straight, hypot(0.6 - 0.036 * t - 0.25, 0.01));
    }
    assert_true(straight < 0.24);
    if (!(least >= 0.24))
        fail_msg("passing: they come within %g m", least);
    swim_fleet_guide_free(g);
}

/* ---- a fleet waypoint ------------------------------------------------------- */

static swim_status wp(swim_waypoints *w, const char *value, char *why)
{
    swim_ini_entry e;
    memset(&e, 0, sizeof e);
    e.section = "waypoints";
    e.key = "wp";
    e.value = (char *)value;
    e.file = "t.ini";
    e.line = 1;
    swim_section_part p = swim_waypoints_part;
    const swim_custom_key *c = NULL;
    const swim_key *k;
    assert_true(swim_section_find(&p, "wp", &k, &c));
    return c->parse(w, &e, why, 300);
}

static void a_fleet_waypoint_names_its_formation_and_hold(void **state)
{
    (void)state;
    swim_waypoints w;
    memset(&w, 0, sizeof w);
    char why[300];
    assert_int_equal(wp(&w, "1 2", why), SWIM_OK);
    assert_int_equal(wp(&w, "0 1.5 wedge", why), SWIM_OK);
    assert_int_equal(wp(&w, "0 3 circle hold=60", why), SWIM_OK);
    assert_int_equal(wp(&w, "0 4  hold=5", why), SWIM_OK);
    assert_int_equal(w.n, 4);
    assert_string_equal(w.formation[0], "");
    assert_string_equal(w.formation[1], "wedge");
    assert_string_equal(w.formation[2], "circle");
    assert_near(w.hold[2], 60, 0);
    assert_near(w.hold[3], 5, 0);
    assert_int_equal(w.n_named, 3);
    const char *bad[] = {"0 1 a b", "0 1 hold=-1", "0 1 hold=x", "0 1 9lives", "0 1 hold=nan"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_int_equal(wp(&w, bad[i], why), SWIM_ERR_INVALID);
        assert_true(strlen(why) > 0);
    }
    assert_int_equal(w.n, 4);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(the_cells_find_every_near_point),
        cmocka_unit_test(the_assignment_is_the_least_of_all_permutations),
        cmocka_unit_test(straight_moves_keep_their_spacing),
        cmocka_unit_test(a_slot_is_placed_right_of_and_along_the_heading),
        cmocka_unit_test(the_field_recovers_a_shear),
        cmocka_unit_test(a_line_of_robots_reads_no_gradient_across_it),
        cmocka_unit_test(robots_in_their_slots_swim_at_the_formations_speed),
        cmocka_unit_test(the_current_is_in_the_speed_asked),
        cmocka_unit_test(the_start_is_held_only_once_swum),
        cmocka_unit_test(a_hold_keeps_the_reference_on_station),
        cmocka_unit_test(a_robot_in_the_way_is_passed_aside),
        cmocka_unit_test(a_fleet_waypoint_names_its_formation_and_hold),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
