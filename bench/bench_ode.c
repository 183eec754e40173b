/* Work-precision of the integrator on the full model (omega1 = 7,
 * omega2 = 4 rad/s, 50 cycles from rest): swimctl's driver with each of its
 * methods (DOPRI5, ours; rk8pd, GSL's stepper) against GSL odeiv2 (rkf45,
 * rk8pd, msbdf) and SUNDIALS CVODE (Adams, BDF) over a ladder of
 * tolerances; the error of the final state against a reference solved at
 * 1e-13 by our DOPRI5 and by GSL's own rk8pd driver, which must agree.
 * Prints Markdown tables and the time ratios to the best library method at
 * matched error levels. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "ode_problem.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

enum { OURS, OURS_DOPRI5, RKF45, RK8PD, MSBDF, ADAMS, BDF, NMETHODS };
static const char *const names[NMETHODS] = {"swimctl rk8pd (GSL's stepper, our driver; default)",
                                            "swimctl dopri5 (ours)",
                                            "GSL rkf45", "GSL rk8pd", "GSL msbdf",
                                            "CVODE Adams", "CVODE BDF"};

static int solve(int m, double rtol, double *y, bench_problem *p)
{
    bench_problem_init(p);
    switch (m) {
    case OURS: return bench_ours(swim_ode_rk8pd, rtol, y, p);
    case OURS_DOPRI5: return bench_ours(swim_ode_dopri5, rtol, y, p);
    case RKF45: return bench_gsl("rkf45", rtol, y, p);
    case RK8PD: return bench_gsl("rk8pd", rtol, y, p);
    case MSBDF: return bench_gsl("msbdf", rtol, y, p);
    case ADAMS: return bench_cvode(0, rtol, y, p);
    default: return bench_cvode(1, rtol, y, p);
    }
}

#define NTOL 10
static bench_result res[NMETHODS][NTOL];

/* log10 time at log10 error e, by linear interpolation on a method's
 * curve (sorted by error); NAN outside it. */
static double time_at(int m, double le)
{
    double best = NAN;
    for (int i = 0; i < NTOL; i++)
        for (int j = 0; j < NTOL; j++) {
            bench_result *a = &res[m][i], *b = &res[m][j];
            if (!a->ok || !b->ok || !(a->error > b->error))
                continue;
            double la = log10(a->error), lb = log10(b->error);
            if (le > la || le < lb)
                continue;
            double f = (la - le) / (la - lb);
            double lt = (1 - f) * log10(a->seconds) + f * log10(b->seconds);
            if (isnan(best) || lt < best)
                best = lt;
        }
    return best;
}

/* The right-hand side alone: ns per evaluation over a cycle's states,
 * the floor under every method's time per evaluation. */
static double rhs_ns(const double *y0)
{
    bench_problem p;
    bench_problem_init(&p);
    swim_lobe l = bench_lobe(0, 0.0);
    bench_enter_lobe(&p, &l, 0.0, y0);
    double f[BENCH_N], y[BENCH_N], sink = 0;
    memcpy(y, y0, sizeof y);
    const long n = 2000000;
    double t0 = now();
    for (long k = 0; k < n; k++) {
        double t = l.t_start + (l.t_end - l.t_start) * (double)(k % 1000) / 1000;
        y[SWIM_S_THETA] = y0[SWIM_S_THETA] + 1e-3 * (double)(k % 7);
        swim_rhs(t, y, f, &p.rhs);
        sink += f[SWIM_S_VX];
    }
    double ns = (now() - t0) / n * 1e9;
    return isfinite(sink) ? ns : NAN;
}

int main(void)
{
    double ref[BENCH_N], ref2[BENCH_N];
    bench_problem p;
    solve(OURS_DOPRI5, 1e-13, ref, &p);
    solve(RK8PD, 1e-13, ref2, &p);
    double agree = bench_error(ref2, ref);
    printf("Integrator work-precision: the full model, paper preset, omega1 = %.0f, omega2 = %.0f "
           "rad/s, %d cycles from rest; atol = rtol / 100.\n", BENCH_W1, BENCH_W2, BENCH_CYCLES);
    printf("Reference: ours (DOPRI5) and GSL rk8pd at rtol 1e-13 agree to %.1e (the error unit: max over "
           "x, y / 0.1 m, theta / 1 rad, h / 1 rad/s, v / 0.05 m/s).\n\n", agree);
    printf("One right-hand side evaluation alone: %.0f ns (the same for every method).\n\n",
           rhs_ns(ref));
    printf("| method | rtol | error | rhs evals | steps | events | time (ms) | ns per evaluation |\n"
           "|---|---|---|---|---|---|---|---|\n");
    for (int m = 0; m < NMETHODS; m++)
        for (int k = 0; k < NTOL; k++) {
            double rtol = pow(10.0, -3 - k);
            bench_result *r = &res[m][k];
            double y[BENCH_N];
            r->method = names[m];
            r->rtol = rtol;
            /* repeat until 50 ms have passed, for a stable time */
            int reps = 0;
            double t0 = now(), t1;
            do {
                r->ok = solve(m, rtol, y, &p) == 0;
                reps++;
                t1 = now();
            } while (r->ok && t1 - t0 < 0.05 && reps < 1000);
            r->seconds = (t1 - t0) / reps;
            r->error = r->ok ? bench_error(y, ref) : NAN;
            r->rhs_evals = p.rhs_evals;
            r->steps = p.steps;
            r->events = p.events;
            if (r->ok)
                printf("| %s | %.0e | %.2e | %ld | %ld | %ld | %.3f | %.0f |\n", names[m], rtol,
                       r->error, r->rhs_evals, r->steps, r->events, 1e3 * r->seconds,
                       1e9 * r->seconds / (double)r->rhs_evals);
            else
                printf("| %s | %.0e | failed | | | | | |\n", names[m], rtol);
        }
    printf("\nAt matched error levels: time of each of ours over the best library method there "
           "(rkf45, rk8pd, msbdf, Adams, BDF)\n\n"
           "| error | best library | its time (ms) | swimctl dopri5 (ms) | ratio | swimctl rk8pd "
           "(ms) | ratio |\n|---|---|---|---|---|---|---|\n");
    double worst[2] = {0, 0};
    for (int d = 2; d <= 10; d++) {
        double le = -d;
        int bm = -1;
        double lb = NAN;
        for (int m = RKF45; m < NMETHODS; m++) {
            double lt = time_at(m, le);
            if (!isnan(lt) && (isnan(lb) || lt < lb))
                lb = lt, bm = m;
        }
        double lo[2] = {time_at(OURS_DOPRI5, le), time_at(OURS, le)};
        if (bm < 0 || isnan(lo[0]) || isnan(lo[1]))
            continue;
        printf("| 1e-%d | %s | %.3f", d, names[bm], 1e3 * pow(10.0, lb));
        for (int k = 0; k < 2; k++) {
            double ratio = pow(10.0, lo[k] - lb);
            worst[k] = fmax(worst[k], ratio);
            printf(" | %.3f | %.2f", 1e3 * pow(10.0, lo[k]), ratio);
        }
        printf(" |\n");
    }
    printf("\nworst ratio over the matched levels (target 0.5): swimctl dopri5 %.2f, swimctl "
           "rk8pd (the default) %.2f\n", worst[0], worst[1]);
    return 0;
}
