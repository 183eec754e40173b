#include "swim_mpc.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

struct swim_mpc {
    const swim_map *map;
    const swim_turn_table *table;
    swim_mpc_settings set;
    nlopt_opt opt;
    int n;                          /* 2 * horizon */
    double lo, hi;                  /* bounds of every omega */
    swim_map_start start;           /* estimate at the next cycle start */
    double prev1, prev2;            /* the gait last applied */
    int have_prev;
    double warm[2 * SWIM_MPC_MAX_HORIZON];
    int have_warm;
    double effort_cruise, period_cruise;
    long fallbacks;
    /* the problem being solved */
    double ref;
    swim_mpc_line leg;
    int evals;
};

void swim_mpc_settings_default(swim_mpc_settings *s)
{
    s->horizon = 6;
    s->w_heading = 1.0;
    s->w_cross = 20.0;
    s->w_cruise = 0.02;
    s->w_change = 0.0;
    s->w_effort = 0.0;
    s->w_time = 0.2;
    s->algorithm = NLOPT_LD_LBFGS; /* fastest of those measured, README */
    s->max_evals = 300;
    s->max_time = 0.05;
    s->xtol_rel = 1e-4;
    s->force_stop_after = 0;
}

static double objective(unsigned n, const double *u, double *grad, void *data);

swim_mpc *swim_mpc_new(const swim_map *map, const swim_turn_table *table,
                       const swim_mpc_settings *s)
{
    if (s->horizon < 1 || s->horizon > SWIM_MPC_MAX_HORIZON)
        return NULL;
    swim_mpc *m = calloc(1, sizeof *m);
    if (!m)
        return NULL;
    m->map = map;
    m->table = table;
    m->set = *s;
    m->n = 2 * s->horizon;
    m->lo = map->grid.omega_min;
    m->hi = fmin(map->grid.omega_max, map->max_rate / fabs(map->amplitude));
    m->opt = nlopt_create(s->algorithm, (unsigned)m->n);
    if (!m->opt) {
        free(m);
        return NULL;
    }
    nlopt_set_lower_bounds1(m->opt, m->lo);
    nlopt_set_upper_bounds1(m->opt, m->hi);
    nlopt_set_min_objective(m->opt, objective, m);
    nlopt_set_maxeval(m->opt, s->max_evals);
    if (s->max_time > 0)
        nlopt_set_maxtime(m->opt, s->max_time);
    nlopt_set_xtol_rel(m->opt, s->xtol_rel);
    nlopt_set_ftol_rel(m->opt, 1e-9);
    nlopt_set_initial_step1(m->opt, 0.25 * (m->hi - m->lo));
    m->effort_cruise = swim_gait_cycle_effort(map->amplitude, table->cruise, table->cruise);
    m->period_cruise = swim_gait_period(table->cruise, table->cruise);
    swim_mpc_reset(m, 0, 0, 0);
    return m;
}

void swim_mpc_free(swim_mpc *m)
{
    if (!m)
        return;
    nlopt_destroy(m->opt);
    free(m);
}

void swim_mpc_reset(swim_mpc *m, double x, double y, double heading)
{
    swim_map_start_rest(x, y, heading, &m->start);
    m->have_prev = 0;
    m->have_warm = 0;
}

void swim_mpc_observe(swim_mpc *m, double heading_mean, double x, double y)
{
    if (!m->have_prev)
        return;
    swim_map_correct(m->map, m->start.h0, m->prev1, m->prev2, heading_mean, x, y,
                     &m->start);
}

void swim_mpc_set_state(swim_mpc *m, const swim_map_start *start, double prev1, double prev2)
{
    m->start = *start;
    m->prev1 = prev1;
    m->prev2 = prev2;
    m->have_prev = 1;
    m->have_warm = 0;
}

long swim_mpc_fallbacks(const swim_mpc *m)
{
    return m->fallbacks;
}

/* The cost along the horizon, with its gradient by forward-mode
 * differentiation: d[.][v] is the derivative of a state with respect to
 * variable v; only variables of cycles up to k affect cycle k. */
