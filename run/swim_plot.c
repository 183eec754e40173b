/* The figures: trajectory, sweep and closed-loop run plots. */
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
    swim_svg_text(&s, 330, 704, "start", 11, "#2a9d3a", "start");
    swim_svg_text(&s, 370, 704, "start", 11, "#222", "end");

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

/* A series of the board's into x and y (scaled); its count. */
static int board_series(const swim_board_series *s, double scale, double *x, double *y)
{
    for (int i = 0; i < s->n; i++) {
        x[i] = s->p[i].t;
        y[i] = s->p[i].v * scale;
    }
    return s->n;
}

/* Events as short marks up from the panel's time axis. */
static void event_marks(swim_svg *s, const swim_svg_axes *a, const swim_board_series *e,
                        double height, const char *color)
{
    for (int i = 0; i < e->n; i++) {
        double x[2] = {e->p[i].t, e->p[i].t};
        double y[2] = {a->ymin, a->ymin + height * (a->ymax - a->ymin)};
        swim_svg_polyline(s, a, x, y, 2, 1, color, 1.0, NULL);
    }
}

/* The board's row: phi commanded with frames rejected and lost, its
 * measured heading beside the true one, and its load. */
static void board_row(swim_svg *s, const swim_run_plot *p, double t1, double *x, double *y)
{
    const swim_board_trace *b = p->board;
    int n = board_series(&b->phi, 180 / M_PI, x, y);
    double v0, v1;
    swim_svg_range(y, n, 1, &v0, &v1);
    swim_svg_axes a = swim_svg_panel(s, 70, 760, 460, 250, 0, t1, v0, v1, "t (s)",
                                     "phi commanded by the pulses (deg)", 0);
    swim_svg_polyline(s, &a, x, y, n, 1, "#6a3d9a", 1.0, NULL);
    event_marks(s, &a, &b->rejected, 0.06, "#c8322d");
    event_marks(s, &a, &b->lost, 0.12, "#222");
    swim_svg_legend(s, 80, 1050, "#6a3d9a", NULL, "phi (pulses)");
    swim_svg_legend(s, 200, 1050, "#c8322d", NULL, "frame rejected");
    swim_svg_legend(s, 330, 1050, "#222", NULL, "frame lost");
    int m = p->n_cycles;
    for (int k = 0; k < m; k++) {
        y[k] = p->heading[k] * 180 / M_PI;
        y[m + k] = y[k] + swim_wrap_angle(p->measured[k] - p->heading[k]) * 180 / M_PI;
    }
    swim_svg_range(y, 2 * m, 1, &v0, &v1);
    swim_svg_axes h = swim_svg_panel(s, 640, 760, 430, 110, 0, t1, v0, v1, "",
                                     "heading (deg)", 0);
    swim_svg_polyline(s, &h, p->t, y, m, 1, "#c8322d", 1.2, NULL);
    swim_svg_polyline(s, &h, p->t, y + m, m, 1, "#1f5fbf", 1.0, "3,2");
    swim_svg_legend(s, 650, 890, "#c8322d", NULL, "true cycle mean");
    swim_svg_legend(s, 790, 890, "#1f5fbf", "3,2", "the board's");
    n = board_series(&b->load, 100, x, y);
    swim_svg_range(y, n, 1, &v0, &v1);
    swim_svg_axes l = swim_svg_panel(s, 640, 920, 430, 90, 0, t1, 0, v1 > 1 ? v1 : 1, "t (s)",
                                     "busiest tick (% of a tick)", 0);
    swim_svg_polyline(s, &l, x, y, n, 1, "#2a9d3a", 1.2, NULL);
}

#define CURRENT_COLOR "#138a8a"
#define CURRENT_PX_PER_MPS 600.0

/* The current at about twenty cycles' ends, where and when the robot met
 * it; 1 when any was drawn. */
