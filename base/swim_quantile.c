/* The sample quantile of type 7: one definition, one place. */
#include "swim_quantile.h"

#include <math.h>
#include <stdlib.h>

static int increasing(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

void swim_sort_doubles(double *v, long n)
{
    if (n > 1)
        qsort(v, (size_t)n, sizeof *v, increasing);
}

double swim_quantile_nth(double (*nth)(const void *user, long i), const void *user, long n,
                         double p)
{
    if (n <= 0)
        return NAN;
    double h = p * (double)(n - 1);
    long i = (long)h;
    if (i >= n - 1)
        return nth(user, n - 1);
    double lo = nth(user, i), hi = nth(user, i + 1);
    return lo + (h - (double)i) * (hi - lo);
}

static double array_nth(const void *user, long i)
{
    return ((const double *)user)[i];
}

double swim_quantile_sorted(const double *sorted, long n, double p)
{
    return swim_quantile_nth(array_nth, sorted, n, p);
}
