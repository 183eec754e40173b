/* Evaluating the map: the interpolated fields, the transient table along
 * h0, admissible gaits and the inverse query (the gait for a turn). */
#include "swim_map.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static double clamp(double v, double lo, double hi)
{
    return v < lo ? lo : v > hi ? hi : v;
}

double swim_map_eval(const swim_map *map, swim_map_field f, double omega1,
                     double omega2, double *d1, double *d2)
{
    double lo = map->grid.omega_min, hi = map->grid.omega_max;
    return swim_spline2d_eval(&map->field[f], clamp(omega1, lo, hi),
                              clamp(omega2, lo, hi), d1, d2);
}

double swim_map_straight_speed(const swim_map *map, double omega)
{
    return swim_map_eval(map, SWIM_MAP_DFORWARD, omega, omega, NULL, NULL) /
           swim_map_eval(map, SWIM_MAP_PERIOD, omega, omega, NULL, NULL);
}

int swim_map_admissible(const swim_map *map, double w1, double w2)
{
    double lo = map->grid.omega_min, hi = map->grid.omega_max;
    double top = map->max_rate / fabs(map->amplitude) * (1 + 1e-12);
    return w1 >= lo && w1 <= hi && w2 >= lo && w2 <= hi && w1 <= top && w2 <= top;
}

static double forward_speed(const swim_map *m, double w1, double w2)
{
    return swim_map_eval(m, SWIM_MAP_DFORWARD, w1, w2, NULL, NULL) /
           swim_map_eval(m, SWIM_MAP_PERIOD, w1, w2, NULL, NULL);
}

/* On the line omega1 = w1, the omega2 where dtheta = target, by bisection
 * on a bracket found by scanning (dtheta need not be monotone). */
static int turn_on_line(const swim_map *m, double w1, double lo, double hi,
                        double target, double *w2)
{
    const int scan = 64;
    double a = lo, fa = swim_map_eval(m, SWIM_MAP_DTHETA, w1, lo, NULL, NULL) - target;
    int found = 0;
    double best_speed = -INFINITY;
    for (int k = 1; k <= scan; k++) {
        double b = lo + (hi - lo) * k / scan;
        double fb = swim_map_eval(m, SWIM_MAP_DTHETA, w1, b, NULL, NULL) - target;
        if ((fa <= 0 && fb >= 0) || (fa >= 0 && fb <= 0)) {
            double x0 = a, x1 = b, f0 = fa;
            for (int it = 0; it < 60; it++) {
                double xm = 0.5 * (x0 + x1);
                double fm = swim_map_eval(m, SWIM_MAP_DTHETA, w1, xm, NULL, NULL) - target;
                if ((f0 <= 0) == (fm <= 0)) {
                    x0 = xm;
                    f0 = fm;
                } else {
                    x1 = xm;
                }
            }
            double root = 0.5 * (x0 + x1);
            double sp = forward_speed(m, w1, root);
            if (sp > best_speed) {
                best_speed = sp;
                *w2 = root;
                found = 1;
            }
        }
        a = b;
        fa = fb;
    }
    return found;
}

swim_status swim_map_gait_for_turn(const swim_map *map, double dtheta,
                                   double *omega1, double *omega2,
                                   double *achieved)
{
    double lo = map->grid.omega_min;
    double hi = fmin(map->grid.omega_max, map->max_rate / fabs(map->amplitude));
    if (!(hi > lo) || !isfinite(dtheta))
        return SWIM_ERR_INVALID;
    const int lines = 96;
    double best = -INFINITY, bw1 = lo, bw2 = lo;
    /* the reachable range of turns, for a target beyond it */
    double tmin = INFINITY, tmax = -INFINITY, w_tmin[2] = {lo, lo}, w_tmax[2] = {lo, lo};
    for (int k = 0; k <= lines; k++) {
        double w1 = lo + (hi - lo) * k / lines, w2;
        for (int e = 0; e < 2; e++) {
            double we = e ? hi : lo;
            double t = swim_map_eval(map, SWIM_MAP_DTHETA, w1, we, NULL, NULL);
            if (t < tmin)
                tmin = t, w_tmin[0] = w1, w_tmin[1] = we;
            if (t > tmax)
                tmax = t, w_tmax[0] = w1, w_tmax[1] = we;
        }
        if (turn_on_line(map, w1, lo, hi, dtheta, &w2)) {
            double sp = forward_speed(map, w1, w2);
            if (sp > best)
                best = sp, bw1 = w1, bw2 = w2;
        }
    }
    if (best == -INFINITY) { /* out of reach: the strongest turn that way */
        const double *w = dtheta < tmin ? w_tmin : w_tmax;
        bw1 = w[0];
        bw2 = w[1];
    } else {
        /* refine along omega1 by golden section on the speed */
        double a = fmax(lo, bw1 - (hi - lo) / lines), b = fmin(hi, bw1 + (hi - lo) / lines);
        const double g = 0.6180339887498949;
        for (int it = 0; it < 40; it++) {
            double c = b - g * (b - a), d = a + g * (b - a), w2c, w2d;
            double sc = turn_on_line(map, c, lo, hi, dtheta, &w2c) ? forward_speed(map, c, w2c) : -INFINITY;
            double sd = turn_on_line(map, d, lo, hi, dtheta, &w2d) ? forward_speed(map, d, w2d) : -INFINITY;
            if (sc > best)
                best = sc, bw1 = c, bw2 = w2c;
            if (sd > best)
                best = sd, bw1 = d, bw2 = w2d;
            if (sc >= sd)
                b = d;
            else
                a = c;
        }
    }
    *omega1 = bw1;
    *omega2 = bw2;
    *achieved = swim_map_eval(map, SWIM_MAP_DTHETA, bw1, bw2, NULL, NULL);
    return SWIM_OK;
}

