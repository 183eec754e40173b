/* SVG primitives: axes, polylines, arrows, labels. */
#include "swim_svg.h"

#include <math.h>
#include <string.h>

static void put_escaped(FILE *f, const char *t)
{
    for (; *t; t++) {
        switch (*t) {
        case '<': fputs("&lt;", f); break;
        case '>': fputs("&gt;", f); break;
        case '&': fputs("&amp;", f); break;
        case '"': fputs("&quot;", f); break;
        default: fputc(*t, f);
        }
    }
}

void swim_svg_begin(swim_svg *s, FILE *f, double width, double height,
                    const char *title)
{
    s->f = f;
    fprintf(f,
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%g\" height=\"%g\" "
            "viewBox=\"0 0 %g %g\" font-family=\"sans-serif\">\n"
            "<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n",
            width, height, width, height);
    swim_svg_text(s, width / 2, 22, "middle", 16, "#222", title);
}

void swim_svg_end(swim_svg *s)
{
    fputs("</svg>\n", s->f);
}

static double map_x(const swim_svg_axes *a, double x)
{
    return a->px + (x - a->xmin) / (a->xmax - a->xmin) * a->pw;
}

static double map_y(const swim_svg_axes *a, double y)
{
    return a->py + a->ph - (y - a->ymin) / (a->ymax - a->ymin) * a->ph;
}

static double nice_step(double span, int target)
{
    double raw = span / target;
    double mag = pow(10.0, floor(log10(raw)));
    double f = raw / mag;
    double nice = f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10;
    return nice * mag;
}

void swim_svg_range(const double *v, int n, int stride, double *lo, double *hi)
{
    double a = INFINITY, b = -INFINITY;
    for (int i = 0; i < n; i++) {
        double x = v[(long)i * stride];
        if (isfinite(x)) {
            a = fmin(a, x);
            b = fmax(b, x);
        }
    }
    if (!(a <= b))
        a = 0, b = 1;
    double pad = 0.05 * (b - a);
    if (pad <= 1e-12 * fmax(1.0, fabs(a)))
        pad = fmax(1e-3, 0.05 * fabs(a));
    *lo = a - pad;
    *hi = b + pad;
}

swim_svg_axes swim_svg_panel(swim_svg *s, double px, double py, double pw,
                             double ph, double xmin, double xmax, double ymin,
                             double ymax, const char *xlabel,
                             const char *ylabel, int equal_aspect)
{
    swim_svg_axes a = {px, py, pw, ph, xmin, xmax, ymin, ymax};
    if (equal_aspect) {
        double sx = (xmax - xmin) / pw, sy = (ymax - ymin) / ph;
        double sc = fmax(sx, sy);
        double cx = 0.5 * (xmin + xmax), cy = 0.5 * (ymin + ymax);
        a.xmin = cx - 0.5 * sc * pw;
        a.xmax = cx + 0.5 * sc * pw;
        a.ymin = cy - 0.5 * sc * ph;
        a.ymax = cy + 0.5 * sc * ph;
    }
    FILE *f = s->f;
    fprintf(f, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" "
               "fill=\"none\" stroke=\"#444\"/>\n", px, py, pw, ph);
    char buf[64];
    double step = nice_step(a.xmax - a.xmin, 6);
    for (double t = ceil(a.xmin / step) * step; t <= a.xmax + 1e-9 * step; t += step) {
        double X = map_x(&a, t);
        fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" "
                   "stroke=\"#ddd\"/>\n", X, py, X, py + ph);
        snprintf(buf, sizeof buf, "%g", fabs(t) < 1e-9 * step ? 0.0 : t);
        if (xlabel) /* NULL: categories, labelled by the caller */
            swim_svg_text(s, X, py + ph + 14, "middle", 11, "#333", buf);
    }
    step = nice_step(a.ymax - a.ymin, 5);
    for (double t = ceil(a.ymin / step) * step; t <= a.ymax + 1e-9 * step; t += step) {
        double Y = map_y(&a, t);
        fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" "
                   "stroke=\"#ddd\"/>\n", px, Y, px + pw, Y);
        snprintf(buf, sizeof buf, "%g", fabs(t) < 1e-9 * step ? 0.0 : t);
        swim_svg_text(s, px - 4, Y + 4, "end", 11, "#333", buf);
    }
    if (xlabel)
        swim_svg_text(s, px + pw / 2, py + ph + 30, "middle", 12, "#222", xlabel);
    fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"12\" fill=\"#222\" "
               "text-anchor=\"middle\" transform=\"rotate(-90 %.1f %.1f)\">",
            px - 46, py + ph / 2, px - 46, py + ph / 2);
    put_escaped(f, ylabel);
    fputs("</text>\n", f);
    return a;
}

