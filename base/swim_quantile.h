/* The one quantile of the project, for every median and percentile a
 * summary, a report, a table or a plot gives: the sample quantile of
 * Hyndman and Fan's type 7 (R's default, numpy's): of n values in order
 * x[0] <= ... <= x[n-1], the p-quantile is x[h] interpolated linearly
 * between its neighbours, h = p (n - 1). The median of an even count is
 * the mean of the middle two; p = 0 is the least, p = 1 the greatest. */
#ifndef SWIM_QUANTILE_H
#define SWIM_QUANTILE_H

/* Sorts v[0..n) in increasing order (NaN-free values). */
void swim_sort_doubles(double *v, long n);

/* The p-quantile of sorted[0..n), NAN when n = 0. */
double swim_quantile_sorted(const double *sorted, long n, double p);

/* The same of values kept elsewhere (a histogram's): nth(user, i) is the
 * i-th smallest of the n. */
double swim_quantile_nth(double (*nth)(const void *user, long i), const void *user, long n,
                         double p);

#endif
