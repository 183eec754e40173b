/* The figures the closed loop sums up, and its progress check. */
#include <math.h>

#include "swim_geom.h"
#include "swim_loop.h"

void swim_loop_tally_cycle(swim_loop_tally *t, const swim_loop_cycle *rec, swim_loop_result *out)
{
    double e = rec->heading_err, w = rec->weight;
    t->sum_h += w * e * e;
    out->heading_max = fmax(out->heading_max, fabs(e));
    if (rec->k >= 5) {
        t->sum_h_settled += w * e * e;
        t->settled += rec->weight;
    }
    t->sum_c += w * rec->cross * rec->cross;
    out->cycles += rec->weight;
    /* the course over ground from the cycle before's end: its error from
     * the reference, and the crab angle a controller holds for it */
    double dx = rec->x - t->last_x, dy = rec->y - t->last_y;
    if (t->have_last && hypot(dx, dy) > 1e-6 && isfinite(rec->heading_true)) {
        double course = swim_heading_of(dx, dy), ec = swim_wrap_angle(rec->heading_ref - course);
        t->sum_course += w * ec * ec;
        t->sum_crab += w * swim_wrap_angle(rec->heading_true - course);
        t->course_w += w;
    }
    t->last_x = rec->x;
    t->last_y = rec->y;
    t->have_last = 1;
}

void swim_loop_tally_finish(const swim_loop_tally *t, swim_loop_result *out)
{
    if (out->cycles) {
        out->heading_rms = sqrt(t->sum_h / out->cycles);
        out->cross_rms = sqrt(t->sum_c / out->cycles);
    }
    out->heading_rms_settled = t->settled ? sqrt(t->sum_h_settled / t->settled) : out->heading_rms;
    out->course_rms = t->course_w > 0 ? sqrt(t->sum_course / t->course_w) : NAN;
    out->crab_mean = t->course_w > 0 ? t->sum_crab / t->course_w : NAN;
}

int swim_loop_stalled(swim_loop_progress *p, const swim_loop_settings *s, const swim_goal *g,
                      int target, double x, double y, double t, swim_loop_result *out)
{
    if (!(s->progress_window > 0) || !isfinite(g->distance))
        return 0;
    double to_go = swim_goal_to_go(g, x, y);
    if (target != p->target || to_go < p->best - s->progress_min) {
        p->target = target;
        p->best = to_go;
        p->since = t;
    }
    out->stalled_s = t - p->since;
    return t - p->since > s->progress_window;
}
