/* The figures: a trajectory and a sweep (a closed loop's: swim_plot_run.c). */
#include "swim_plot.h"

#include "swim_geom.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>

#include "swim_svg.h"

#define COL(field) offsetof(swim_sample, field)

void swim_plot_trajectory(FILE *f, const swim_trace *trace, const char *title)
{
    int cap = trace->n + 1;
    double *t = malloc(sizeof(double) * cap * 6);
    if (!t)
        return;
    double *x = t + cap, *y = x + cap, *th = y + cap, *ph = th + cap,
           *deg = ph + cap;
    int n = swim_trace_column(trace, COL(t), t);
    swim_trace_column(trace, COL(x), x);
    swim_trace_column(trace, COL(y), y);
    swim_trace_column(trace, COL(theta), th);
    swim_trace_column(trace, COL(phi), ph);

    swim_svg s;
    swim_svg_begin(&s, f, 1100, 720, title);
    double x0, x1, y0, y1;
    swim_svg_range(x, n, 1, &x0, &x1);
    swim_svg_range(y, n, 1, &y0, &y1);
    swim_svg_axes a = swim_svg_panel(&s, 70, 50, 460, 610, x0, x1, y0, y1,
                                     "x (m)", "y (m)", 1);
    swim_svg_polyline(&s, &a, x, y, n, 1, "#1f5fbf", 1.6, NULL);
    /* About 40 heading arrows: body +y is forward, at angle theta + 90 deg. */
    int every = n / 40 > 0 ? n / 40 : 1;
    for (int i = 0; i < n; i += every)
        swim_svg_arrow(&s, &a, x[i], y[i], th[i] + M_PI / 2, 16, "#c8322d");
    swim_svg_marker(&s, &a, x[0], y[0], 4, "#2a9d3a", 1);
    swim_svg_marker(&s, &a, x[n - 1], y[n - 1], 4, "#222", 1);
    swim_svg_legend(&s, 80, 700, "#1f5fbf", NULL, "path (x, y)");
    swim_svg_legend(&s, 200, 700, "#c8322d", NULL, "heading theta");
    swim_svg_legend_marker(&s, 330, 700, "#2a9d3a", "start");
    swim_svg_legend_marker(&s, 400, 700, "#222", "end");

    struct { const double *v; double scale; const char *label; const char *color; } rows[] = {
        {x, 1.0, "x (m)", "#1f5fbf"},
        {y, 1.0, "y (m)", "#1f5fbf"},
        {th, 180 / M_PI, "theta (deg)", "#c8322d"},
        {ph, 180 / M_PI, "phi (deg)", "#6a3d9a"},
    };
    double t0, t1;
    swim_svg_range(t, n, 1, &t0, &t1);
    t0 = t[0];
    t1 = t[n - 1] > t0 ? t[n - 1] : t0 + 1;
    for (int r = 0; r < 4; r++) {
        for (int i = 0; i < n; i++)
            deg[i] = rows[r].v[i] * rows[r].scale;
        double v0, v1;
        swim_svg_range(deg, n, 1, &v0, &v1);
        double py = 50 + r * 160;
        swim_svg_axes b = swim_svg_panel(&s, 640, py, 430, 115, t0, t1, v0, v1,
                                         r == 3 ? "t (s)" : "", rows[r].label, 0);
        swim_svg_polyline(&s, &b, t, deg, n, 1, rows[r].color, 1.2, NULL);
    }
    swim_svg_end(&s);
    free(t);
}

void swim_plot_sweep(FILE *f, const char *title, const char *xlabel,
                     const double *x, int n, const double *const *series,
                     const char *const *names, int m)
{
    swim_svg s;
    double panel_h = 150, gap = 45;
    swim_svg_begin(&s, f, 760, 60 + m * (panel_h + gap), title);
    double x0, x1;
    swim_svg_range(x, n, 1, &x0, &x1);
    for (int j = 0; j < m; j++) {
        double v0, v1;
        swim_svg_range(series[j], n, 1, &v0, &v1);
        double py = 45 + j * (panel_h + gap);
        swim_svg_axes a = swim_svg_panel(&s, 90, py, 640, panel_h, x0, x1, v0,
                                         v1, j == m - 1 ? xlabel : "", names[j], 0);
        swim_svg_polyline(&s, &a, x, series[j], n, 1, "#1f5fbf", 1.6, NULL);
        for (int i = 0; i < n; i++)
            swim_svg_marker(&s, &a, x[i], series[j][i], 2.5, "#1f5fbf", 1);
    }
    swim_svg_end(&s);
}
