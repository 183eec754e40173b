/* The figure of a fit: its numbers (the table of estimates, the
 * chi-square, every warning), then one row of four panels per experiment
 * with the tracker's sigma as a band on the residuals. */
#include "swim_fit_plot.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "swim_geom.h"
#include "swim_svg.h"

#define WIDTH 1290.0
#define ROW_H 290.0
#define LINE_H 17.0
#define WRAP 170 /* characters of a warning's line at 12 px */
#define MAX_POINTS 4000 /* per line: a long track is thinned for drawing */

typedef struct {
    double *t, *mx, *my, *fx, *fy, *mth, *fth, *rx, *ry, *rth;
    int n_pos, n_th, n_all;
    double *ft, *fpx, *fpy, *fh; /* the fitted model at every drawn instant */
} series;

/* The drawn samples of one experiment: measured and fitted, residuals in
 * mm and deg, the measured heading unwrapped to follow the model's. */
static int build(const swim_fit_experiment *x, const swim_sample *m, series *s, double *buf)
{
    long n = x->track.n;
    long every = n > MAX_POINTS ? (n + MAX_POINTS - 1) / MAX_POINTS : 1;
    double **cols[] = {&s->t, &s->mx, &s->my, &s->fx, &s->fy, &s->mth, &s->fth, &s->rx,
                       &s->ry, &s->rth, &s->ft, &s->fpx, &s->fpy, &s->fh};
    int ncol = (int)(sizeof cols / sizeof cols[0]);
    for (int c = 0; c < ncol; c++)
        *cols[c] = buf + (size_t)c * (MAX_POINTS + 1);
    s->n_pos = s->n_th = s->n_all = 0;
    for (long k = 0; k < n; k += every) {
        const swim_track_point *p = &x->track.point[k];
        const swim_sample *q = &m[k];
        s->ft[s->n_all] = q->t;
        s->fpx[s->n_all] = q->x;
        s->fpy[s->n_all] = q->y;
        s->fh[s->n_all++] = q->theta * 180 / M_PI;
        if (p->has_x && p->has_y) {
            int i = s->n_pos++;
            s->t[i] = p->t;
            s->mx[i] = p->x;
            s->my[i] = p->y;
            s->rx[i] = (q->x - p->x) * 1000;
            s->ry[i] = (q->y - p->y) * 1000;
        }
        if (p->has_theta) {
            int i = s->n_th++;
            double d = swim_wrap_angle(q->theta - p->theta);
            s->fth[i] = p->t;
            s->mth[i] = (q->theta - d) * 180 / M_PI; /* the measurement, unwrapped */
            s->rth[i] = d * 180 / M_PI;
        }
    }
    return s->n_all;
}

static void range2(const double *a, int na, const double *b, int nb, double *lo, double *hi)
{
    double l1, h1, l2, h2;
    swim_svg_range(a, na, 1, &l1, &h1);
    swim_svg_range(b, nb > 0 ? nb : na, 1, &l2, &h2);
    if (nb <= 0)
        l2 = l1, h2 = h1;
    *lo = l1 < l2 ? l1 : l2;
    *hi = h1 > h2 ? h1 : h2;
}

static const char *const meas = "#555555", *fit = "#1f5fbf", *res_x = "#c8322d",
                         *res_y = "#2a9d3a", *band = "#f2b134";

/* The measured points as dots (about most of them, of radius r px), over
 * the model's line. */
static void dots(swim_svg *svg, const swim_svg_axes *a, const double *x, const double *y, int n,
                 int most, double r)
{
    int every = n / most > 0 ? n / most : 1;
    for (int i = 0; i < n; i += every)
        if (isfinite(x[i]) && isfinite(y[i]))
            swim_svg_marker(svg, a, x[i], y[i], r, meas, 1);
}