static int current_arrows(swim_svg *s, const swim_svg_axes *a, const swim_run_plot *p)
{
    if (!p->x || !p->y || !p->current_x || !p->current_y || p->n_cycles == 0)
        return 0;
    int every = p->n_cycles / 20 > 0 ? p->n_cycles / 20 : 1, drawn = 0;
    for (int k = 0; k < p->n_cycles; k += every) {
        double cx = p->current_x[k], cy = p->current_y[k], c = hypot(cx, cy);
        if (!isfinite(c) || !(c > 0))
            continue;
        swim_svg_arrow(s, a, p->x[k], p->y[k], atan2(cy, cx),
                       fmin(60, fmax(4, CURRENT_PX_PER_MPS * c)), CURRENT_COLOR);
        drawn = 1;
    }
    return drawn;
}

/* The left panel: the waypoints, the path (x, y: n points), the
 * cycle-mean headings, the start and end, the current. */
static void path_panel(swim_svg *s, const swim_run_plot *p, double *x, double *y, int n)
{
    double x0, x1, y0, y1;
    swim_svg_range(x, n + p->n_wp, 1, &x0, &x1);
    swim_svg_range(y, n + p->n_wp, 1, &y0, &y1);
    swim_svg_axes a = swim_svg_panel(s, 70, 50, 460, 610, x0, x1, y0, y1, "x (m)",
                                     "y (m)", 1);
    for (int i = 0; i < p->n_wp; i++) {
        swim_svg_circle_data(s, &a, p->wp_x[i], p->wp_y[i], p->acceptance_radius, "#888");
        swim_svg_marker(s, &a, p->wp_x[i], p->wp_y[i], 3.5, "#e08a00", 1);
    }
    swim_svg_polyline(s, &a, x, y, n, 1, "#1f5fbf", 1.4, NULL);
    /* the cycle-mean heading at the cycles' ends: the way the robot points
     * over a cycle, not its rocking */
    int m = p->n_cycles;
    if (p->x && p->y && m > 0) {
        int every = m / 40 > 0 ? m / 40 : 1;
        for (int k = 0; k < m; k += every)
            if (isfinite(p->heading[k]))
                swim_svg_arrow(s, &a, p->x[k], p->y[k], p->heading[k] + M_PI / 2, 14, "#c8322d");
    }
    if (n > 0) {
        swim_svg_marker(s, &a, x[0], y[0], 4, "#2a9d3a", 1);
        swim_svg_marker(s, &a, x[n - 1], y[n - 1], 4, "#222", 1);
    }
    /* the waypoints' numbers last, over the path */
    for (int i = 0; i < p->n_wp; i++) {
        char label[16];
        snprintf(label, sizeof label, "%d", i + 1);
        double px = a.px + (p->wp_x[i] - a.xmin) / (a.xmax - a.xmin) * a.pw;
        double py = a.py + a.ph - (p->wp_y[i] - a.ymin) / (a.ymax - a.ymin) * a.ph;
        swim_svg_label(s, px + 7, py - 7, 12, "#a05a00", label);
    }
    swim_svg_legend(s, 70, 708, "#1f5fbf", NULL, "path");
    swim_svg_legend(s, 140, 708, "#c8322d", NULL, "cycle-mean heading");
    swim_svg_legend_marker(s, 290, 708, "#2a9d3a", "start");
    swim_svg_legend_marker(s, 350, 708, "#222", "end");
    if (p->n_wp > 0)
        swim_svg_legend_marker(s, 70, 726, "#e08a00", "waypoint (circle: acceptance radius)");
    if (current_arrows(s, &a, p))
        swim_svg_legend(s, 300, 726, CURRENT_COLOR, NULL, "current (0.01 m/s: 6 px)");
}

/* The right panels over the cycles (m > 0): heading and reference, the
 * error and the cross-track, the gait; deg: room for 4 m values. The end
 * of the time axis into *t_end. */
