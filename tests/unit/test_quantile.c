/* The one quantile (base/swim_quantile.h): the sample quantile of type 7,
 * checked against the values R's quantile() and numpy's percentile() give,
 * against GSL's gsl_stats_quantile_from_sorted_data (the same definition,
 * another code), at its ends, on a histogram as on the values themselves,
 * and in order. */
#include "support.h"

#include <stdlib.h>

#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>

#include "swim_quantile.h"
#include "swim_rng.h"

/* R: quantile(1:10, c(0.1, 0.25, 0.5, 0.9)) = 1.9 3.25 5.5 9.1 */
static void type_seven_as_r_gives_it(void **state)
{
    (void)state;
    double x[10] = {7, 3, 10, 1, 5, 9, 2, 8, 4, 6};
    swim_sort_doubles(x, 10);
    for (int i = 0; i < 10; i++)
        assert_near(x[i], i + 1, 0);
    assert_near(swim_quantile_sorted(x, 10, 0.1), 1.9, 1e-12);
    assert_near(swim_quantile_sorted(x, 10, 0.25), 3.25, 1e-12);
    assert_near(swim_quantile_sorted(x, 10, 0.5), 5.5, 1e-12);
    assert_near(swim_quantile_sorted(x, 10, 0.9), 9.1, 1e-12);
    /* an odd count's median is its middle value */
    double y[5] = {-2, 0.5, 4, 8, 100};
    assert_near(swim_quantile_sorted(y, 5, 0.5), 4, 0);
}

static void the_ends_are_the_least_and_the_greatest(void **state)
{
    (void)state;
    double x[4] = {-1.5, 0, 2, 2.5};
    assert_near(swim_quantile_sorted(x, 4, 0), -1.5, 0);
    assert_near(swim_quantile_sorted(x, 4, 1), 2.5, 0);
    double one = 42;
    assert_near(swim_quantile_sorted(&one, 1, 0.37), 42, 0);
    assert_true(isnan(swim_quantile_sorted(NULL, 0, 0.5)));
}

/* A histogram's i-th value, as the tracker's ages are kept. */
typedef struct {
    const long *count;
    int bins;
} histogram;

static double bin_nth(const void *user, long i)
{
    const histogram *h = user;
    long seen = 0;
    for (int b = 0; b < h->bins; b++)
        if ((seen += h->count[b]) > i)
            return b;
    return h->bins - 1;
}

/* The same definition on counts as on the values they count, and in
 * order in p between the least and the greatest. */
static void a_histogram_and_its_values_agree(void **state)
{
    (void)state;
    swim_rng rng;
    swim_rng_seed(&rng, 17);
    long count[20] = {0};
    double v[500];
    for (int i = 0; i < 500; i++) {
        int b = (int)(20 * swim_rng_uniform(&rng) * swim_rng_uniform(&rng));
        count[b]++;
        v[i] = b;
    }
    swim_sort_doubles(v, 500);
    histogram h = {count, 20};
    double last = -1;
    for (double p = 0; p <= 1.0001; p += 0.01) {
        double q = swim_quantile_sorted(v, 500, p);
        assert_near(swim_quantile_nth(bin_nth, &h, 500, p), q, 1e-12);
        assert_true(q >= last && q >= v[0] && q <= v[499]);
        last = q;
    }
}

static void gsl_agrees(void **state)
{
    (void)state;
    swim_rng rng;
    swim_rng_seed(&rng, 5);
    for (int n = 1; n <= 64; n++) {
        double v[64], w[64];
        for (int i = 0; i < n; i++)
            v[i] = w[i] = swim_rng_gaussian(&rng) * 3 + (i % 4 == 0 ? 1e3 : 0);
        swim_sort_doubles(v, n);
        gsl_sort(w, 1, (size_t)n);
        for (int i = 0; i < n; i++)
            assert_near(v[i], w[i], 0);
        for (double p = 0; p <= 1; p += 0.0625)
            assert_near(swim_quantile_sorted(v, n, p),
                        gsl_stats_quantile_from_sorted_data(w, 1, (size_t)n, p), 1e-12);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(type_seven_as_r_gives_it),
        cmocka_unit_test(the_ends_are_the_least_and_the_greatest),
        cmocka_unit_test(a_histogram_and_its_values_agree),
        cmocka_unit_test(gsl_agrees),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
