/* A small SVG plotter: panels with axes and "nice" ticks, polylines,
 * arrows, markers and text. SVG is plain text; a drawing library (cairo)
 * would add a large dependency for lines and labels. */
#ifndef SWIM_SVG_H
#define SWIM_SVG_H

#include <stdio.h>

typedef struct {
    FILE *f;
} swim_svg;

typedef struct {
    double px, py, pw, ph;          /* panel rectangle in pixels */
    double xmin, xmax, ymin, ymax;  /* data range */
} swim_svg_axes;

void swim_svg_begin(swim_svg *s, FILE *f, double width, double height,
                    const char *title);
void swim_svg_end(swim_svg *s);

/* Draws frame, grid, ticks and labels; with equal_aspect the data ranges
 * are widened so one unit has the same length on both axes. xlabel NULL:
 * no x tick labels (categories the caller names). */
swim_svg_axes swim_svg_panel(swim_svg *s, double px, double py, double pw,
                             double ph, double xmin, double xmax, double ymin,
                             double ymax, const char *xlabel,
                             const char *ylabel, int equal_aspect);

/* Points (x[i*stride], y[i*stride]), i < n; a point not finite breaks
 * the line there. */
void swim_svg_polyline(swim_svg *s, const swim_svg_axes *a, const double *x,
                       const double *y, int n, int stride, const char *color,
                       double width, const char *dash);
/* A data point's pixel. */
void swim_svg_point(const swim_svg_axes *a, double x, double y, double *px, double *py);
/* An x of half-width r px (a mark on the path). */
void swim_svg_cross(swim_svg *s, const swim_svg_axes *a, double x, double y, double r,
                    const char *color);
void swim_svg_arrow(swim_svg *s, const swim_svg_axes *a, double x, double y,
                    double angle, double length_px, const char *color);
/* The same with its stroke width (px): a wide one under a thin one shows
 * both where they agree (a true field and its estimate). */
void swim_svg_arrow_wide(swim_svg *s, const swim_svg_axes *a, double x, double y,
                         double angle, double length_px, const char *color, double width);
void swim_svg_marker(swim_svg *s, const swim_svg_axes *a, double x, double y,
                     double radius_px, const char *color, int filled);
void swim_svg_circle_data(swim_svg *s, const swim_svg_axes *a, double x,
                          double y, double radius, const char *color);
void swim_svg_text(swim_svg *s, double px, double py, const char *anchor,
                   double size, const char *color, const char *text);
/* A band across the panel between y_lo and y_hi (data units), filled
 * with color at opacity, clipped to the panel. */
void swim_svg_band(swim_svg *s, const swim_svg_axes *a, double y_lo, double y_hi,
                   const char *color, double opacity);
/* A legend entry for a band: a small filled box and its label. */
void swim_svg_legend_box(swim_svg *s, double px, double py, const char *color, double opacity,
                         const char *label);
/* Text with a white outline, readable over lines (a waypoint's number). */
void swim_svg_label(swim_svg *s, double px, double py, double size, const char *color,
                    const char *text);
/* A legend entry for a dot. */
void swim_svg_legend_marker(swim_svg *s, double px, double py, const char *color,
                            const char *label);
/* Legend entries for a cross, and for an arrow of length_px (a scale's key). */
void swim_svg_legend_cross(swim_svg *s, double px, double py, const char *color,
                           const char *label);
void swim_svg_legend_arrow(swim_svg *s, double px, double py, double length_px,
                           const char *color, const char *label);
/* A legend entry: a short line and its label, at pixel (px, py). */
void swim_svg_legend(swim_svg *s, double px, double py, const char *color,
                     const char *dash, const char *label);

/* Min/max over strided data, widened a little, never empty. */
void swim_svg_range(const double *v, int n, int stride, double *lo, double *hi);

#endif
