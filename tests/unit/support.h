/* Shared by the unit tests: CMocka, a double-precision closeness check
 * (CMocka's assert_float_equal compares floats), and small model helpers. */
#ifndef SWIM_TEST_SUPPORT_H
#define SWIM_TEST_SUPPORT_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "swim_map.h"
#include "swim_sim.h"

#define assert_near(a, b, tol)                                                  \
    do {                                                                        \
        double a_ = (a), b_ = (b), t_ = (tol);                                  \
        if (!(fabs(a_ - b_) <= t_))                                             \
            fail_msg("%s = %.17g vs %s = %.17g: |diff| %.3g > %.3g", #a, a_,   \
                     #b, b_, fabs(a_ - b_), t_);                                \
    } while (0)

#define DEG (M_PI / 180.0)

/* The paper preset, default servo, tight tolerances, no samples. */
void test_setup_paper(swim_robot *r, swim_sim_settings *s, double rtol);

/* Swims n cycles of (w1, w2) from rest at the origin; the last two cycles
 * go to last and prev (either may be NULL). */
swim_status test_swim(const swim_robot *r, double amplitude,
                      const swim_sim_settings *s, double w1, double w2, int n,
                      swim_cycle *last, swim_cycle *prev);

/* Swims n cycles of (w1, w2) on from where sim is. */
swim_status test_cycles(swim_sim *sim, int n, double w1, double w2);

/* "By hand": a new simulation of robot r in the settings s, started from
 * from's state, time and cycle count, swum n cycles of (w1, w2); its end
 * state (SI) into end. */
swim_status test_swim_on(const swim_robot *r, double amplitude, const swim_sim_settings *s,
                         const swim_sim *from, int n, double w1, double w2, double *end);

/* The paper robot's map at A = 45 deg and the 5.8 rad/s servo, on a
 * points x points grid with h0_points transient nodes (and the robot). */
swim_status test_paper_map(swim_robot *paper, int points, int h0_points, swim_map *map);

#endif