static void row(swim_svg *svg, double top, const char *name, const char *data, const series *s,
                double pos_sigma_mm, double head_sigma_deg)
{
    double t0 = s->ft[0], t1 = s->ft[s->n_all - 1] > t0 ? s->ft[s->n_all - 1] : t0 + 1;
    char title[1200];
    snprintf(title, sizeof title, "%s (%s)", name, data);
    swim_svg_text(svg, 40, top + 14, "start", 13, "#222", title);
    double x0, x1, y0, y1;
    range2(s->fpx, s->n_all, s->mx, s->n_pos, &x0, &x1);
    range2(s->fpy, s->n_all, s->my, s->n_pos, &y0, &y1);
    swim_svg_text(svg, 190, top + 34, "middle", 12, "#222", "path");
    swim_svg_axes a = swim_svg_panel(svg, 70, top + 40, 240, 190, x0, x1, y0, y1, "x (m)",
                                     "y (m)", 1);
    swim_svg_polyline(svg, &a, s->fpx, s->fpy, s->n_all, 1, fit, 1.4, NULL);
    dots(svg, &a, s->mx, s->my, s->n_pos, 50, 1.6);
    double h0, h1;
    range2(s->fh, s->n_all, s->mth, s->n_th, &h0, &h1);
    swim_svg_text(svg, 505, top + 34, "middle", 12, "#222", "heading");
    swim_svg_axes b = swim_svg_panel(svg, 380, top + 40, 250, 190, t0, t1, h0, h1, "t (s)",
                                     "theta (deg)", 0);
    swim_svg_polyline(svg, &b, s->ft, s->fh, s->n_all, 1, fit, 1.4, NULL);
    dots(svg, &b, s->fth, s->mth, s->n_th, 150, 2);
    /* the residual panels reach at least two sigma, so that the band and
     * the residuals' size against it show */
    double r0, r1;
    range2(s->rx, s->n_pos, s->ry, s->n_pos, &r0, &r1);
    r0 = fmin(r0, -2 * pos_sigma_mm);
    r1 = fmax(r1, 2 * pos_sigma_mm);
    swim_svg_text(svg, 825, top + 34, "middle", 12, "#222", "position residual");
    swim_svg_axes c = swim_svg_panel(svg, 700, top + 40, 250, 190, t0, t1, r0, r1, "t (s)",
                                     "model - data (mm)", 0);
    swim_svg_band(svg, &c, -pos_sigma_mm, pos_sigma_mm, band, 0.35);
    swim_svg_polyline(svg, &c, s->t, s->rx, s->n_pos, 1, res_x, 1.0, NULL);
    swim_svg_polyline(svg, &c, s->t, s->ry, s->n_pos, 1, res_y, 1.0, NULL);
    char label[80];
    double ly = top + ROW_H - 12;
    if (s->n_th > 0) {
        swim_svg_range(s->rth, s->n_th, 1, &r0, &r1);
        r0 = fmin(r0, -2 * head_sigma_deg);
        r1 = fmax(r1, 2 * head_sigma_deg);
        swim_svg_text(svg, 1135, top + 34, "middle", 12, "#222", "heading residual");
        swim_svg_axes d = swim_svg_panel(svg, 1020, top + 40, 230, 190, t0, t1, r0, r1, "t (s)",
                                         "model - data (deg)", 0);
        swim_svg_band(svg, &d, -head_sigma_deg, head_sigma_deg, band, 0.35);
        swim_svg_polyline(svg, &d, s->fth, s->rth, s->n_th, 1, res_x, 1.0, NULL);
        snprintf(label, sizeof label, "+-1 sigma (%.3g deg)", head_sigma_deg);
        swim_svg_legend(svg, 1030, ly, res_x, NULL, "theta");
        swim_svg_legend_box(svg, 1100, ly, band, 0.35, label);
    } else {
        swim_svg_text(svg, 1135, top + 135, "middle", 12, "#888", "no theta column");
    }
    swim_svg_legend_marker(svg, 80, ly, meas, "measured");
    swim_svg_legend(svg, 190, ly, fit, NULL, "fitted model");
    if (s->n_th > 0)
        swim_svg_legend_marker(svg, 390, ly, meas, "measured");
    swim_svg_legend(svg, 500, ly, fit, NULL, "fitted model");
    swim_svg_legend(svg, 710, ly, res_x, NULL, "x");
    swim_svg_legend(svg, 760, ly, res_y, NULL, "y");
    snprintf(label, sizeof label, "+-1 sigma (%.3g mm)", pos_sigma_mm);
    swim_svg_legend_box(svg, 810, ly, band, 0.35, label);
}

/* ---- the numbers --------------------------------------------------------- */

/* Lines of at most WRAP characters, broken at blanks; returns the count
 * (drawn when svg is not NULL). */