void swim_svg_polyline(swim_svg *s, const swim_svg_axes *a, const double *x,
                       const double *y, int n, int stride, const char *color,
                       double width, const char *dash)
{
    /* a point not finite breaks the line: a gap is not joined across */
    int open = 0;
    for (int i = 0; i < n; i++) {
        long k = (long)i * stride;
        if (!isfinite(x[k]) || !isfinite(y[k])) {
            if (open)
                fputs("\"/>\n", s->f);
            open = 0;
            continue;
        }
        if (!open)
            fprintf(s->f, "<polyline fill=\"none\" stroke=\"%s\" stroke-width=\"%g\"%s%s%s "
                          "points=\"", color, width, dash ? " stroke-dasharray=\"" : "",
                    dash ? dash : "", dash ? "\"" : "");
        open = 1;
        fprintf(s->f, "%.1f,%.1f ", map_x(a, x[k]), map_y(a, y[k]));
    }
    if (open)
        fputs("\"/>\n", s->f);
}

void swim_svg_point(const swim_svg_axes *a, double x, double y, double *px, double *py)
{
    *px = map_x(a, x);
    *py = map_y(a, y);
}

void swim_svg_cross(swim_svg *s, const swim_svg_axes *a, double x, double y, double r,
                    const char *color)
{
    double X = map_x(a, x), Y = map_y(a, y);
    fprintf(s->f, "<path d=\"M%.1f,%.1f L%.1f,%.1f M%.1f,%.1f L%.1f,%.1f\" stroke=\"%s\" "
                  "stroke-width=\"2.5\" fill=\"none\"/>\n",
            X - r, Y - r, X + r, Y + r, X - r, Y + r, X + r, Y - r, color);
}

void swim_svg_arrow(swim_svg *s, const swim_svg_axes *a, double x, double y,
                    double angle, double len, const char *color)
{
    swim_svg_arrow_wide(s, a, x, y, angle, len, color, 1.3);
}

void swim_svg_arrow_wide(swim_svg *s, const swim_svg_axes *a, double x, double y,
                         double angle, double len, const char *color, double width)
{
    double X = map_x(a, x), Y = map_y(a, y);
    /* screen y points down */
    double dx = cos(angle) * len, dy = -sin(angle) * len;
    double X2 = X + dx, Y2 = Y + dy;
    double hx = -dx * 0.3, hy = -dy * 0.3;
    fprintf(s->f,
            "<path d=\"M%.1f,%.1f L%.1f,%.1f M%.1f,%.1f L%.1f,%.1f M%.1f,%.1f "
            "L%.1f,%.1f\" stroke=\"%s\" stroke-width=\"%.2g\" fill=\"none\"/>\n",
            X, Y, X2, Y2, X2, Y2, X2 + hx * 0.94 - hy * 0.5, Y2 + hy * 0.94 + hx * 0.5,
            X2, Y2, X2 + hx * 0.94 + hy * 0.5, Y2 + hy * 0.94 - hx * 0.5, color, width);
}

void swim_svg_marker(swim_svg *s, const swim_svg_axes *a, double x, double y,
                     double r, const char *color, int filled)
{
    fprintf(s->f, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"%g\" stroke=\"%s\" "
                  "fill=\"%s\"/>\n", map_x(a, x), map_y(a, y), r, color,
            filled ? color : "none");
}

