/* Model-predictive heading control on the cycle-averaged map, with NLopt. */
#include "swim_mpc.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "swim_mpc_testing.h"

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
    swim_line leg;
    int evals;
    int stop_after;                 /* test hook: force a stop after this many evaluations */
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
}

/* NLopt's name of an algorithm; those that need a subsidiary optimizer
 * (AUGLAG, MLSL) are refused: swim does not set one up, and NLopt 2.7
 * crashes without one. */
static int algorithm_parse(const char *name, void *field, char *why, size_t size)
{
    char copy[64];
    snprintf(copy, sizeof copy, "%s", name);
    nlopt_algorithm a = nlopt_algorithm_from_string(copy);
    if ((int)a < 0 || strcmp(nlopt_algorithm_to_string(a), copy) != 0) {
        snprintf(why, size, "'%s' is not an NLopt algorithm (for example LD_SLSQP, LN_BOBYQA, "
                 "LN_COBYLA)", name);
        return 0;
    }
    if (strstr(copy, "AUGLAG") || strstr(copy, "MLSL")) {
        snprintf(why, size, "'%s' needs a subsidiary optimizer; use a local one such as "
                 "LD_LBFGS, LD_SLSQP, LD_MMA, LN_BOBYQA or LN_COBYLA", name);
        return 0;
    }
    *(nlopt_algorithm *)field = a;
    return 1;
}

static const char *algorithm_name(const void *field)
{
    nlopt_algorithm a = *(const nlopt_algorithm *)field;
    if ((int)a < 0 || a >= NLOPT_NUM_ALGORITHMS)
        return NULL;
    const char *name = nlopt_algorithm_to_string(a);
    return strstr(name, "AUGLAG") || strstr(name, "MLSL") ? NULL : name;
}

#define MPC(f) offsetof(swim_mpc_settings, f)
static const swim_key mpc_keys[] = {
    SWIM_KEY_C("algorithm", MPC(algorithm), algorithm_parse, algorithm_name,
               "an NLopt algorithm", "the NLopt algorithm"),
    SWIM_KEY_I("horizon", MPC(horizon), 1, SWIM_MPC_MAX_HORIZON, "cycles predicted"),
    SWIM_KEY_R("weight_heading", MPC(w_heading), 1.0, 0, 1e6, 0, "weight of the heading error"),
    SWIM_KEY_R("weight_cross", MPC(w_cross), 1.0, 0, 1e6, 0, "weight of the cross-track error"),
    SWIM_KEY_R("weight_cruise", MPC(w_cruise), 1.0, 0, 1e6, 0, "weight of leaving the cruise gait"),
    SWIM_KEY_R("weight_change", MPC(w_change), 1.0, 0, 1e6, 0, "weight of gait changes"),
    SWIM_KEY_R("weight_effort", MPC(w_effort), 1.0, 0, 1e6, 0, "weight of the servo effort"),
    SWIM_KEY_R("weight_time", MPC(w_time), 1.0, 0, 1e6, 0, "weight of the cycle's period"),
    SWIM_KEY_I("max_evals", MPC(max_evals), 1, 1000000, "NLopt evaluations per cycle"),
    SWIM_KEY_R("max_time_ms", MPC(max_time), 1e-3, 0, 60000, 0,
               "NLopt's time per cycle, ms (0: no limit)"),
};
const swim_key_table swim_mpc_keys = SWIM_KEY_TABLE(mpc_keys);

swim_status swim_mpc_settings_validate(const swim_mpc_settings *s, const char **bad_key,
                                       char *why, size_t size)
{
    swim_status st = swim_keys_validate(&swim_mpc_keys, s, bad_key, why, size);
    if (st == SWIM_OK && !(s->xtol_rel > 0 && s->xtol_rel < 1)) {
        *bad_key = "algorithm";
        snprintf(why, size, "xtol_rel %g must be in (0, 1)", s->xtol_rel);
        st = SWIM_ERR_INVALID;
    }
    return st;
}

static double objective(unsigned n, const double *u, double *grad, void *data);

/* Sets NLopt up for the problem; SWIM_ERR_INVALID when it refuses a setting. */
static swim_status configure(swim_mpc *m)
{
    const swim_mpc_settings *s = &m->set;
    nlopt_opt o = m->opt;
    int ok = nlopt_set_lower_bounds1(o, m->lo) > 0 && nlopt_set_upper_bounds1(o, m->hi) > 0 &&
             nlopt_set_min_objective(o, objective, m) > 0 &&
             nlopt_set_maxeval(o, s->max_evals) > 0 &&
             (s->max_time <= 0 || nlopt_set_maxtime(o, s->max_time) > 0) &&
             nlopt_set_xtol_rel(o, s->xtol_rel) > 0 && nlopt_set_ftol_rel(o, 1e-9) > 0 &&
             nlopt_set_initial_step1(o, 0.25 * (m->hi - m->lo)) > 0;
    return ok ? SWIM_OK : SWIM_ERR_INVALID;
}

swim_status swim_mpc_new(const swim_map *map, const swim_turn_table *table,
                         const swim_mpc_settings *s, swim_mpc **out)
{
    const char *bad;
    char why[200];
    *out = NULL;
    if (swim_mpc_settings_validate(s, &bad, why, sizeof why) != SWIM_OK)
        return SWIM_ERR_INVALID;
    swim_mpc *m = calloc(1, sizeof *m);
    if (!m)
        return SWIM_ERR_NOMEM;
    m->map = map;
    m->table = table;
    m->set = *s;
    m->n = 2 * s->horizon;
    m->lo = map->grid.omega_min;
    m->hi = fmin(map->grid.omega_max, map->max_rate / fabs(map->amplitude));
    m->opt = nlopt_create(s->algorithm, (unsigned)m->n);
    if (!m->opt) {
        free(m);
        return SWIM_ERR_NOMEM;
    }
    if (configure(m) != SWIM_OK) {
        swim_mpc_free(m);
        return SWIM_ERR_INVALID;
    }
    m->effort_cruise = swim_gait_cycle_effort(map->amplitude, table->cruise, table->cruise);
    m->period_cruise = swim_gait_period(table->cruise, table->cruise);
    swim_mpc_reset(m, 0, 0, 0);
    *out = m;
    return SWIM_OK;
}

void swim_mpc_testing_stop_after(swim_mpc *m, int evaluations)
{
    m->stop_after = evaluations;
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
double swim_mpc_cost(swim_mpc *m, double ref, const swim_line *leg,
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
        double e = swim_wrap_angle(hm - ref);
        double c = swim_cross_track(leg, x1, y1);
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
    if (m->stop_after > 0 && m->evals >= m->stop_after)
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

swim_status swim_mpc_decide(swim_mpc *m, double ref, const swim_line *leg,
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
        double e = swim_wrap_angle(ref - hm_next);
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
