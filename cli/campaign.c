/* Campaign variants drawn from a seed, their CSV rows and the summary table. */
#include "campaign.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "swim_rng.h"

const char *const swim_campaign_kinds[SWIM_CAMPAIGN_KINDS] = {"mpc", "pid", "table", "open"};

static double uniform(swim_rng *r, double lo, double hi)
{
    return lo + (hi - lo) * swim_rng_uniform(r);
}

void swim_variant_draw(unsigned long campaign_seed, int index, swim_point start,
                       double top_speed, swim_variant *v)
{
    swim_rng r;
    /* one stream a variant: the campaign's seed mixed with the index */
    swim_rng_seed(&r, (uint64_t)campaign_seed * 0x9e3779b97f4a7c15ULL + (uint64_t)index + 1);
    swim_rng_next(&r);
    memset(v, 0, sizeof *v);
    v->index = index;
    v->seed = (unsigned long)(swim_rng_next(&r) >> 33);
    v->n_wp = 4 + (int)(swim_rng_next(&r) % 3);
    double heading = uniform(&r, -M_PI, M_PI);
    swim_point p = start;
    for (int i = 0; i < v->n_wp; i++) {
        if (i > 0)
            heading += uniform(&r, -150, 150) * M_PI / 180;
        double len = uniform(&r, 0.4, 1.2);
        double ux, uy;
        swim_heading_dir(heading, &ux, &uy);
        p.x += ux * len;
        p.y += uy * len;
        v->wp[i] = p;
    }
    double c = uniform(&r, 0, 0.3 * top_speed), dir = uniform(&r, -M_PI, M_PI);
    v->current_x = c * cos(dir);
    v->current_y = c * sin(dir);
    v->lift_scale = uniform(&r, 0.75, 1.25);
    v->drag_scale = uniform(&r, 0.75, 1.25);
    v->inertia_scale = uniform(&r, 0.75, 1.25);
    v->flap_open_time = uniform(&r, 0, 0.2);
    v->heading_noise = uniform(&r, 0, 3) * M_PI / 180;
}

void swim_campaign_write_row(FILE *f, const swim_campaign_row *r)
{
    fprintf(f, "%d,%s,%lu,%d,%s,%d,%d,%.10g,%.10g,%.10g,%.10g,%.10g\n", r->variant, r->kind,
            r->seed, r->completed, r->stop_reason, r->waypoints_reached, r->waypoints_total,
            r->heading_error_rms_deg, r->crosstrack_rms_m, r->time_s, r->nominal_time_s,
            r->lower_bound_time_s);
}

int swim_campaign_parse_row(const char *line, swim_campaign_row *r, swim_campaign_text *text)
{
    char k[16], stop[16], extra;
    if (sscanf(line, "%d,%15[a-z],%lu,%d,%15[a-z_],%d,%d,%lf,%lf,%lf,%lf,%lf%c", &r->variant, k,
               &r->seed, &r->completed, stop, &r->waypoints_reached, &r->waypoints_total,
               &r->heading_error_rms_deg, &r->crosstrack_rms_m, &r->time_s, &r->nominal_time_s,
               &r->lower_bound_time_s, &extra) != 12)
        return 0;
    if (r->variant < 0 || (r->completed != 0 && r->completed != 1) ||
        !isfinite(r->heading_error_rms_deg) || !isfinite(r->time_s))
        return 0;
    int known = 0, reason = -1;
    for (int i = 0; i < SWIM_CAMPAIGN_KINDS; i++)
        known |= strcmp(k, swim_campaign_kinds[i]) == 0;
    for (int i = SWIM_STOP_COMPLETED; i <= SWIM_STOP_FAILED; i++)
        if (strcmp(stop, swim_stop_reason_name((swim_stop_reason)i)) == 0)
            reason = i;
    /* completed exactly when the stop reason says so */
    if (!known || reason < 0 || (reason == SWIM_STOP_COMPLETED) != r->completed)
        return 0;
    snprintf(text->kind, sizeof text->kind, "%s", k);
    snprintf(text->stop, sizeof text->stop, "%s", stop);
    r->kind = text->kind;
    r->stop_reason = text->stop;
    return 1;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double percentile(const double *sorted, int n, double p)
{
    if (n == 0)
        return NAN;
    double k = p * (n - 1);
    int i = (int)k;
    if (i >= n - 1)
        return sorted[n - 1];
    return sorted[i] + (k - i) * (sorted[i + 1] - sorted[i]);
}

void swim_campaign_summary(FILE *f, const swim_campaign_row *rows, int n)
{
    double *h = malloc(sizeof(double) * (n + 1)), *c = malloc(sizeof(double) * (n + 1));
    double *x = malloc(sizeof(double) * (n + 1));
    if (!h || !c || !x) {
        free(h);
        free(c);
        free(x);
        return;
    }
    fprintf(f, "| kind | variants | reached every waypoint | heading RMS p50 / p90 / p99 (deg) | "
               "cross-track RMS p50 / p90 (mm) | waypoints reached, mean | "
               "time / nominal p50 / p90 (completed) |\n"
               "|---|---|---|---|---|---|---|\n");
    for (int k = 0; k < SWIM_CAMPAIGN_KINDS; k++) {
        int m = 0, ok = 0, nc = 0;
        double reached = 0;
        for (int i = 0; i < n; i++) {
            if (strcmp(rows[i].kind, swim_campaign_kinds[k]) != 0)
                continue;
            x[m] = 1000 * rows[i].crosstrack_rms_m;
            h[m++] = rows[i].heading_error_rms_deg;
            ok += rows[i].completed;
            reached += rows[i].waypoints_total ? (double)rows[i].waypoints_reached / rows[i].waypoints_total : 0;
            if (rows[i].completed && rows[i].nominal_time_s > 0)
                c[nc++] = rows[i].time_s / rows[i].nominal_time_s;
        }
        if (m == 0)
            continue;
        qsort(h, (size_t)m, sizeof(double), cmp_double);
        qsort(x, (size_t)m, sizeof(double), cmp_double);
        qsort(c, (size_t)nc, sizeof(double), cmp_double);
        fprintf(f, "| %s | %d | %.1f %% | %.2f / %.2f / %.2f | %.1f / %.1f | %.3f | ",
                swim_campaign_kinds[k], m, 100.0 * ok / m, percentile(h, m, 0.5),
                percentile(h, m, 0.9), percentile(h, m, 0.99), percentile(x, m, 0.5),
                percentile(x, m, 0.9), reached / m);
        if (nc)
            fprintf(f, "%.2f / %.2f |\n", percentile(c, nc, 0.5), percentile(c, nc, 0.9));
        else
            fprintf(f, "- |\n");
    }
    free(h);
    free(c);
    free(x);
}