void swim_svg_circle_data(swim_svg *s, const swim_svg_axes *a, double x,
                          double y, double radius, const char *color)
{
    double r = radius / (a->xmax - a->xmin) * a->pw;
    fprintf(s->f, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"%.1f\" stroke=\"%s\" "
                  "stroke-dasharray=\"3,3\" fill=\"none\"/>\n",
            map_x(a, x), map_y(a, y), r, color);
}

void swim_svg_text(swim_svg *s, double px, double py, const char *anchor,
                   double size, const char *color, const char *text)
{
    fprintf(s->f, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"%g\" fill=\"%s\" "
                  "text-anchor=\"%s\">", px, py, size, color, anchor);
    put_escaped(s->f, text);
    fputs("</text>\n", s->f);
}

void swim_svg_band(swim_svg *s, const swim_svg_axes *a, double y_lo, double y_hi,
                   const char *color, double opacity)
{
    double top = fmax(fmin(y_hi, a->ymax), a->ymin), bottom = fmin(fmax(y_lo, a->ymin), a->ymax);
    if (!(top > bottom))
        return;
    double Y0 = map_y(a, top), Y1 = map_y(a, bottom);
    fprintf(s->f, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"%s\" "
                  "fill-opacity=\"%.2f\" stroke=\"none\"/>\n",
            a->px, Y0, a->pw, Y1 - Y0, color, opacity);
}

void swim_svg_legend_box(swim_svg *s, double px, double py, const char *color, double opacity,
                         const char *label)
{
    fprintf(s->f, "<rect x=\"%.1f\" y=\"%.1f\" width=\"18\" height=\"9\" fill=\"%s\" "
                  "fill-opacity=\"%.2f\"/>\n",
            px, py - 4.5, color, opacity);
    swim_svg_text(s, px + 22, py + 4, "start", 11, "#222", label);
}

void swim_svg_label(swim_svg *s, double px, double py, double size, const char *color,
                    const char *text)
{
    /* a white outline under the glyphs: readable over a path */
    fprintf(s->f, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"%g\" fill=\"%s\" stroke=\"#fff\" "
                  "stroke-width=\"3\" paint-order=\"stroke\" font-weight=\"bold\">",
            px, py, size, color);
    put_escaped(s->f, text);
    fputs("</text>\n", s->f);
}

void swim_svg_legend_marker(swim_svg *s, double px, double py, const char *color,
                            const char *label)
{
    fprintf(s->f, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"4\" fill=\"%s\"/>\n", px + 9, py,
            color);
    swim_svg_text(s, px + 22, py + 4, "start", 11, "#222", label);
}

void swim_svg_legend_cross(swim_svg *s, double px, double py, const char *color,
                           const char *label)
{
    swim_svg_axes unit = {px + 9, py, 1, 1, 0, 1, -1, 0};
    swim_svg_cross(s, &unit, 0, 0, 4, color);
    swim_svg_text(s, px + 22, py + 4, "start", 11, "#222", label);
}

void swim_svg_legend_arrow(swim_svg *s, double px, double py, double length_px,
                           const char *color, const char *label)
{
    swim_svg_axes unit = {px, py, 1, 1, 0, 1, -1, 0};
    swim_svg_arrow(s, &unit, 0, 0, 0, length_px, color);
    swim_svg_text(s, px + length_px + 4, py + 4, "start", 11, "#222", label);
}

void swim_svg_legend(swim_svg *s, double px, double py, const char *color,
                     const char *dash, const char *label)
{
    fprintf(s->f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" "
                  "stroke=\"%s\" stroke-width=\"2\"%s%s%s/>\n",
            px, py, px + 18, py, color, dash ? " stroke-dasharray=\"" : "",
            dash ? dash : "", dash ? "\"" : "");
    swim_svg_text(s, px + 22, py + 4, "start", 11, "#222", label);
}
