/* The figure of a fit, one row of four panels per experiment. */
#include "swim_fit_plot.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "swim_geom.h"
#include "swim_svg.h"

#define ROW_H 270.0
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

static void row(swim_svg *svg, double top, const char *name, const series *s)
{
    const char *meas = "#888888", *fit = "#1f5fbf", *res_x = "#c8322d", *res_y = "#2a9d3a";
    double t0 = s->ft[0], t1 = s->ft[s->n_all - 1] > t0 ? s->ft[s->n_all - 1] : t0 + 1;
    swim_svg_text(svg, 40, top + 14, "start", 13, "#222", name);
    double x0, x1, y0, y1;
    range2(s->fpx, s->n_all, s->mx, s->n_pos, &x0, &x1);
    range2(s->fpy, s->n_all, s->my, s->n_pos, &y0, &y1);
    swim_svg_axes a = swim_svg_panel(svg, 70, top + 30, 240, 190, x0, x1, y0, y1, "x (m)",
                                     "y (m)", 1);
    swim_svg_polyline(svg, &a, s->mx, s->my, s->n_pos, 1, meas, 2.4, NULL);
    swim_svg_polyline(svg, &a, s->fpx, s->fpy, s->n_all, 1, fit, 1.2, NULL);
    double h0, h1;
    range2(s->fh, s->n_all, s->mth, s->n_th, &h0, &h1);
    swim_svg_axes b = swim_svg_panel(svg, 380, top + 30, 250, 190, t0, t1, h0, h1, "t (s)",
                                     "theta (deg)", 0);
    swim_svg_polyline(svg, &b, s->fth, s->mth, s->n_th, 1, meas, 2.4, NULL);
    swim_svg_polyline(svg, &b, s->ft, s->fh, s->n_all, 1, fit, 1.2, NULL);
    double r0, r1;
    range2(s->rx, s->n_pos, s->ry, s->n_pos, &r0, &r1);
    swim_svg_axes c = swim_svg_panel(svg, 700, top + 30, 250, 190, t0, t1, r0, r1, "t (s)",
                                     "model - data (mm)", 0);
    swim_svg_polyline(svg, &c, s->t, s->rx, s->n_pos, 1, res_x, 1.0, NULL);
    swim_svg_polyline(svg, &c, s->t, s->ry, s->n_pos, 1, res_y, 1.0, NULL);
    if (s->n_th > 0) {
        swim_svg_range(s->rth, s->n_th, 1, &r0, &r1);
        swim_svg_axes d = swim_svg_panel(svg, 1020, top + 30, 230, 190, t0, t1, r0, r1, "t (s)",
                                         "model - data (deg)", 0);
        swim_svg_polyline(svg, &d, s->fth, s->rth, s->n_th, 1, res_x, 1.0, NULL);
    } else {
        swim_svg_text(svg, 1135, top + 125, "middle", 12, "#888", "no theta column");
    }
    double ly = top + ROW_H - 10;
    swim_svg_legend(svg, 80, ly, meas, NULL, "measured");
    swim_svg_legend(svg, 190, ly, fit, NULL, "fitted model");
    swim_svg_legend(svg, 710, ly, res_x, NULL, "x");
    swim_svg_legend(svg, 780, ly, res_y, NULL, "y");
}

swim_status swim_fit_plot(FILE *f, const swim_fit_config *cfg, const swim_sample *const *model,
                          const char *title)
{
    double *buf = malloc(sizeof(double) * 14 * (MAX_POINTS + 1));
    if (!buf)
        return SWIM_ERR_NOMEM;
    swim_svg svg;
    swim_svg_begin(&svg, f, 1290, 40 + ROW_H * cfg->n_exp, title);
    for (int e = 0; e < cfg->n_exp; e++) {
        series s;
        if (build(&cfg->exp[e], model[e], &s, buf) > 0)
            row(&svg, 40 + ROW_H * e, cfg->scenario[e], &s);
    }
    swim_svg_end(&svg);
    free(buf);
    return SWIM_OK;
}
