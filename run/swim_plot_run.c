/* A closed loop's figure: the path against the course, the cycles, the
 * water, and a board's row. */
#include "swim_plot.h"

#include "swim_geom.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>

#include "swim_svg.h"

#define COL(field) offsetof(swim_sample, field)
#define DEG (180 / M_PI)
#define CURRENT_COLOR "#138a8a"
#define CURRENT_Y_COLOR "#e08a00"
#define EST_X_COLOR "#2c7fb8"
#define EST_Y_COLOR "#a6611a"
#define REACHED_COLOR "#d6279a"
#define LEG_COLOR "#b07cc6"
#define SERVO_COLOR "#2a9d3a"

/* Any finite value among v[0..n)? */
static int any_finite(const double *v, int n)
{
    for (int i = 0; v && i < n; i++)
        if (isfinite(v[i]))
            return 1;
    return 0;
}

/* Any value neither zero nor NAN? */
static int any_nonzero(const double *v, int n)
{
    for (int i = 0; v && i < n; i++)
        if (isfinite(v[i]) && v[i] != 0)
            return 1;
    return 0;
}

/* The largest of 1, 2, 5 x 10^k not above v (v > 0). */
static double round_down(double v)
{
    double mag = pow(10, floor(log10(v))), f = v / mag;
    return (f >= 5 ? 5 : f >= 2 ? 2 : 1) * mag;
}

/* The current at about twenty cycles' ends, where the robot met it: the
 * true one where the plant knows it, else the estimate; the arrows' scale
 * in m/s as a key. */
static void current_arrows(swim_svg *s, const swim_svg_axes *a, const swim_run_plot *p)
{
    int m = p->n_cycles, truth = any_finite(p->current_x, m);
    const double *cx = truth ? p->current_x : p->est_current_x,
                 *cy = truth ? p->current_y : p->est_current_y;
    if (!p->x || !p->y || !cx || !cy || m == 0)
        return;
    double top = 0;
    for (int k = 0; k < m; k++)
        if (isfinite(cx[k]) && isfinite(cy[k]))
            top = fmax(top, hypot(cx[k], cy[k]));
    if (!(top > 1e-6))
        return;
    /* the strongest 40 px, but a current of a few mm/s stays short */
    double ref = fmax(top, 0.02), key = round_down(ref), px_per = 40 / ref;
    int every = m / 20 > 0 ? m / 20 : 1;
    for (int k = 0; k < m; k += every) {
        double c = hypot(cx[k], cy[k]);
        if (isfinite(c) && c > 0)
            swim_svg_arrow(s, a, p->x[k], p->y[k], atan2(cy[k], cx[k]), px_per * c,
                           CURRENT_COLOR);
    }
    char label[80];
    snprintf(label, sizeof label, "%g m/s: the current%s", key, truth ? "" : " estimated");
    swim_svg_legend_arrow(s, 300, 744, px_per * key, CURRENT_COLOR, label);
}

/* The waypoints' numbers, drawn last, over the path; a spot visited twice
 * gets both ("1, 5"). */
static void waypoint_numbers(swim_svg *s, const swim_svg_axes *a, const swim_run_plot *p)
{
    for (int i = 0; i < p->n_wp; i++) {
        int first = 1;
        for (int j = 0; j < i && first; j++)
            first = !(p->wp_x[j] == p->wp_x[i] && p->wp_y[j] == p->wp_y[i]);
        if (!first)
            continue;
        char label[64];
        size_t used = 0;
        for (int k = i; k < p->n_wp && used + 8 < sizeof label; k++)
            if (p->wp_x[k] == p->wp_x[i] && p->wp_y[k] == p->wp_y[i])
                used += (size_t)snprintf(label + used, sizeof label - used, "%s%d",
                                         used ? ", " : "", k + 1);
        double px, py;
        swim_svg_point(a, p->wp_x[i], p->wp_y[i], &px, &py);
        swim_svg_label(s, px + 7, py - 7, 12, "#a05a00", label);
    }
}

/* The left panel: the course's legs and waypoints, the path (x, y: n
 * points), where each waypoint was passed, the cycle-mean headings, the
 * start and end, the current. */
