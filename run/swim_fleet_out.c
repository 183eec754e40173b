/* A fleet's own outputs: summary.json, current_field.csv and plot.svg,
 * committed together (each robot's are its session's). */
#include "swim_fleet_state.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "swim_json.h"
#include "swim_outfile.h"
#include "swim_svg.h"
#include "swim_version.h"

enum { OUT_SUMMARY, OUT_FIELD, OUT_PLOT, OUT_N };
static const char *const names[OUT_N] = {"summary.json", "current_field.csv", "plot.svg"};

/* A number, or null when not known. */
static void number(cJSON *o, const char *name, double v)
{
    if (isfinite(v))
        cJSON_AddNumberToObject(o, name, v);
    else
        cJSON_AddNullToObject(o, name);
}

static swim_status write_summary(const swim_fleet_run *F, swim_outfile *of, swim_error *err)
{
    const swim_fleet_result *r = F->res;
    cJSON *o = cJSON_CreateObject(), *robots = o ? cJSON_AddArrayToObject(o, "robots") : NULL;
    if (!o || !robots) {
        cJSON_Delete(o);
        swim_error_set(err, of->path, NULL, NULL, "out of memory");
        return SWIM_ERR_NOMEM;
    }
    cJSON_AddStringToObject(o, "version", swim_version());
    cJSON_AddStringToObject(o, "scenario", F->sc0->path);
    cJSON_AddNumberToObject(o, "robots_n", F->n);
    cJSON_AddBoolToObject(o, "completed", r->completed);
    cJSON_AddBoolToObject(o, "stopped_on_contact", r->stopped_on_contact);
    cJSON_AddNumberToObject(o, "time_s", r->time_s);
    cJSON_AddNumberToObject(o, "separation_m", r->separation_m);
    number(o, "min_separation_m", r->min_separation_m);
    cJSON_AddNumberToObject(o, "contacts", r->contacts);
    cJSON_AddNumberToObject(o, "formation_changes", r->changes);
    number(o, "formation_error_rms_m", r->formation_error_rms_m);
    number(o, "station_error_rms_m", r->station_error_rms_m);
    number(o, "current_field_rms_m_s", r->field_rms_robots_m_s);
    number(o, "current_field_grid_rms_m_s", r->field_rms_grid_m_s);
    number(o, "wall_s", r->wall_s);
    for (int i = 0; i < F->n; i++) {
        cJSON *b = cJSON_CreateObject();
        if (!b)
            continue;
        cJSON_AddNumberToObject(b, "robot", i + 1);
        cJSON_AddStringToObject(b, "stop_reason", r->stop[i]);
        number(b, "crosstrack_rms_m", r->crosstrack_rms_m[i]);
        number(b, "slot_error_rms_m", r->slot_rms_m[i]);
        cJSON_AddItemToArray(robots, b);
    }
    return swim_json_emit(of->f, o, of->path, err); /* o is freed */
}

static void write_field(const swim_fleet_run *F, FILE *f)
{
    fprintf(f, "x_m,y_m,vx_m_s,vy_m_s,true_vx_m_s,true_vy_m_s,sigma_m_s\n");
    for (long k = 0; k < F->n_grid; k++) {
        const swim_fleet_grid_point *q = &F->grid[k];
        fprintf(f, "%.4f,%.4f,%.6g,%.6g,%.6g,%.6g,%.6g\n", q->x, q->y, q->cx, q->cy, q->tx,
                q->ty, q->sigma);
    }
}

/* ---- the plot ---------------------------------------------------------------- */

static const char *const hues[] = {"#1f5fbf", "#e08a00", "#2a9d3a", "#d6279a", "#7b4fb0",
                                   "#138a8a", "#a6611a", "#555555"};
#define HUE(i) hues[(i) % (int)(sizeof hues / sizeof hues[0])]

/* Each robot's path, its start and end; every waypoint with its
 * formation's slots as the fleet takes it there. */