double swim_mpc_cost(swim_mpc *m, double ref, const swim_mpc_line *leg,
                     const double *u, double *grad)
{
    const swim_mpc_settings *s = &m->set;
    int n = m->n, N = s->horizon;
    double th = m->start.theta_start, h0 = m->start.h0, x = m->start.x, y = m->start.y;
    double dth[2 * SWIM_MPC_MAX_HORIZON] = {0}, dh0[2 * SWIM_MPC_MAX_HORIZON] = {0},
           dx[2 * SWIM_MPC_MAX_HORIZON] = {0}, dy[2 * SWIM_MPC_MAX_HORIZON] = {0};
    double cruise = m->table->cruise, c2 = cruise * cruise;
    double p1 = m->have_prev ? m->prev1 : cruise, p2 = m->have_prev ? m->prev2 : cruise;
    double J = 0;
    /* d effort / d omega: the same for both omegas and every cycle */
    double de = swim_gait_cycle_effort(m->map->amplitude, 1, 0) / m->effort_cruise;
    if (grad)
        memset(grad, 0, sizeof(double) * n);
    for (int k = 0; k < N; k++) {
        double w1 = u[2 * k], w2 = u[2 * k + 1];
        double v[SWIM_TR_NFIELDS], g1[SWIM_TR_NFIELDS], g2[SWIM_TR_NFIELDS],
            gh[SWIM_TR_NFIELDS];
        swim_map_transient_all(m->map, w1, w2, h0, v, g1, g2, gh);
        double hm = th + v[SWIM_TR_OFFSET];
        double f = v[SWIM_TR_DFORWARD], l = v[SWIM_TR_DLATERAL];
        double sn = sin(hm), cs = cos(hm);
        double x1 = x - sn * f + cs * l, y1 = y + cs * f + sn * l;
        double e = remainder(hm - ref, 2 * M_PI);
        double c = -(x1 - leg->ax) * leg->uy + (y1 - leg->ay) * leg->ux;
        double a1 = w1 - cruise, a2 = w2 - cruise;
        double b1 = w1 - p1, b2 = w2 - p2;
        double eff = swim_gait_cycle_effort(m->map->amplitude, w1, w2) / m->effort_cruise;
        double per = swim_gait_period(w1, w2) / m->period_cruise;
        J += s->w_heading * e * e + s->w_cross * c * c +
             s->w_cruise * (a1 * a1 + a2 * a2) / c2 + s->w_change * (b1 * b1 + b2 * b2) / c2 +
             s->w_effort * eff + s->w_time * per;
        if (grad) {
            int last = 2 * k + 1;
            for (int q = 0; q <= last; q++) {
                double own1 = q == 2 * k, own2 = q == 2 * k + 1;
                double dvar[SWIM_TR_NFIELDS];
                for (int fi = 0; fi < SWIM_TR_NFIELDS; fi++)
                    dvar[fi] = gh[fi] * dh0[q] + own1 * g1[fi] + own2 * g2[fi];
                double dhm = dth[q] + dvar[SWIM_TR_OFFSET];
                double df = dvar[SWIM_TR_DFORWARD], dl = dvar[SWIM_TR_DLATERAL];
                double dx1 = dx[q] + (-cs * f - sn * l) * dhm - sn * df + cs * dl;
                double dy1 = dy[q] + (-sn * f + cs * l) * dhm + cs * df + sn * dl;
                double dc = -dx1 * leg->uy + dy1 * leg->ux;
                grad[q] += 2 * s->w_heading * e * dhm + 2 * s->w_cross * c * dc;
                /* the state at the next cycle start */
                dth[q] += dvar[SWIM_TR_DTHETA];
                dh0[q] = dvar[SWIM_TR_HEND];
                dx[q] = dx1;
                dy[q] = dy1;
            }
            double dp1 = -M_PI / (w1 * w1) / m->period_cruise;
            double dp2 = -M_PI / (w2 * w2) / m->period_cruise;
            grad[2 * k] += 2 * s->w_cruise * a1 / c2 + 2 * s->w_change * b1 / c2 +
                           s->w_effort * de + s->w_time * dp1;
            grad[2 * k + 1] += 2 * s->w_cruise * a2 / c2 + 2 * s->w_change * b2 / c2 +
                               s->w_effort * de + s->w_time * dp2;
            if (k > 0) { /* the change term also pulls on the cycle before */
                grad[2 * k - 2] -= 2 * s->w_change * b1 / c2;
                grad[2 * k - 1] -= 2 * s->w_change * b2 / c2;
            }
        }
        th += v[SWIM_TR_DTHETA];
        h0 = v[SWIM_TR_HEND];
        x = x1;
        y = y1;
        p1 = w1;
        p2 = w2;
    }
    return J;
}