static void path_panel(swim_svg *s, const swim_run_plot *p, double *x, double *y, int n)
{
    double x0, x1, y0, y1;
    swim_svg_range(x, n + p->n_wp, 1, &x0, &x1);
    swim_svg_range(y, n + p->n_wp, 1, &y0, &y1);
    swim_svg_axes a = swim_svg_panel(s, 70, 50, 460, 610, x0, x1, y0, y1, "x (m)",
                                     "y (m)", 1);
    swim_svg_polyline(s, &a, p->leg_x, p->leg_y, p->n_leg, 1, LEG_COLOR, 1.2, "6,4");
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
    current_arrows(s, &a, p);
    if (n > 0) {
        swim_svg_marker(s, &a, x[0], y[0], 4, "#2a9d3a", 1);
        swim_svg_marker(s, &a, x[n - 1], y[n - 1], 4, "#222", 1);
    }
    for (int i = 0; i < p->n_reached; i++)
        swim_svg_cross(s, &a, p->reached_x[i], p->reached_y[i], 5, REACHED_COLOR);
    waypoint_numbers(s, &a, p);
    swim_svg_legend(s, 70, 708, "#1f5fbf", NULL, "path");
    swim_svg_legend(s, 140, 708, "#c8322d", NULL, "cycle-mean heading");
    swim_svg_legend_marker(s, 290, 708, "#2a9d3a", "start");
    swim_svg_legend_marker(s, 350, 708, "#222", "end");
    if (p->n_wp > 0) {
        swim_svg_legend_marker(s, 70, 726, "#e08a00", "waypoint (circle: acceptance radius)");
        swim_svg_legend(s, 300, 726, LEG_COLOR, "6,4", "course legs");
    }
    if (p->n_reached > 0)
        swim_svg_legend_cross(s, 70, 744, REACHED_COLOR, "where each was reached");
}

/* A heading series in degrees into out (room for 2 m values): unwrapped
 * as it came, or wrapped to +-180 with a break at each wrap when the
 * unwrapped one runs over more than one and a half turns; its count. The
 * reference on the same branch into ref (same room). */
static int heading_series(const swim_run_plot *p, double *out, double *ref, double *t, int *wrapped)
{
    int m = p->n_cycles;
    double lo = INFINITY, hi = -INFINITY;
    for (int k = 0; k < m; k++)
        if (isfinite(p->heading[k])) {
            lo = fmin(lo, p->heading[k] * DEG);
            hi = fmax(hi, p->heading[k] * DEG);
        }
    *wrapped = hi - lo > 540;
    int n = 0;
    double last = NAN;
    for (int k = 0; k < m; k++) {
        double h = p->heading[k];
        if (*wrapped)
            h = swim_wrap_angle(h);
        if (*wrapped && isfinite(last) && fabs(h - last) > M_PI) {
            out[n] = ref[n] = NAN; /* the line breaks where the angle wraps */
            t[n++] = p->t[k];
        }
        last = h;
        out[n] = h * DEG;
        ref[n] = out[n] + swim_wrap_angle(p->reference[k] - p->heading[k]) * DEG;
        t[n++] = p->t[k];
    }
    return n;
}

/* The right panels over the cycles (m > 0): heading and reference, the
 * error and the cross-track, the gait. The end of the time axis into
 * *t_end; 0 when out of memory. */
