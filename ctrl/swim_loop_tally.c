/* The figures a closed loop sums up, and its progress check: shared by the
 * cycle loop (swim_loop.c) and the board in the loop (sitl/). */
#include <math.h>
#include <stdlib.h>

#include "swim_loop.h"

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

swim_status swim_loop_tally_solve(swim_loop_tally *t, double us)
{
    if (t->n_solve == t->cap) {
        int cap = t->cap ? 2 * t->cap : 1024;
        double *grown = realloc(t->solve, sizeof(double) * cap);
        if (!grown)
            return SWIM_ERR_NOMEM;
        t->solve = grown;
        t->cap = cap;
    }
    t->solve[t->n_solve++] = us;
    return SWIM_OK;
}

void swim_loop_tally_cycle(swim_loop_tally *t, const swim_loop_cycle *rec, swim_loop_result *out)
{
    double e = rec->heading_err;
    t->sum_h += e * e;
    out->heading_max = fmax(out->heading_max, fabs(e));
    if (rec->k >= 5) {
        t->sum_h_settled += e * e;
        t->settled++;
    }
    t->sum_c += rec->cross * rec->cross;
    out->cycles++;
}

void swim_loop_tally_finish(swim_loop_tally *t, swim_loop_result *out)
{
    if (out->cycles) {
        out->heading_rms = sqrt(t->sum_h / out->cycles);
        out->cross_rms = sqrt(t->sum_c / out->cycles);
    }
    out->heading_rms_settled = t->settled ? sqrt(t->sum_h_settled / t->settled) : out->heading_rms;
    if (t->n_solve) {
        qsort(t->solve, (size_t)t->n_solve, sizeof(double), cmp_double);
        int n = t->n_solve;
        out->solve_us_median = n % 2 ? t->solve[n / 2] : 0.5 * (t->solve[n / 2 - 1] + t->solve[n / 2]);
        out->solve_us_max = t->solve[n - 1];
    }
    free(t->solve);
}

int swim_loop_stalled(swim_loop_progress *p, const swim_loop_settings *s, const swim_goal *g,
                      int target, double t, swim_loop_result *out)
{
    if (!(s->progress_window > 0) || !isfinite(g->distance))
        return 0;
    if (target != p->target || g->distance < p->best - s->progress_min) {
        p->target = target;
        p->best = g->distance;
        p->since = t;
    }
    out->stalled_s = t - p->since;
    return t - p->since > s->progress_window;
}

