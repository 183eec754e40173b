/* A campaign's figure: for each controller kind, the distribution of the
 * variants' cross-track RMS and of their time over the nominal (every
 * variant a dot, a failed one a cross, the median a bar, the 10 to 90 %
 * range a line). The axis ends where the outliers begin (Tukey's far
 * fence, Q3 + 3 IQR), so that one lost variant does not flatten the rest:
 * those above are drawn on the top edge as triangles and counted. The open
 * loop is left out: it drifts by metres, and would flatten the others. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "swim_campaign.h"
#include "swim_quantile.h"
#include "swim_svg.h"

static const char *const colors[SWIM_CAMPAIGN_KINDS] = {"#1f5fbf", "#2a9d3a", "#e08a00",
                                                         "#888888"};
#define FAILED_COLOR "#c8322d"
/* the kinds drawn: the closed loops (the open loop is the last kind) */
#define DRAWN (SWIM_CAMPAIGN_KINDS - 1)

typedef struct {
    double v;
    int failed;
} dot;

static int by_value(const void *a, const void *b)
{
    double x = ((const dot *)a)->v, y = ((const dot *)b)->v;
    return (x > y) - (x < y);
}

/* The values of n dots (sorted) into v, for their quantiles. */
static const double *values_of(const dot *d, int n, double *v)
{
    for (int i = 0; i < n; i++)
        v[i] = d[i].v;
    return v;
}

/* A triangle pointing up at pixel (X, Y): a dot beyond the axis. */
static void beyond(swim_svg *s, double X, double Y, const char *color)
{
    fprintf(s->f, "<path d=\"M%.1f,%.1f L%.1f,%.1f L%.1f,%.1f Z\" fill=\"%s\"/>\n", X, Y - 5,
            X - 4, Y + 3, X + 4, Y + 3, color);
}

/* Kind k's column: its m dots (sorted) below top, those above it drawn on
 * the edge and counted, the 10 to 90 % line and the median; the count
 * beyond the axis. */
static int column(swim_svg *s, const swim_svg_axes *a, int k, const dot *c, int m, double top,
                  double *scratch)
{
    int above = 0;
    /* the failed last, on top */
    for (int pass = 0; pass < 2; pass++) {
        for (int i = 0; i < m; i++) {
            if (c[i].failed != pass)
                continue;
            /* spread across the column by rank, so equal values do not hide */
            double x = k + 0.3 * ((i + 0.5) / m - 0.5), X, Y;
            const char *color = c[i].failed ? FAILED_COLOR : colors[k];
            if (c[i].v > top) {
                swim_svg_point(a, x, top, &X, &Y);
                beyond(s, X, Y + 6, color);
                above++;
            } else if (c[i].failed) {
                swim_svg_cross(s, a, x, c[i].v, 3.5, FAILED_COLOR);
            } else {
                swim_svg_marker(s, a, x, c[i].v, 2.2, color, 0);
            }
        }
    }
    if (above > 0) {
        char note[80];
        snprintf(note, sizeof note, "%d above, up to %.3g", above, c[m - 1].v);
        double X, Y;
        swim_svg_point(a, k, top, &X, &Y);
        swim_svg_text(s, X, Y + 24, "middle", 10, "#222", note);
    }
    const double *v = values_of(c, m, scratch);
    double xs[2] = {k, k},
           ys[2] = {swim_quantile_sorted(v, m, 0.1), fmin(swim_quantile_sorted(v, m, 0.9), top)};
    swim_svg_polyline(s, a, xs, ys, 2, 1, "#222", 1.5, NULL);
    double med = swim_quantile_sorted(v, m, 0.5);
    double mx[2] = {k - 0.25, k + 0.25}, my[2] = {med, med};
    swim_svg_polyline(s, a, mx, my, 2, 1, "#222", 3, NULL);
    double X = a->px + (k + 0.5) / DRAWN * a->pw;
    swim_svg_text(s, X, a->py + a->ph + 16, "middle", 12, colors[k],
                  swim_campaign_kind(k)->name);
    return above;
}