static double objective(unsigned n, const double *u, double *grad, void *data)
{
    (void)n;
    swim_mpc *m = data;
    m->evals++;
    if (m->set.force_stop_after > 0 && m->evals >= m->set.force_stop_after)
        nlopt_force_stop(m->opt);
    return swim_mpc_cost(m, m->ref, &m->leg, u, grad);
}

/* Constant sequences worth starting from besides the warm start: cruise
 * and the strongest turn each way (the heading error wraps, so a local
 * method needs to start on the right side). */
static void best_start(swim_mpc *m, double *u)
{
    int n = m->n;
    double cand[4][2] = {
        {m->table->cruise, m->table->cruise},
        {m->hi, m->lo},
        {m->lo, m->hi},
        {0, 0},
    };
    double best = INFINITY, trial[2 * SWIM_MPC_MAX_HORIZON];
    for (int c = 0; c < 4; c++) {
        if (c == 3 && !m->have_warm)
            continue;
        for (int q = 0; q < n; q++)
            trial[q] = c == 3 ? m->warm[q] : cand[c][q & 1];
        double J = swim_mpc_cost(m, m->ref, &m->leg, trial, NULL);
        if (J < best) {
            best = J;
            memcpy(u, trial, sizeof(double) * n);
        }
    }
}

swim_status swim_mpc_decide(swim_mpc *m, double ref, const swim_mpc_line *leg,
                            swim_mpc_decision *out)
{
    int n = m->n;
    double u[2 * SWIM_MPC_MAX_HORIZON];
    m->ref = ref;
    m->leg = *leg;
    m->evals = 0;
    best_start(m, u);
    double J = NAN;
    nlopt_result r = nlopt_optimize(m->opt, u, &J);
    int ok = r > 0 && isfinite(J);
    for (int q = 0; ok && q < n; q++)
        ok = isfinite(u[q]) && u[q] >= m->lo - 1e-9 && u[q] <= m->hi + 1e-9;
    out->evals = m->evals;
    out->result = r;
    if (ok) {
        out->omega1 = fmin(m->hi, fmax(m->lo, u[0]));
        out->omega2 = fmin(m->hi, fmax(m->lo, u[1]));
        out->fallback = 0;
        out->cost = J;
        /* warm start: the solution shifted by one cycle */
        for (int q = 0; q < n - 2; q++)
            m->warm[q] = u[q + 2];
        m->warm[n - 2] = u[n - 2];
        m->warm[n - 1] = u[n - 1];
        m->have_warm = 1;
    } else {
        /* baseline: turn by the error in one cycle through the map's inverse,
         * the error taken from the cycle-mean heading a straight cycle would
         * have from here */
        double c = m->table->cruise;
        double hm_next = m->start.theta_start +
                         swim_map_transient(m->map, SWIM_TR_OFFSET, c, c, m->start.h0, NULL,
                                            NULL, NULL);
        double e = remainder(ref - hm_next, 2 * M_PI);
        swim_turn_table_gait(m->table, e, &out->omega1, &out->omega2);
        out->fallback = 1;
        out->cost = NAN;
        m->have_warm = 0;
        m->fallbacks++;
    }
    m->prev1 = out->omega1;
    m->prev2 = out->omega2;
    m->have_prev = 1;
    return SWIM_OK;
}