static void draw_tank(swim_svg *s, const swim_fleet_run *F, const swim_svg_axes *a)
{
    const swim_waypoints *w = &F->sc0->waypoints;
    const swim_fleet_settings *f = &F->sc0->fleet;
    /* the reference's path, dashed */
    double px[SWIM_ROUTE_MAX + 1], py[SWIM_ROUTE_MAX + 1];
    px[0] = py[0] = 0;
    for (int i = 0; i < F->n; i++) {
        px[0] += f->x[i] / F->n;
        py[0] += f->y[i] / F->n;
    }
    for (int k = 0; k < w->n; k++) {
        px[k + 1] = w->point[k].x;
        py[k + 1] = w->point[k].y;
    }
    swim_svg_polyline(s, a, px, py, w->n + 1, 1, "#b07cc6", 1.2, "6,4");
    const swim_formation *fm = NULL;
    for (int k = 0; k < w->n; k++) {
        if (w->formation[k][0])
            fm = swim_formation_find(f, w->formation[k]);
        double dx = px[k + 1] - px[k], dy = py[k + 1] - py[k];
        double heading = swim_heading_of(dx, dy);
        for (int j = 0; fm && j < fm->n; j++) {
            swim_point p = swim_formation_place(w->point[k], heading, fm->slot[j]);
            swim_svg_circle_data(s, a, p.x, p.y, 0.5 * F->sep, "#b07cc6");
        }
        char label[64];
        snprintf(label, sizeof label, "%d%s%s", k + 1, w->formation[k][0] ? " " : "",
                 w->formation[k]);
        double lx, ly;
        swim_svg_point(a, w->point[k].x, w->point[k].y, &lx, &ly);
        swim_svg_label(s, lx + 6, ly - 6, 11, "#6a3d9a", label);
    }
    for (int i = 0; i < F->n; i++) {
        const swim_fleet_robot *R = &F->r[i];
        long n = R->n_path + 1;
        double *x = malloc(sizeof *x * (size_t)n), *y = malloc(sizeof *y * (size_t)n);
        if (x && y) {
            x[0] = f->x[i];
            y[0] = f->y[i];
            for (long k = 0; k < R->n_path; k++) {
                x[k + 1] = R->path[k].x;
                y[k + 1] = R->path[k].y;
            }
            swim_svg_polyline(s, a, x, y, (int)n, 1, HUE(i), 1.3, NULL);
            swim_svg_marker(s, a, x[0], y[0], 3, HUE(i), 0);
            swim_svg_marker(s, a, x[n - 1], y[n - 1], 3, HUE(i), 1);
        }
        free(x);
        free(y);
    }
}

static void draw_separation(swim_svg *s, const swim_fleet_run *F, double px, double py,
                            double pw, double ph)
{
    double top = F->sep * 3, t1 = F->n_sep ? F->sep_t[F->n_sep - 1] : 1;
    for (long k = 0; k < F->n_sep; k++)
        if (isfinite(F->sep_d[k]))
            top = fmax(top, fmin(F->sep_d[k] * 1.1, 10 * F->sep));
    swim_svg_axes a = swim_svg_panel(s, px, py, pw, ph, 0, fmax(t1, 1), 0, top, "t (s)",
                                     "least separation (m)", 0);
    double tx[2] = {0, fmax(t1, 1)}, sy[2] = {F->sep, F->sep}, cy[2] = {F->contact, F->contact};
    swim_svg_polyline(s, &a, tx, sy, 2, 1, "#2a9d3a", 2, "5,3");
    swim_svg_polyline(s, &a, tx, cy, 2, 1, "#d62728", 2, "5,3");
    double *d = malloc(sizeof *d * (size_t)(F->n_sep ? F->n_sep : 1));
    if (d) {
        for (long k = 0; k < F->n_sep; k++)
            d[k] = fmin(F->sep_d[k], top);
        swim_svg_polyline(s, &a, F->sep_t, d, (int)F->n_sep, 1, "#1f5fbf", 1.3, NULL);
    }
    free(d);
    swim_svg_legend(s, px + 10, py + 14, "#1f5fbf", NULL, "the closest two robots");
    swim_svg_legend(s, px + 10, py + 28, "#2a9d3a", "5,3", "the separation kept");
    swim_svg_legend(s, px + 10, py + 42, "#d62728", "5,3", "contact (two radii)");
}

