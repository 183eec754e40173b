#include "swim_table_gen.h"

#include <math.h>

double swim_table_asym(const swim_table *t, int j)
{
    return t->m == 1 ? 0.0 : -t->asym_max + 2 * t->asym_max * j / (t->m - 1);
}

void swim_table_prev_gait(const swim_turn_table *turns, double lo, double a, double *w1,
                          double *w2)
{
    double hi = turns->cruise;
    *w1 = a >= 0 ? hi : fmax(lo, hi + a);
    *w2 = a >= 0 ? fmax(lo, hi - a) : hi;
}

/* h0 at the start of a steady cycle of (w1, w2): the fixed point of h_end. */
static double steady_h0(const swim_map *map, double w1, double w2)
{
    double h0 = 0;
    for (int it = 0; it < 50; it++)
        h0 = swim_map_transient(map, SWIM_TR_HEND, w1, w2, h0, NULL, NULL, NULL);
    return h0;
}

swim_status swim_table_generate(const swim_map *map, const swim_turn_table *turns,
                                const swim_mpc_settings *given, int n, int m, swim_table *out)
{
    /* no time budget: the same table on every machine, however loaded */
    swim_mpc_settings settings = *given;
    settings.max_time = 0;
    const swim_mpc_settings *set = &settings;
    if (n < 3 || m < 1 || (m > 1 && ((m - 1) & (m - 2)) != 0) || (long)n * m > SWIM_TABLE_MAX)
        return SWIM_ERR_INVALID;
    double lo = map->grid.omega_min;
    out->n = n;
    out->m = m;
    out->asym_max = 8.0; /* SWIM_FW_OMEGA_SCALE: the q15 range */
    out->fallbacks = 0;
    for (int j = 0; j < m; j++) {
        double p1, p2;
        swim_table_prev_gait(turns, lo, swim_table_asym(out, j), &p1, &p2);
        /* the cycle just swum: steady h0, cycle-mean heading 0 */
        double h0p = steady_h0(map, p1, p2);
        double v[SWIM_TR_NFIELDS];
        swim_map_transient_all(map, p1, p2, h0p, v, NULL, NULL, NULL);
        swim_map_start s = {-v[SWIM_TR_OFFSET] + v[SWIM_TR_DTHETA], v[SWIM_TR_HEND], 0, 0};
        for (int i = 0; i < n; i++) {
            swim_mpc *mpc = swim_mpc_new(map, turns, set);
            if (!mpc)
                return SWIM_ERR_NOMEM;
            double e = -M_PI + 2 * M_PI * i / (n - 1);
            /* at +-pi left and right are a tie: each end takes its
             * neighbour's decision, so interpolation never blends the turns */
            double asked = i == 0 ? -M_PI + 2 * M_PI / (n - 1)
                         : i == n - 1 ? M_PI - 2 * M_PI / (n - 1) : e;
            swim_mpc_set_state(mpc, &s, p1, p2);
            swim_mpc_line leg = {0, 0, -sin(asked), cos(asked)};
            swim_mpc_decision d;
            swim_status st = swim_mpc_decide(mpc, asked, &leg, &d);
            swim_mpc_free(mpc);
            if (st != SWIM_OK)
                return st;
            out->error[i] = e;
            out->omega1[j * n + i] = d.omega1;
            out->omega2[j * n + i] = d.omega2;
            out->fallbacks += d.fallback;
        }
    }
    return SWIM_OK;
}
