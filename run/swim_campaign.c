/* Campaign variants drawn from a seed, their CSV rows and the summary table. */
#include "swim_campaign.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "swim_number.h"
#include "swim_quantile.h"
#include "swim_rng.h"

static const swim_controller_type *const kinds[SWIM_CAMPAIGN_KINDS + 1] = {
    &swim_ctrl_mpc, &swim_ctrl_pid, &swim_ctrl_table, &swim_ctrl_open, NULL};
const swim_names swim_campaign_kinds = SWIM_NAMES_OF_POINTERS(kinds);

const swim_controller_type *swim_campaign_kind(int k)
{
    return kinds[k];
}

static double uniform(swim_rng *r, double lo, double hi)
{
    return lo + (hi - lo) * swim_rng_uniform(r);
}

/* The largest s in [0, 1] for which the current c + s G p at every p of
 * the course (start, waypoints), widened by SWIM_VARIANT_MARGIN each way,
 * stays within cap (|c| <= cap). The current's size is convex in p, so its
 * largest on the course's hull is at one of those corners. */
static double gradient_within(const swim_variant *v, swim_point start, const double G[4],
                              double cx, double cy, double cap)
{
    double s = 1;
    for (int i = -1; i < v->n_wp; i++) {
        swim_point p = i < 0 ? start : v->wp[i];
        for (int corner = 0; corner < 4; corner++) {
            double px = p.x + (corner & 1 ? SWIM_VARIANT_MARGIN : -SWIM_VARIANT_MARGIN),
                   py = p.y + (corner & 2 ? SWIM_VARIANT_MARGIN : -SWIM_VARIANT_MARGIN);
            double dx = G[0] * px + G[1] * py, dy = G[2] * px + G[3] * py;
            double a = dx * dx + dy * dy, b = cx * dx + cy * dy, c = cx * cx + cy * cy - cap * cap;
            if (!(a > 0))
                continue;
            /* |c + s d| = cap at the positive root of a s^2 + 2 b s + c */
            double root = (-b + sqrt(fmax(0, b * b - a * c))) / a;
            s = fmin(s, fmax(0, root));
        }
    }
    return s;
}

/* The water's changes, from the variant's second stream; a gradient
 * scaled so that the local current stays within the promised share of
 * the top speed on the whole course. */
static void draw_water(unsigned long campaign_seed, int index, swim_point start, double top_speed,
                       swim_variant *v)
{
    swim_rng r;
    swim_rng_seed(&r, ((uint64_t)campaign_seed * 0x9e3779b97f4a7c15ULL + (uint64_t)index + 1) ^
                          0x3c6ef372fe94f82bULL);
    swim_rng_next(&r);
    swim_water *w = &v->water;
    memset(w, 0, sizeof *w);
    w->seed = v->seed;
    double u = swim_rng_uniform(&r);
    if (u < 0.25)
        return; /* steady */
    int step = u < 0.45 || u >= 0.9, gust = u >= 0.7;
    if (step) {
        double c = uniform(&r, 0, SWIM_VARIANT_CURRENT_SHARE * top_speed),
               dir = uniform(&r, -M_PI, M_PI);
        swim_water_add_change(w, uniform(&r, 10, 60), c * cos(dir), c * sin(dir));
    }
    if (u >= 0.45 && u < 0.7) {
        double g = uniform(&r, -0.02, 0.02);
        if (swim_rng_uniform(&r) < 0.5) { /* a vortex */
            w->gradient[1] = -g;
            w->gradient[2] = g;
        } else { /* a shear: the current along a direction grows across it */
            double dir = uniform(&r, -M_PI, M_PI), cx = cos(dir), cy = sin(dir);
            /* u = g (n . p) d, d the flow's direction, n its normal */
            double nx = -cy, ny = cx;
            w->gradient[0] = g * cx * nx;
            w->gradient[1] = g * cx * ny;
            w->gradient[2] = g * cy * nx;
            w->gradient[3] = g * cy * ny;
        }
        double s = gradient_within(v, start, w->gradient, v->current_x, v->current_y,
                                   SWIM_VARIANT_CURRENT_SHARE * top_speed);
        for (int j = 0; j < 4; j++)
            w->gradient[j] *= s;
    }
    if (gust) {
        w->gust_sigma = uniform(&r, 0, 0.1 * top_speed);
        w->gust_tau = uniform(&r, 3, 15);
    }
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
    double c = uniform(&r, 0, SWIM_VARIANT_CURRENT_SHARE * top_speed), dir = uniform(&r, -M_PI, M_PI);
    v->current_x = c * cos(dir);
    v->current_y = c * sin(dir);
    v->lift_scale = uniform(&r, 0.75, 1.25);
    v->drag_scale = uniform(&r, 0.75, 1.25);
    v->inertia_scale = uniform(&r, 0.75, 1.25);
    v->flap_open_time = uniform(&r, 0, 0.2);
    v->heading_noise = uniform(&r, 0, 3) * M_PI / 180;
    draw_water(campaign_seed, index, start, top_speed, v);
}

void swim_campaign_write_row(FILE *f, const swim_campaign_row *r)
{
    fprintf(f, "%d,%s,%lu,%d,%s,%d,%d,%.10g,%.10g,%.10g,%.10g,%.10g,", r->variant,
            kinds[r->kind]->name, r->seed, r->completed, swim_stop_reason_name(r->stop),
            r->waypoints_reached, r->waypoints_total, r->heading_error_rms_deg,
            r->crosstrack_rms_m, r->time_s, r->nominal_time_s, r->lower_bound_time_s);
    if (isfinite(r->current_error_mps))
        fprintf(f, "%.10g", r->current_error_mps);
    fputc('\n', f);
}

