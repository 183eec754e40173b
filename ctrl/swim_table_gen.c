/* The MPC's decisions tabulated over the table's nodes, for the firmware. */
#include "swim_table_gen.h"

#include <math.h>

/* The gait of asymmetry a with one lobe at the cruise gait's omega. */
static void prev_gait(const swim_turn_table *turns, double lo, double a, double *w1,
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

void swim_table_situation_at(const swim_map *map, const swim_turn_table *turns, int n, int m,
                             int i, int j, swim_table_situation *out)
{
    double a = swim_table_node_asym(j, m);
    prev_gait(turns, map->grid.omega_min, a, &out->prev1, &out->prev2);
    /* the cycle just swum: steady h0, cycle-mean heading 0 */
    double h0p = steady_h0(map, out->prev1, out->prev2);
    double v[SWIM_TR_NFIELDS];
    swim_map_transient_all(map, out->prev1, out->prev2, h0p, v, NULL, NULL, NULL);
    out->start = (swim_map_start){-v[SWIM_TR_OFFSET] + v[SWIM_TR_DTHETA], v[SWIM_TR_HEND], 0, 0};
    out->error = swim_table_node_error(i, n);
    out->asked = i == 0       ? -M_PI + 2 * M_PI / (n - 1)
                 : i == n - 1 ? M_PI - 2 * M_PI / (n - 1)
                              : out->error;
}

swim_status swim_table_generate(const swim_map *map, const swim_turn_table *turns,
                                const swim_mpc_settings *given, int n, int m, swim_table *out)
{
    if (!swim_table_shape_ok(n, m))
        return SWIM_ERR_INVALID;
    /* no time budget: the same table on every machine, however loaded */
    swim_mpc_settings settings = *given;
    settings.max_time = 0;
    swim_mpc *mpc;
    char why[300];
    swim_status st = swim_mpc_new(map, turns, &settings, NULL, &mpc, why, sizeof why);
    if (st != SWIM_OK)
        return st;
    out->n = n;
    out->m = m;
    out->fallbacks = 0;
    for (int j = 0; j < m && st == SWIM_OK; j++)
        for (int i = 0; i < n && st == SWIM_OK; i++) {
            swim_table_situation s;
            swim_table_situation_at(map, turns, n, m, i, j, &s);
            swim_mpc_set_state(mpc, &s.start, s.prev1, s.prev2);
            swim_goal goal = swim_goal_plain(s.asked, swim_line_along(0, 0, s.asked));
            swim_mpc_decision d;
            st = swim_mpc_decide(mpc, &goal, &d);
            out->error[i] = s.error;
            out->omega1[j * n + i] = d.omega1;
            out->omega2[j * n + i] = d.omega2;
            out->fallbacks += d.fallback;
        }
    swim_mpc_free(mpc);
    return st;
}