static void draw_field(swim_svg *s, const swim_fleet_run *F, double px, double py, double pw,
                       double ph)
{
    double x0, x1, y0, y1, pad = 0.5 * F->grid_h; /* the edge's arrows whole */
    swim_fleet_extent(F, &x0, &x1, &y0, &y1);
    x0 -= pad, x1 += pad, y0 -= pad, y1 += pad;
    y1 += 0.18 * (y1 - y0); /* room for the legend's two lines above the arrows */
    swim_svg_axes a = swim_svg_panel(s, px, py, pw, ph, x0, x1, y0, y1, "x (m)", "y (m)", 1);
    if (!F->field.fitted) {
        swim_svg_text(s, px + pw / 2, py + ph / 2, "middle", 12, "#555555",
                      "no field: no robot estimated the current");
        return;
    }
    double most = 0; /* the strongest current, true or estimated (fmax skips NAN) */
    for (long k = 0; k < F->n_grid; k++) {
        const swim_fleet_grid_point *q = &F->grid[k];
        most = fmax(most, fmax(hypot(q->cx, q->cy), hypot(q->tx, q->ty)));
    }
    most = fmax(most, 0.005);
    double h = F->grid_h, ppm = a.pw / (a.xmax - a.xmin), scale = 0.9 * h * ppm / most;
    for (long k = 0; k < F->n_grid; k++) {
        const swim_fleet_grid_point *q = &F->grid[k];
        double lt = hypot(q->tx, q->ty) * scale, le = hypot(q->cx, q->cy) * scale;
        if (lt > 0.5) /* the truth wide under the estimate, both seen where they agree */
            swim_svg_arrow_wide(s, &a, q->x, q->y, atan2(q->ty, q->tx), lt, "#bbbbbb", 4);
        if (le > 0.5)
            swim_svg_arrow(s, &a, q->x, q->y, atan2(q->cy, q->cx), le, "#e08a00");
    }
    char key[96];
    if (F->o->live) { /* a real tank's water is known only by the estimate */
        snprintf(key, sizeof key, "%.3g m/s: the fleet's estimate", most);
        swim_svg_legend_arrow(s, px + 10, py + 14, 0.9 * h * ppm, "#e08a00", key);
        return;
    }
    snprintf(key, sizeof key, "%.3g m/s: the true current", most);
    swim_svg_legend_arrow(s, px + 10, py + 14, 0.9 * h * ppm, "#bbbbbb", key);
    swim_svg_legend_arrow(s, px + 10, py + 28, 0.9 * h * ppm, "#e08a00",
                          "the fleet's estimate");
}

static void write_plot(const swim_fleet_run *F, FILE *f)
{
    const swim_fleet_result *r = F->res;
    char title[1400];
    const char *name = strrchr(F->sc0->path, '/'); /* a long path would run off the figure */
    name = name ? name + 1 : F->sc0->path;
    snprintf(title, sizeof title, "%.1100s: %d robots, %s in %.1f s; least separation %.3f m, "
             "%d contacts; formation error RMS %.3f m", name, F->n,
             r->completed ? "completed" : "not completed", r->time_s, r->min_separation_m,
             r->contacts, r->formation_error_rms_m);
    swim_svg s;
    swim_svg_begin(&s, f, 1100, 620, title);
    double x0, x1, y0, y1;
    swim_fleet_extent(F, &x0, &x1, &y0, &y1);
    y1 += 0.12 * (y1 - y0); /* room for the legend above the paths */
    swim_svg_axes tank = swim_svg_panel(&s, 60, 40, 560, 540, x0, x1, y0, y1, "x (m)",
                                        "y (m)", 1);
    draw_tank(&s, F, &tank);
    swim_svg_legend(&s, 70, 54, "#b07cc6", "6,4", "the formation's reference point, waypoint to waypoint");
    swim_svg_legend_marker(&s, 70, 68, "#b07cc6", "each formation's slots where it is taken (the separation)");
    swim_svg_legend(&s, 70, 82, "#1f5fbf", NULL, "each robot's path, from its start (open) to its end");
    draw_separation(&s, F, 690, 40, 380, 230);
    draw_field(&s, F, 690, 330, 380, 250);
    swim_svg_end(&s);
}

swim_status swim_fleet_write(swim_fleet_run *F, const char *dir, swim_error *err)
{
    swim_outfile out[OUT_N];
    swim_status st = swim_outfiles_open(dir, names, OUT_N, out, err);
    if (st != SWIM_OK)
        return st;
    st = write_summary(F, &out[OUT_SUMMARY], err);
    if (st == SWIM_OK) {
        write_field(F, out[OUT_FIELD].f);
        write_plot(F, out[OUT_PLOT].f);
        swim_outfile *all[OUT_N] = {&out[0], &out[1], &out[2]};
        return swim_outfile_commit_all(all, OUT_N, err);
    }
    swim_outfiles_abort(out, OUT_N);
    return st;
}
