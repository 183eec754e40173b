/* A certified lower bound on the length of any path that completes a route.
 *
 * A waypoint is passed when the robot is inside its acceptance circle or
 * past its finish line: in S_i = disk(w_i, r) u {p : u_i.(p - w_i) >= 0}
 * (u_i the leg's direction). S_i lies within the half-plane
 * H_i = {p : u_i.p >= u_i.w_i - r}, so the shortest path from the start
 * through H_1, ..., H_n in order is no longer than any path that completes
 * the route. That path length is the convex problem
 *
 *     min sum_i |p_i - p_(i-1)|   subject to  u_i.p_i >= c_i,
 *
 * whose dual is: max sum_i lambda_i (c_i - u_i.p_0) over lambda >= 0 with
 * |sum_(i>=j) lambda_i u_i| <= 1 for every j. Any such lambda gives a
 * lower bound (weak duality). We solve the primal with the norms smoothed
 * (sqrt(|d|^2 + eps^2), eps shrinking) by accelerated projected gradient;
 * its smoothed unit vectors g_i (|g_i| < 1) give lambda_i = u_i.(g_i -
 * g_(i+1)), kept >= 0, which is scaled until it is dual feasible. The
 * bound is then valid whatever the solver's accuracy; accuracy only makes
 * it tight. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "swim_route.h"
#include "swim_route_bound.h"

typedef struct {
    int n;
    swim_point p0;
    double ux[SWIM_ROUTE_MAX], uy[SWIM_ROUTE_MAX], c[SWIM_ROUTE_MAX];
} half_planes;

static void project(const half_planes *h, int i, swim_point *p)
{
    double gap = h->c[i] - (h->ux[i] * p->x + h->uy[i] * p->y);
    if (gap > 0) {
        p->x += gap * h->ux[i];
        p->y += gap * h->uy[i];
    }
}

/* The smoothed unit vector of segment i (from p_(i-1) to p_i). */
static void smoothed(const half_planes *h, const swim_point *p, int i, double eps, double *gx,
                     double *gy)
{
    swim_point a = i ? p[i - 1] : h->p0;
    double dx = p[i].x - a.x, dy = p[i].y - a.y, q = sqrt(dx * dx + dy * dy + eps * eps);
    *gx = dx / q;
    *gy = dy / q;
}

/* FISTA on the smoothed lengths, p_i projected on H_i. */
static void solve_primal(const half_planes *h, swim_point *p, double eps, int iterations)
{
    int n = h->n;
    swim_point *y = malloc(sizeof *y * n), *prev = malloc(sizeof *prev * n);
    if (!y || !prev) {
        free(y);
        free(prev);
        return;
    }
    memcpy(y, p, sizeof *y * n);
    memcpy(prev, p, sizeof *prev * n);
    double step = eps / 2, t = 1;
    for (int it = 0; it < iterations; it++) {
        for (int i = 0; i < n; i++) {
            double gx, gy, nx = 0, ny = 0;
            smoothed(h, y, i, eps, &gx, &gy);
            if (i + 1 < n)
                smoothed(h, y, i + 1, eps, &nx, &ny);
            swim_point q = {y[i].x - step * (gx - nx), y[i].y - step * (gy - ny)};
            project(h, i, &q);
            prev[i] = p[i];
            p[i] = q;
        }
        double t1 = 0.5 * (1 + sqrt(1 + 4 * t * t)), mom = (t - 1) / t1;
        for (int i = 0; i < n; i++) {
            y[i].x = p[i].x + mom * (p[i].x - prev[i].x);
            y[i].y = p[i].y + mom * (p[i].y - prev[i].y);
        }
        t = t1;
    }
    free(y);
    free(prev);
}

/* The dual value of the multipliers the primal's smoothed directions give. */
static double dual_bound(const half_planes *h, const swim_point *p, double eps)
{
    int n = h->n;
    double lambda[SWIM_ROUTE_MAX], worst = 1, value = 0, Gx = 0, Gy = 0;
    for (int i = 0; i < n; i++) {
        double gx, gy, nx = 0, ny = 0;
        smoothed(h, p, i, eps, &gx, &gy);
        if (i + 1 < n)
            smoothed(h, p, i + 1, eps, &nx, &ny);
        lambda[i] = fmax(0, h->ux[i] * (gx - nx) + h->uy[i] * (gy - ny));
    }
    for (int j = n - 1; j >= 0; j--) {
        Gx += lambda[j] * h->ux[j];
        Gy += lambda[j] * h->uy[j];
        worst = fmax(worst, hypot(Gx, Gy));
    }
    for (int i = 0; i < n; i++)
        value += lambda[i] * (h->c[i] - (h->ux[i] * h->p0.x + h->uy[i] * h->p0.y));
    return fmax(0, value / worst);
}

double swim_route_min_length_iterations(const swim_route *r, int iterations)
{
    half_planes h;
    h.n = r->n;
    h.p0 = r->wp[0];
    swim_point p[SWIM_ROUTE_MAX];
    for (int i = 0; i < r->n; i++) {
        swim_point a = r->wp[i], b = r->wp[i + 1];
        double len = hypot(b.x - a.x, b.y - a.y);
        h.ux[i] = (b.x - a.x) / len;
        h.uy[i] = (b.y - a.y) / len;
        h.c[i] = h.ux[i] * b.x + h.uy[i] * b.y - r->set.acceptance_radius;
        p[i] = (swim_point){b.x - r->set.acceptance_radius * h.ux[i],
                            b.y - r->set.acceptance_radius * h.uy[i]};
    }
    double best = 0;
    for (double eps = 0.1; eps >= 1e-3 * 0.999; eps *= 0.1) {
        solve_primal(&h, p, eps, iterations);
        best = fmax(best, dual_bound(&h, p, eps));
    }
    return best;
}

double swim_route_min_length(const swim_route *r)
{
    return swim_route_min_length_iterations(r, 3000);
}