static int cycle_panels(swim_svg *s, const swim_run_plot *p, double *t_end)
{
    int m = p->n_cycles;
    double *buf = calloc(8 * (size_t)m, sizeof(double));
    if (!buf)
        return 0;
    double *h = buf, *r = h + 2 * m, *th = r + 2 * m, *err = th + 2 * m, *cr = err + m;
    int wrapped, nh = heading_series(p, h, r, th, &wrapped);
    for (int k = 0; k < m; k++) {
        err[k] = swim_wrap_angle(p->reference[k] - p->heading[k]) * DEG;
        cr[k] = p->cross ? 1000 * p->cross[k] : NAN;
    }
    double t0 = 0, t1 = p->t[m - 1] > 0 ? p->t[m - 1] : 1, v0, v1, lo, hi;
    swim_svg_range(h, nh, 1, &v0, &v1);
    swim_svg_range(r, nh, 1, &lo, &hi);
    swim_svg_axes b = swim_svg_panel(s, 640, 60, 430, 130, t0, t1, fmin(v0, lo), fmax(v1, hi), "",
                                     wrapped ? "heading (deg, wrapped)" : "heading (deg)", 0);
    swim_svg_polyline(s, &b, th, r, nh, 1, "#888", 1.4, "5,3");
    swim_svg_polyline(s, &b, th, h, nh, 1, "#c8322d", 1.4, NULL);
    swim_svg_legend(s, 650, 52, "#c8322d", NULL,
                    p->tracked ? "cycle-mean heading (tracked)" : "cycle-mean heading (true)");
    swim_svg_legend(s, 850, 52, "#888", "5,3", "reference");
    swim_svg_range(err, m, 1, &v0, &v1);
    swim_svg_axes e = swim_svg_panel(s, 640, 235, 430, 95, t0, t1, v0, v1, "", "error (deg)", 0);
    swim_svg_polyline(s, &e, p->t, err, m, 1, "#c8322d", 1.2, NULL);
    swim_svg_legend(s, 650, 227, "#c8322d", NULL, "heading error: reference - heading");
    if (any_finite(cr, m)) {
        swim_svg_range(cr, m, 1, &v0, &v1);
        swim_svg_axes c = swim_svg_panel(s, 640, 375, 430, 95, t0, t1, v0, v1, "",
                                         "cross-track (mm)", 0);
        swim_svg_polyline(s, &c, p->t, cr, m, 1, "#2a9d3a", 1.2, NULL);
        swim_svg_legend(s, 650, 367, "#2a9d3a", NULL, "cross-track (left of the leg: +)");
    }
    double w[2];
    swim_svg_range(p->omega1, m, 1, &v0, &v1);
    swim_svg_range(p->omega2, m, 1, &w[0], &w[1]);
    swim_svg_axes g = swim_svg_panel(s, 640, 515, 430, 145, t0, t1, fmin(v0, w[0]),
                                     fmax(v1, w[1]), "t (s)", "gait (rad/s)", 0);
    swim_svg_polyline(s, &g, p->t, p->omega1, m, 1, "#1f5fbf", 1.4, NULL);
    swim_svg_polyline(s, &g, p->t, p->omega2, m, 1, "#6a3d9a", 1.4, "4,2");
    swim_svg_legend(s, 650, 507, "#1f5fbf", NULL, "omega1");
    swim_svg_legend(s, 740, 507, "#6a3d9a", "4,2", "omega2");
    free(buf);
    *t_end = t1;
    return 1;
}

/* The water row at py: the current's x and y against time, true and
 * estimated, in mm/s; 0 when there is neither. */
