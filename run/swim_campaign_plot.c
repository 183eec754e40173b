/* A campaign's figure: for each controller kind, the distribution of the
 * variants' cross-track RMS and of their time over the nominal (every
 * variant a dot, the median a bar, the 10 to 90 % range a line). The open
 * loop is left out: it drifts by metres, and would flatten the others. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "swim_campaign.h"
#include "swim_quantile.h"
#include "swim_svg.h"

static const char *const colors[SWIM_CAMPAIGN_KINDS] = {"#1f5fbf", "#2a9d3a", "#e08a00",
                                                         "#888888"};
/* the kinds drawn: the closed loops (the open loop is the last kind) */
#define DRAWN (SWIM_CAMPAIGN_KINDS - 1)

static double at(const double *sorted, int n, double p)
{
    return swim_quantile_sorted(sorted, n, p);
}

/* One panel: column k holds kind k's values (n[k] of them, sorted here). */
static void panel(swim_svg *s, double px, double py, double *v[SWIM_CAMPAIGN_KINDS],
                  const int n[SWIM_CAMPAIGN_KINDS], const char *ylabel)
{
    double lo = INFINITY, hi = -INFINITY;
    for (int k = 0; k < DRAWN; k++)
        for (int i = 0; i < n[k]; i++) {
            lo = fmin(lo, v[k][i]);
            hi = fmax(hi, v[k][i]);
        }
    if (!(hi > lo))
        lo = isfinite(lo) ? lo - 1 : 0, hi = isfinite(hi) ? hi + 1 : 1;
    double pad = 0.05 * (hi - lo);
    swim_svg_axes a = swim_svg_panel(s, px, py, 440, 420, -0.5, DRAWN - 0.5, lo - pad, hi + pad,
                                     NULL, ylabel, 0);
    for (int k = 0; k < DRAWN; k++) {
        if (n[k] == 0)
            continue;
        swim_sort_doubles(v[k], n[k]);
        for (int i = 0; i < n[k]; i++) {
            /* spread across the column by rank, so equal values do not hide */
            double x = k + 0.3 * ((i + 0.5) / n[k] - 0.5);
            swim_svg_marker(s, &a, x, v[k][i], 2.2, colors[k], 0);
        }
        double xs[2] = {k, k}, ys[2] = {at(v[k], n[k], 0.1), at(v[k], n[k], 0.9)};
        swim_svg_polyline(s, &a, xs, ys, 2, 1, "#222", 1.5, NULL);
        double mx[2] = {k - 0.25, k + 0.25}, my[2] = {at(v[k], n[k], 0.5), at(v[k], n[k], 0.5)};
        swim_svg_polyline(s, &a, mx, my, 2, 1, "#222", 3, NULL);
        double X = a.px + (k + 0.5) / DRAWN * a.pw;
        swim_svg_text(s, X, a.py + a.ph + 16, "middle", 12, colors[k],
                      swim_campaign_kind(k)->name);
    }
}

swim_status swim_campaign_plot(FILE *f, const swim_campaign_row *rows, int n, const char *title)
{
    double *store = malloc(sizeof(double) * 2 * (size_t)(n > 0 ? n : 1));
    if (!store)
        return SWIM_ERR_NOMEM;
    double *cross[SWIM_CAMPAIGN_KINDS], *time[SWIM_CAMPAIGN_KINDS];
    int nc[SWIM_CAMPAIGN_KINDS] = {0}, nt[SWIM_CAMPAIGN_KINDS] = {0};
    double *next = store;
    for (int k = 0; k < SWIM_CAMPAIGN_KINDS; k++) {
        int m = 0;
        for (int i = 0; i < n; i++)
            m += rows[i].kind == k;
        cross[k] = next;
        time[k] = next + m;
        next += 2 * m;
        for (int i = 0; i < n; i++) {
            if (rows[i].kind != k)
                continue;
            cross[k][nc[k]++] = 1000 * rows[i].crosstrack_rms_m;
            if (rows[i].completed && rows[i].nominal_time_s > 0)
                time[k][nt[k]++] = rows[i].time_s / rows[i].nominal_time_s;
        }
    }
    swim_svg s;
    swim_svg_begin(&s, f, 1100, 560, title);
    panel(&s, 80, 60, cross, nc, "cross-track RMS (mm), every variant");
    panel(&s, 620, 60, time, nt, "time / nominal (completed variants)");
    swim_svg_legend(&s, 80, 535, "#222", NULL, "thick: the median; thin: 10 % to 90 %; "
                                              "dots: the variants (the open loop, which drifts "
                                              "by metres, is left out)");
    swim_svg_end(&s);
    free(store);
    return SWIM_OK;
}