/* The comma-separated fields of line, in place; their count. */
static int split(char *line, char **field, int max)
{
    int n = 0;
    for (char *p = line; n < max;) {
        field[n++] = p;
        char *comma = strchr(p, ',');
        if (!comma)
            return n;
        *comma = '\0';
        p = comma + 1;
    }
    return max + 1; /* too many */
}

int swim_campaign_parse_row(const char *line, swim_campaign_row *r, char *why, size_t why_size)
{
    char copy[512], *f[13];
    if (strlen(line) >= sizeof copy || split(strcpy(copy, line), f, 13) != 13) {
        snprintf(why, why_size, "a row needs 13 fields");
        return 0;
    }
    long variant, seed, completed, reached, total;
    double *fig[5] = {&r->heading_error_rms_deg, &r->crosstrack_rms_m, &r->time_s,
                      &r->nominal_time_s, &r->lower_bound_time_s};
    int ok = swim_parse_int(f[0], 0, 100000000, &variant) &&
             swim_parse_int(f[2], 0, 0x7fffffffL, &seed) &&
             swim_parse_int(f[3], 0, 1, &completed) &&
             swim_parse_int(f[5], 0, SWIM_VARIANT_MAX_WP, &reached) &&
             swim_parse_int(f[6], 1, SWIM_VARIANT_MAX_WP, &total);
    for (int i = 0; ok && i < 5; i++)
        ok = swim_parse_double(f[7 + i], fig[i]) && *fig[i] >= 0;
    r->current_error_mps = NAN; /* empty: the kind does not estimate */
    if (ok && f[12][0])
        ok = swim_parse_double(f[12], &r->current_error_mps) && r->current_error_mps >= 0;
    long kind = swim_names_index(&swim_campaign_kinds, f[1]);
    long stop = swim_names_index(&swim_stop_reasons, f[4]);
    if (!ok || kind < 0 || stop < 0) {
        snprintf(why, why_size, "a field is not what a campaign writes");
        return 0;
    }
    if (reached > total || (stop == SWIM_STOP_COMPLETED) != (completed == 1) ||
        (completed && reached != total) || r->heading_error_rms_deg > 180) {
        snprintf(why, why_size, "the figures contradict each other");
        return 0;
    }
    r->variant = (int)variant;
    r->kind = (int)kind;
    r->seed = (unsigned long)seed;
    r->completed = (int)completed;
    r->stop = (swim_stop_reason)stop;
    r->waypoints_reached = (int)reached;
    r->waypoints_total = (int)total;
    return 1;
}

static double percentile(const double *sorted, int n, double p)
{
    return swim_quantile_sorted(sorted, n, p);
}

void swim_campaign_summary(FILE *f, const swim_campaign_row *rows, int n)
{
    double *h = malloc(sizeof(double) * (n + 1)), *c = malloc(sizeof(double) * (n + 1));
    double *x = malloc(sizeof(double) * (n + 1)), *e = malloc(sizeof(double) * (n + 1));
    if (!h || !c || !x || !e) {
        free(h);
        free(c);
        free(x);
        free(e);
        return;
    }
    fprintf(f, "| kind | variants | reached every waypoint | heading RMS p50 / p90 / p99 (deg) | "
               "cross-track RMS p50 / p90 (mm) | waypoints reached, mean | "
               "time / nominal p50 / p90 (completed) | current error p50 / p90 (mm/s) |\n"
               "|---|---|---|---|---|---|---|---|\n");
    for (int k = 0; k < SWIM_CAMPAIGN_KINDS; k++) {
        int m = 0, ok = 0, nc = 0, ne = 0;
        double reached = 0;
        for (int i = 0; i < n; i++) {
            if (rows[i].kind != k)
                continue;
            x[m] = 1000 * rows[i].crosstrack_rms_m;
            h[m++] = rows[i].heading_error_rms_deg;
            ok += rows[i].completed;
            reached += rows[i].waypoints_total ? (double)rows[i].waypoints_reached / rows[i].waypoints_total : 0;
            if (rows[i].completed && rows[i].nominal_time_s > 0)
                c[nc++] = rows[i].time_s / rows[i].nominal_time_s;
            if (isfinite(rows[i].current_error_mps))
                e[ne++] = 1000 * rows[i].current_error_mps;
        }
        if (m == 0)
            continue;
        swim_sort_doubles(h, m);
        swim_sort_doubles(x, m);
        swim_sort_doubles(c, nc);
        swim_sort_doubles(e, ne);
        fprintf(f, "| %s | %d | %.1f %% | %.2f / %.2f / %.2f | %.1f / %.1f | %.3f | ",
                kinds[k]->name, m, 100.0 * ok / m, percentile(h, m, 0.5),
                percentile(h, m, 0.9), percentile(h, m, 0.99), percentile(x, m, 0.5),
                percentile(x, m, 0.9), reached / m);
        if (nc)
            fprintf(f, "%.2f / %.2f | ", percentile(c, nc, 0.5), percentile(c, nc, 0.9));
        else
            fprintf(f, "- | ");
        if (ne)
            fprintf(f, "%.1f / %.1f |\n", percentile(e, ne, 0.5), percentile(e, ne, 0.9));
        else
            fprintf(f, "- |\n");
    }
    free(h);
    free(c);
    free(x);
    free(e);
}