static int wrapped(swim_svg *svg, double x, double y, const char *prefix, const char *text)
{
    char line[WRAP + 8];
    int lines = 0;
    size_t first = strlen(prefix);
    while (*text) {
        size_t room = WRAP - (lines ? 4 : first), n = strlen(text);
        if (n > room) {
            n = room;
            while (n > room / 2 && text[n] != ' ')
                n--;
        }
        snprintf(line, sizeof line, "%s%.*s", lines ? "    " : prefix, (int)n, text);
        if (svg)
            swim_svg_text(svg, x, y + LINE_H * lines, "start", 12, "#8a1c1c", line);
        lines++;
        text += n;
        while (*text == ' ')
            text++;
    }
    return lines;
}

static int warning_lines(const swim_fit_result *r)
{
    int n = 0;
    for (int i = 0; i < r->n_warnings; i++)
        n += wrapped(NULL, 0, 0, "warning: ", r->warning[i]);
    return n;
}

static double header_height(const swim_fit_config *cfg, const swim_fit_result *r)
{
    return 30 + LINE_H * (3 + cfg->set.n_free) + LINE_H * (warning_lines(r) + 1) + 10;
}

static void cell(swim_svg *svg, double x, double y, const char *anchor, const char *text)
{
    swim_svg_text(svg, x, y, anchor, 12, "#222", text);
}

static void header(swim_svg *svg, const swim_fit_config *cfg, const swim_fit_result *r)
{
    static const char *const status[] = {"estimated", "held: at its bound", "held: not seen"};
    double y = 52;
    char text[400];
    snprintf(text, sizeof text,
             "%d experiments, %ld values; chi-square %.6g for %ld degrees of freedom, reduced "
             "%.3g (p = %.2g); %s after %d iterations (best of %d starts)",
             cfg->n_exp, r->n_obs, r->chi2, r->dof, r->chi2_reduced, r->p_value,
             r->converged ? "converged" : "NOT converged", r->iterations, cfg->set.starts);
    cell(svg, 40, y, "start", text);
    y += LINE_H * 1.5;
    const double col[] = {40, 330, 460, 590, 720, 900};
    const char *const head[] = {"key", "estimate", "stderr", "initial", "bound", "status"};
    for (int c = 0; c < 6; c++)
        swim_svg_text(svg, col[c], y, "start", 12, "#555", head[c]);
    for (int j = 0; j < cfg->set.n_free; j++) {
        y += LINE_H;
        cell(svg, col[0], y, "start", swim_fit_name(&cfg->set, j));
        snprintf(text, sizeof text, "%.6g", r->value[j]);
        cell(svg, col[1], y, "start", text);
        if (isfinite(r->stderr_[j]))
            snprintf(text, sizeof text, "%.3g (%.2g %%)", r->stderr_[j],
                     r->value[j] != 0 ? 100 * r->stderr_[j] / fabs(r->value[j]) : 0.0);
        else
            snprintf(text, sizeof text, "none");
        cell(svg, col[2], y, "start", text);
        snprintf(text, sizeof text, "%.6g", r->initial[j]);
        cell(svg, col[3], y, "start", text);
        snprintf(text, sizeof text, "%g .. %g", cfg->set.lo[j], cfg->set.hi[j]);
        cell(svg, col[4], y, "start", text);
        cell(svg, col[5], y, "start", status[r->held[j]]);
    }
    y += LINE_H * 1.5;
    if (r->n_warnings == 0)
        swim_svg_text(svg, 40, y, "start", 12, "#2a7a2a", "no warnings");
    for (int i = 0; i < r->n_warnings; i++)
        y += LINE_H * wrapped(svg, 40, y, "warning: ", r->warning[i]);
}

swim_status swim_fit_plot(FILE *f, const swim_fit_config *cfg, const swim_fit_result *r,
                          const swim_sample *const *model, const char *title)
{
    double *buf = malloc(sizeof(double) * 14 * (MAX_POINTS + 1));
    if (!buf)
        return SWIM_ERR_NOMEM;
    swim_svg svg;
    double top = header_height(cfg, r);
    swim_svg_begin(&svg, f, WIDTH, top + ROW_H * cfg->n_exp, title);
    header(&svg, cfg, r);
    for (int e = 0; e < cfg->n_exp; e++) {
        series s;
        if (build(&cfg->exp[e], model[e], &s, buf) > 0)
            row(&svg, top + ROW_H * e, cfg->scenario[e], cfg->data[e], &s,
                1000 * cfg->set.position_sigma, cfg->set.heading_sigma * 180 / M_PI);
    }
    swim_svg_end(&svg);
    free(buf);
    return SWIM_OK;
}