static int current_row(swim_svg *s, const swim_run_plot *p, double py, double t1)
{
    int m = p->n_cycles;
    struct {
        const double *v;
        const char *color, *dash, *label;
    } line[4] = {{p->current_x, CURRENT_COLOR, NULL, "true x"},
                 {p->est_current_x, EST_X_COLOR, "5,3", "estimated x"},
                 {p->current_y, CURRENT_Y_COLOR, NULL, "true y"},
                 {p->est_current_y, EST_Y_COLOR, "5,3", "estimated y"}};
    int drawn[4], any = 0;
    for (int j = 0; j < 4; j++)
        any |= drawn[j] = any_finite(line[j].v, m);
    double *mm = any ? malloc(sizeof(double) * 4 * (size_t)m) : NULL;
    if (!mm)
        return 0;
    for (int j = 0; j < 4; j++)
        for (int k = 0; k < m; k++)
            mm[j * m + k] = drawn[j] ? 1000 * line[j].v[k] : NAN;
    double v0, v1;
    swim_svg_range(mm, 4 * m, 1, &v0, &v1);
    swim_svg_axes a = swim_svg_panel(s, 70, py, 1000, 150, 0, t1, v0, v1, "t (s)",
                                     "current (mm/s)", 0);
    double lx = 80;
    for (int j = 0; j < 4; j++) {
        if (!drawn[j])
            continue;
        swim_svg_polyline(s, &a, p->t, mm + j * m, m, 1, line[j].color, 1.4, line[j].dash);
        swim_svg_legend(s, lx, py - 8, line[j].color, line[j].dash, line[j].label);
        lx += 120;
    }
    free(mm);
    return 1;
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

/* A window's series into t and v (degrees); its count. */
static int window_series(const swim_board_window *w, double *t, double *v)
{
    for (int i = 0; i < w->n; i++) {
        t[i] = w->p[i].t;
        v[i] = w->p[i].v * DEG;
    }
    return w->n;
}

/* The board's row at py: the phi its pulses commanded against the phi
 * the servo reached over the window of its hardest turn; its heading less
 * the true one, with the frames rejected and lost; its load. */
static void board_row(swim_svg *s, const swim_run_plot *p, double py, double t1)
{
    const swim_board_trace *b = p->board;
    const swim_board_windows *w = &b->win;
    int cap = SWIM_BOARD_WINDOW_CAP > p->n_cycles ? SWIM_BOARD_WINDOW_CAP : p->n_cycles;
    cap = cap > SWIM_BOARD_TRACE_CAP ? cap : SWIM_BOARD_TRACE_CAP;
    double *buf = malloc(sizeof(double) * 4 * (size_t)cap);
    if (!buf)
        return;
    double *tc = buf, *vc = tc + cap, *ts = vc + cap, *vs = ts + cap;
    int nc = window_series(&w->shown_cmd, tc, vc), ns = window_series(&w->shown_servo, ts, vs);
    double v0, v1, from = w->shown_to > w->shown_from ? w->shown_from : 0,
                   to = w->shown_to > w->shown_from ? w->shown_to : 1;
    swim_svg_range(vc, nc, 1, &v0, &v1);
    swim_svg_axes a = swim_svg_panel(s, 70, py, 460, 200, from, to, v0, v1, "t (s)",
                                     "phi (deg)", 0);
    swim_svg_polyline(s, &a, tc, vc, nc, 1, "#6a3d9a", 1.4, NULL);
    swim_svg_polyline(s, &a, ts, vs, ns, 1, SERVO_COLOR, 1.4, "4,2");
    char title[120];
    snprintf(title, sizeof title, "%d cycles to the hardest turn (omega1 %.2f, omega2 %.2f rad/s)",
             SWIM_BOARD_WINDOW_CYCLES, w->shown_omega1, w->shown_omega2);
    swim_svg_text(s, 300, py - 8, "middle", 12, "#222", title);
    swim_svg_legend(s, 80, py + 250, "#6a3d9a", NULL, "phi commanded by the pulses");
    if (ns > 0)
        swim_svg_legend(s, 280, py + 250, SERVO_COLOR, "4,2", "phi the servo reached");
    int m = p->n_cycles;
    for (int k = 0; k < m; k++)
        vc[k] = swim_wrap_angle(p->measured[k] - p->heading[k]) * DEG;
    swim_svg_range(vc, m, 1, &v0, &v1);
    swim_svg_axes h = swim_svg_panel(s, 640, py, 430, 110, 0, t1, v0, v1, "",
                                     "board - true (deg)", 0);
    swim_svg_polyline(s, &h, p->t, vc, m, 1, "#1f5fbf", 1.2, NULL);
    event_marks(s, &h, &b->rejected, 0.12, "#c8322d");
    event_marks(s, &h, &b->lost, 0.24, "#222");
    double lx = 650;
    swim_svg_legend(s, lx, py - 8, "#1f5fbf", NULL, "the board's cycle-mean heading less the truth");
    lx += 260;
    if (b->rejected.n > 0) {
        swim_svg_legend(s, lx, py - 8, "#c8322d", NULL, "frame rejected");
        lx += 100;
    }
    if (b->lost.n > 0)
        swim_svg_legend(s, lx, py - 8, "#222", NULL, "frame lost");
    int n = 0;
    for (int i = 0; i < b->load.n; i++, n++) {
        tc[n] = b->load.p[i].t;
        vc[n] = 100 * b->load.p[i].v;
    }
    swim_svg_range(vc, n, 1, &v0, &v1);
    swim_svg_axes l = swim_svg_panel(s, 640, py + 160, 430, 80, 0, t1, 0, v1 > 1 ? v1 : 1,
                                     "t (s)", "busiest tick (%)", 0);
    swim_svg_polyline(s, &l, tc, vc, n, 1, "#2a9d3a", 1.2, NULL);
    free(buf);
}

void swim_plot_run(FILE *f, const swim_run_plot *p, const char *title)
{
    const swim_trace *trace = p->trace;
    int cap = trace->n + 1 + p->n_wp;
    double *buf = malloc(sizeof(double) * 2 * (size_t)cap);
    if (!buf)
        return;
    double *x = buf, *y = x + cap;
    int n = swim_trace_column(trace, COL(x), x);
    swim_trace_column(trace, COL(y), y);
    /* the range covers the path and the waypoints */
    for (int i = 0; i < p->n_wp; i++) {
        x[n + i] = p->wp_x[i];
        y[n + i] = p->wp_y[i];
    }
    int m = p->n_cycles;
    int water = m > 0 && (any_nonzero(p->current_x, m) || any_nonzero(p->current_y, m) ||
                          any_finite(p->est_current_x, m));
    int board = m > 0 && p->board && p->board->any && p->measured;
    double board_y = water ? 1070 : 830, height = board ? board_y + 290 : water ? 1010 : 770;
    swim_svg s;
    swim_svg_begin(&s, f, 1100, height, title);
    path_panel(&s, p, x, y, n);
    double t1;
    if (m > 0 && cycle_panels(&s, p, &t1)) {
        if (water)
            current_row(&s, p, 810, t1);
        if (board)
            board_row(&s, p, board_y, t1);
    }
    swim_svg_end(&s);
    free(buf);
}