/* One panel: column k holds kind k's dots (n[k] of them, sorted here);
 * the number drawn beyond the axis into *clipped. */
static void panel(swim_svg *s, double px, double py, dot *d[SWIM_CAMPAIGN_KINDS],
                  const int n[SWIM_CAMPAIGN_KINDS], const char *ylabel, double *scratch,
                  int *clipped)
{
    double lo = INFINITY, hi = -INFINITY, fence = -INFINITY;
    for (int k = 0; k < DRAWN; k++) {
        if (n[k] == 0)
            continue;
        qsort(d[k], (size_t)n[k], sizeof(dot), by_value);
        const double *v = values_of(d[k], n[k], scratch);
        double q1 = swim_quantile_sorted(v, n[k], 0.25), q3 = swim_quantile_sorted(v, n[k], 0.75);
        fence = fmax(fence, q3 + 3 * (q3 - q1));
        lo = fmin(lo, d[k][0].v);
        hi = fmax(hi, d[k][n[k] - 1].v);
    }
    if (hi > fence && fence > lo)
        hi = fence;
    if (!(hi > lo))
        lo = isfinite(lo) ? lo - 1 : 0, hi = isfinite(hi) ? hi + 1 : 1;
    double pad = 0.05 * (hi - lo);
    swim_svg_axes a = swim_svg_panel(s, px, py, 440, 420, -0.5, DRAWN - 0.5, lo - pad, hi + pad,
                                     NULL, ylabel, 0);
    *clipped = 0;
    for (int k = 0; k < DRAWN; k++)
        if (n[k] > 0)
            *clipped += column(s, &a, k, d[k], n[k], hi + pad, scratch);
}

swim_status swim_campaign_plot(FILE *f, const swim_campaign_row *rows, int n, const char *title)
{
    size_t room = (size_t)(n > 0 ? n : 1);
    dot *store = malloc(sizeof(dot) * 2 * room);
    double *scratch = malloc(sizeof(double) * room);
    if (!store || !scratch) {
        free(store);
        free(scratch);
        return SWIM_ERR_NOMEM;
    }
    dot *cross[SWIM_CAMPAIGN_KINDS], *time[SWIM_CAMPAIGN_KINDS], *next = store;
    int nc[SWIM_CAMPAIGN_KINDS] = {0}, nt[SWIM_CAMPAIGN_KINDS] = {0}, failed = 0;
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
            cross[k][nc[k]++] = (dot){1000 * rows[i].crosstrack_rms_m, !rows[i].completed};
            failed += k < DRAWN && !rows[i].completed;
            if (rows[i].completed && rows[i].nominal_time_s > 0)
                time[k][nt[k]++] = (dot){rows[i].time_s / rows[i].nominal_time_s, 0};
        }
    }
    swim_svg s;
    swim_svg_begin(&s, f, 1100, 590, title);
    int clip_c, clip_t;
    panel(&s, 80, 60, cross, nc, "cross-track RMS (mm), every variant", scratch, &clip_c);
    panel(&s, 620, 60, time, nt, "time / nominal (completed variants)", scratch, &clip_t);
    swim_svg_legend(&s, 80, 535, "#222", NULL, "thick: the median; thin: 10 % to 90 %; "
                                              "circles: the variants (the open loop, which "
                                              "drifts by metres, is left out)");
    char label[160];
    snprintf(label, sizeof label, "a variant not completed (%d)", failed);
    swim_svg_legend_cross(&s, 80, 556, FAILED_COLOR, label);
    snprintf(label, sizeof label,
             "beyond the axis, which ends at Q3 + 3 IQR (%d cross-track, %d time)", clip_c, clip_t);
    fprintf(s.f, "<path d=\"M305,551 L301,559 L309,559 Z\" fill=\"#222\"/>\n");
    swim_svg_text(&s, 318, 560, "start", 11, "#222", label);
    swim_svg_end(&s);
    free(store);
    free(scratch);
    return SWIM_OK;
}