static void cycle_panels(swim_svg *s, const swim_run_plot *p, double *deg, double *t_end)
{
    int m = p->n_cycles;
    double *h = deg, *r = h + m, *u1 = r + m, *u2 = u1 + m;
    double *err = malloc(sizeof(double) * 2 * (size_t)m), *cr = err ? err + m : NULL;
    for (int k = 0; k < m; k++) {
        h[k] = p->heading[k] * 180 / M_PI;
        /* the reference drawn on the heading's branch, so no wrap jumps */
        r[k] = h[k] + swim_wrap_angle(p->reference[k] - p->heading[k]) * 180 / M_PI;
        u1[k] = p->omega1[k];
        u2[k] = p->omega2[k];
        if (err) {
            err[k] = r[k] - h[k];
            cr[k] = p->cross ? 1000 * p->cross[k] : 0;
        }
    }
    double t0 = 0, t1 = p->t[m - 1] > 0 ? p->t[m - 1] : 1, v0, v1, w0, w1;
    swim_svg_range(h, 2 * m, 1, &v0, &v1);
    swim_svg_axes b = swim_svg_panel(s, 640, 60, 430, 130, t0, t1, v0, v1, "",
                                     "heading (deg)", 0);
    swim_svg_polyline(s, &b, p->t, r, m, 1, "#888", 1.4, "5,3");
    swim_svg_polyline(s, &b, p->t, h, m, 1, "#c8322d", 1.4, NULL);
    swim_svg_legend(s, 650, 52, "#c8322d", NULL, "cycle-mean heading (true)");
    swim_svg_legend(s, 830, 52, "#888", "5,3", "reference");
    if (err) {
        swim_svg_range(err, m, 1, &v0, &v1);
        swim_svg_axes e = swim_svg_panel(s, 640, 235, 430, 95, t0, t1, v0, v1, "",
                                         "error (deg)", 0);
        swim_svg_polyline(s, &e, p->t, err, m, 1, "#c8322d", 1.2, NULL);
        swim_svg_range(cr, m, 1, &v0, &v1);
        swim_svg_axes c = swim_svg_panel(s, 640, 375, 430, 95, t0, t1, v0, v1, "",
                                         "cross-track (mm)", 0);
        swim_svg_polyline(s, &c, p->t, cr, m, 1, "#2a9d3a", 1.2, NULL);
        swim_svg_legend(s, 650, 227, "#c8322d", NULL, "heading error: reference - heading");
        swim_svg_legend(s, 650, 367, "#2a9d3a", NULL, "cross-track (left of the leg: +)");
    }
    swim_svg_range(u1, 2 * m, 1, &w0, &w1);
    swim_svg_axes c = swim_svg_panel(s, 640, 515, 430, 145, t0, t1, w0, w1,
                                     "t (s)", "gait (rad/s)", 0);
    swim_svg_polyline(s, &c, p->t, u1, m, 1, "#1f5fbf", 1.4, NULL);
    swim_svg_polyline(s, &c, p->t, u2, m, 1, "#6a3d9a", 1.4, "4,2");
    swim_svg_legend(s, 650, 507, "#1f5fbf", NULL, "omega1");
    swim_svg_legend(s, 740, 507, "#6a3d9a", "4,2", "omega2");
    free(err);
    *t_end = t1;
}

void swim_plot_run(FILE *f, const swim_run_plot *p, const char *title)
{
    const swim_trace *trace = p->trace;
    int cap = trace->n + 1 + p->n_wp;
    if (cap < 2 * SWIM_BOARD_TRACE_CAP)
        cap = 2 * SWIM_BOARD_TRACE_CAP; /* room for a board's series too */
    if (cap < 2 * p->n_cycles + 2)
        cap = 2 * p->n_cycles + 2;
    double *buf = malloc(sizeof(double) * (cap * 3 + 4 * (p->n_cycles + 1)));
    if (!buf)
        return;
    double *x = buf, *y = x + cap, *th = y + cap, *deg = th + cap;
    int n = swim_trace_column(trace, COL(x), x);
    swim_trace_column(trace, COL(y), y);
    swim_trace_column(trace, COL(theta), th);
    /* the range covers the path and the waypoints */
    for (int i = 0; i < p->n_wp; i++) {
        x[n + i] = p->wp_x[i];
        y[n + i] = p->wp_y[i];
    }
    int board = p->board && p->board->any && p->measured;
    swim_svg s;
    swim_svg_begin(&s, f, 1100, board ? 1100 : 740, title);
    path_panel(&s, p, x, y, n);
    if (p->n_cycles > 0) {
        double t1;
        cycle_panels(&s, p, deg, &t1);
        if (board)
            board_row(&s, p, t1, x, th);
    }
    swim_svg_end(&s);
    free(buf);
}