/* Catmull-Rom weights of the four nodes k-1..k+2 around u in [k, k+1]
 * (u in node units), and of their derivative in u. */
static void hermite_weights(double t, double w[4], double dw[4])
{
    double t2 = t * t, t3 = t2 * t;
    w[0] = 0.5 * (-t3 + 2 * t2 - t);
    w[1] = 0.5 * (3 * t3 - 5 * t2 + 2);
    w[2] = 0.5 * (-3 * t3 + 4 * t2 + t);
    w[3] = 0.5 * (t3 - t2);
    dw[0] = 0.5 * (-3 * t2 + 4 * t - 1);
    dw[1] = 0.5 * (9 * t2 - 10 * t);
    dw[2] = 0.5 * (-9 * t2 + 8 * t + 1);
    dw[3] = 0.5 * (3 * t2 - 2 * t);
}

/* Where h0 falls among the table's nodes: the four nodes used (clamped at
 * the ends, where a missing node is mirrored linearly) and the weights. */
typedef struct {
    int node[4];
    double w[4], dw[4];     /* dw already per unit of h0 */
} h0_weights;

static void h0_locate(const swim_map *map, double h0, h0_weights *hw)
{
    int m = map->grid.h0_points;
    double step = (map->h0_max - map->h0_min) / (m - 1), t;
    int k;
    swim_grid_cell((h0 - map->h0_min) / step, m, &k, &t);
    hermite_weights(t, hw->w, hw->dw);
    for (int q = 0; q < 4; q++) {
        int node = k - 1 + q;
        hw->node[q] = node < 0 ? 0 : node > m - 1 ? m - 1 : node;
        hw->dw[q] /= step;
    }
    /* p[-1] = 2 p0 - p1 and p[m] = 2 p[m-1] - p[m-2], folded into the weights */
    if (k == 0) {
        hw->w[1] += 2 * hw->w[0], hw->w[2] -= hw->w[0], hw->w[0] = 0;
        hw->dw[1] += 2 * hw->dw[0], hw->dw[2] -= hw->dw[0], hw->dw[0] = 0;
    }
    if (k == m - 2) {
        hw->w[2] += 2 * hw->w[3], hw->w[1] -= hw->w[3], hw->w[3] = 0;
        hw->dw[2] += 2 * hw->dw[3], hw->dw[1] -= hw->dw[3], hw->dw[3] = 0;
    }
}

void swim_map_transient_all(const swim_map *map, double omega1, double omega2,
                            double h0, double v[SWIM_TR_NFIELDS],
                            double d1[SWIM_TR_NFIELDS], double d2[SWIM_TR_NFIELDS],
                            double dh[SWIM_TR_NFIELDS])
{
    double lo = map->grid.omega_min, hi = map->grid.omega_max;
    swim_spline2d_at at;
    swim_spline2d_locate(&map->tr[0][0], fmin(hi, fmax(lo, omega1)),
                         fmin(hi, fmax(lo, omega2)), &at);
    h0_weights hw;
    h0_locate(map, h0, &hw);
    for (int f = 0; f < SWIM_TR_NFIELDS; f++) {
        double val = 0, g1 = 0, g2 = 0, gh = 0;
        for (int q = 0; q < 4; q++) {
            if (hw.w[q] == 0 && hw.dw[q] == 0)
                continue;
            double p1, p2;
            double p = swim_spline2d_apply(&map->tr[f][hw.node[q]], &at, &p1, &p2);
            val += hw.w[q] * p;
            g1 += hw.w[q] * p1;
            g2 += hw.w[q] * p2;
            gh += hw.dw[q] * p;
        }
        v[f] = val;
        if (d1)
            d1[f] = g1;
        if (d2)
            d2[f] = g2;
        if (dh)
            dh[f] = gh;
    }
}

double swim_map_transient(const swim_map *map, swim_transient_field f,
                          double omega1, double omega2, double h0,
                          double *d1, double *d2, double *dh)
{
    double v[SWIM_TR_NFIELDS], g1[SWIM_TR_NFIELDS], g2[SWIM_TR_NFIELDS],
        gh[SWIM_TR_NFIELDS];
    swim_map_transient_all(map, omega1, omega2, h0, v, g1, g2, gh);
    if (d1)
        *d1 = g1[f];
    if (d2)
        *d2 = g2[f];
    if (dh)
        *dh = gh[f];
    return v[f];
}

