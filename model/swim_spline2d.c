/* Bicubic interpolation with gradients on a uniform grid. */
#include "swim_spline2d.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Slopes of the cubic spline through n equally spaced values v[k*stride]:
 * m[k-1] + 4 m[k] + m[k+1] = 3 (v[k+1] - v[k-1]) / h inside, end slopes
 * clamped to third-order one-sided differences. Thomas algorithm. */
static void spline_slopes(const double *v, int n, long stride, double h,
                          double *m, long mstride, double *work)
{
    double *c = work, *d = work + n;
#define V(k) v[(long)(k) * stride]
    double m0 = (-11 * V(0) + 18 * V(1) - 9 * V(2) + 2 * V(3)) / (6 * h);
    double mn = (11 * V(n - 1) - 18 * V(n - 2) + 9 * V(n - 3) - 2 * V(n - 4)) / (6 * h);
    /* unknowns m[1..n-2] */
    int k, u = n - 2;
    for (k = 0; k < u; k++) {
        double rhs = 3 * (V(k + 2) - V(k)) / h;
        if (k == 0)
            rhs -= m0;
        if (k == u - 1)
            rhs -= mn;
        double denom = 4 - (k ? c[k - 1] : 0);
        c[k] = 1 / denom;
        d[k] = (rhs - (k ? d[k - 1] : 0)) / denom;
    }
    m[0] = m0;
    m[(long)(n - 1) * mstride] = mn;
    double next = 0;
    for (k = u - 1; k >= 0; k--) {
        next = d[k] - (k < u - 1 ? c[k] * next : 0);
        m[(long)(k + 1) * mstride] = next;
    }
#undef V
}

swim_status swim_spline2d_init(swim_spline2d *s, int nx, int ny, double x0,
                               double x1, double y0, double y1,
                               const double *values)
{
    memset(s, 0, sizeof *s);
    if (nx < 4 || ny < 4 || !(x1 > x0) || !(y1 > y0))
        return SWIM_ERR_INVALID;
    size_t n = (size_t)nx * ny;
    s->nx = nx;
    s->ny = ny;
    s->x0 = x0;
    s->y0 = y0;
    s->hx = (x1 - x0) / (nx - 1);
    s->hy = (y1 - y0) / (ny - 1);
    s->f = malloc(4 * n * sizeof(double));
    double *work = malloc(2 * (size_t)(nx > ny ? nx : ny) * sizeof(double));
    if (!s->f || !work) {
        free(s->f);
        free(work);
        s->f = NULL;
        return SWIM_ERR_NOMEM;
    }
    s->fx = s->f + n;
    s->fy = s->fx + n;
    s->fxy = s->fy + n;
    memcpy(s->f, values, n * sizeof(double));
    for (int j = 0; j < ny; j++) /* along x: column j */
        spline_slopes(s->f + j, nx, ny, s->hx, s->fx + j, ny, work);
    for (int i = 0; i < nx; i++) { /* along y: row i */
        spline_slopes(s->f + (long)i * ny, ny, 1, s->hy, s->fy + (long)i * ny, 1, work);
        spline_slopes(s->fx + (long)i * ny, ny, 1, s->hy, s->fxy + (long)i * ny, 1, work);
    }
    free(work);
    return SWIM_OK;
}

void swim_spline2d_free(swim_spline2d *s)
{
    free(s->f);
    memset(s, 0, sizeof *s);
}

/* Cubic Hermite basis on [0, 1] and its derivative. */
static void hermite(double t, double b[4], double db[4])
{
    double t2 = t * t, t3 = t2 * t;
    b[0] = 2 * t3 - 3 * t2 + 1;
    b[1] = t3 - 2 * t2 + t;
    b[2] = -2 * t3 + 3 * t2;
    b[3] = t3 - t2;
    db[0] = 6 * t2 - 6 * t;
    db[1] = 3 * t2 - 4 * t + 1;
    db[2] = -6 * t2 + 6 * t;
    db[3] = 3 * t2 - 2 * t;
}

void swim_grid_cell(double u, int n, int *cell, double *t)
{
    if (!(u > 0))
        u = 0;
    if (u > n - 1)
        u = n - 1;
    int c = (int)u;
    if (c > n - 2)
        c = n - 2;
    *cell = c;
    *t = u - c;
}

static void locate(double x, double x0, double h, int n, int *cell, double *t)
{
    swim_grid_cell((x - x0) / h, n, cell, t);
}

void swim_spline2d_locate(const swim_spline2d *s, double x, double y,
                          swim_spline2d_at *at)
{
    int i, j;
    double tx, ty, bx[4], dbx[4], by[4], dby[4];
    locate(x, s->x0, s->hx, s->nx, &i, &tx);
    locate(y, s->y0, s->hy, s->ny, &j, &ty);
    hermite(tx, bx, dbx);
    hermite(ty, by, dby);
    at->k00 = (long)i * s->ny + j;
    for (int a = 0; a < 2; a++)
        for (int b = 0; b < 2; b++) {
            int c = 2 * a + b;
            /* x basis: value weight bx[2a], slope weight bx[2a+1] * hx */
            double wx = bx[2 * a], sx = bx[2 * a + 1] * s->hx;
            double dwx = dbx[2 * a] / s->hx, dsx = dbx[2 * a + 1];
            double wy = by[2 * b], sy = by[2 * b + 1] * s->hy;
            double dwy = dby[2 * b] / s->hy, dsy = dby[2 * b + 1];
            at->wv[c][0] = wx * wy;
            at->wv[c][1] = sx * wy;
            at->wv[c][2] = wx * sy;
            at->wv[c][3] = sx * sy;
            at->wx[c][0] = dwx * wy;
            at->wx[c][1] = dsx * wy;
            at->wx[c][2] = dwx * sy;
            at->wx[c][3] = dsx * sy;
            at->wy[c][0] = wx * dwy;
            at->wy[c][1] = sx * dwy;
            at->wy[c][2] = wx * dsy;
            at->wy[c][3] = sx * dsy;
        }
}

double swim_spline2d_apply(const swim_spline2d *s, const swim_spline2d_at *at,
                           double *dfdx, double *dfdy)
{
    double v = 0, vx = 0, vy = 0;
    for (int c = 0; c < 4; c++) {
        long k = at->k00 + (c >> 1) * s->ny + (c & 1);
        double f[4] = {s->f[k], s->fx[k], s->fy[k], s->fxy[k]};
        for (int q = 0; q < 4; q++) {
            v += at->wv[c][q] * f[q];
            vx += at->wx[c][q] * f[q];
            vy += at->wy[c][q] * f[q];
        }
    }
    if (dfdx)
        *dfdx = vx;
    if (dfdy)
        *dfdy = vy;
    return v;
}

double swim_spline2d_eval(const swim_spline2d *s, double x, double y,
                          double *dfdx, double *dfdy)
{
    swim_spline2d_at at;
    swim_spline2d_locate(s, x, y, &at);
    return swim_spline2d_apply(s, &at, dfdx, dfdy);
}
