/* Bicubic spline on a uniform grid, with its gradient.
 *
 * The slopes f_x, f_y and the twist f_xy at the nodes come from 1-D cubic
 * splines along each grid line (C2 inside, end slopes from third-order
 * one-sided differences), then each cell is a bicubic Hermite patch: the
 * surface passes through every node exactly, is C1 everywhere, and its
 * error is O(h^4) for smooth data. */
#ifndef SWIM_SPLINE2D_H
#define SWIM_SPLINE2D_H

#include "swim_status.h"

typedef struct {
    int nx, ny;             /* nodes along x (slow index) and y */
    double x0, hx, y0, hy;
    double *f, *fx, *fy, *fxy;  /* nx * ny each, index i * ny + j */
} swim_spline2d;

/* The cell of u (in node units, clamped to [0, n - 1]) on a line of n >= 2
 * nodes, and the fraction t in [0, 1] within it. Shared by every table
 * interpolated on uniform nodes. */
void swim_grid_cell(double u, int n, int *cell, double *t);

/* values: nx * ny, index i * ny + j; nx, ny >= 4. */
swim_status swim_spline2d_init(swim_spline2d *s, int nx, int ny, double x0,
                               double x1, double y0, double y1,
                               const double *values);
void swim_spline2d_free(swim_spline2d *s);

/* Where a point falls and its Hermite weights: shared by every spline on
 * the same grid, so many fields at one point cost one lookup. */
typedef struct {
    long k00;               /* index of the cell's lower corner */
    double wv[4][4], wx[4][4], wy[4][4]; /* value, d/dx, d/dy weights of f, fx, fy, fxy */
} swim_spline2d_at;

void swim_spline2d_locate(const swim_spline2d *s, double x, double y,
                          swim_spline2d_at *at);
double swim_spline2d_apply(const swim_spline2d *s, const swim_spline2d_at *at,
                           double *dfdx, double *dfdy);

/* Value and (if not NULL) partial derivatives at (x, y), clamped to the grid. */
double swim_spline2d_eval(const swim_spline2d *s, double x, double y,
                          double *dfdx, double *dfdy);

#endif
