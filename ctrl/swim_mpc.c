/* Model-predictive heading control on the cycle-averaged map, with NLopt. */
#include "swim_mpc.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "swim_mpc_private.h"
#include "swim_mpc_testing.h"

void swim_mpc_settings_default(swim_mpc_settings *s)
{
    s->horizon = 6;
    s->w_heading = 1.0;
    s->w_cross = 20.0;
    s->w_cruise = 0.02;
    s->w_change = 0.0;
    s->w_effort = 0.0;
    s->w_time = 0.2;
    s->cross_saturation = 0.3; /* the default LOS lookahead */
    s->preview = 1;
    s->starts = 3;
    s->preview_max_turn = 135 * M_PI / 180;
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
    SWIM_KEY_I("horizon", MPC(horizon), 1, SWIM_MPC_MAX_HORIZON, "cycles", "cycles predicted"),
    SWIM_KEY_R("weight_heading", MPC(w_heading), 1.0, 0, 1e6, 0, "1/rad^2", "weight of the heading error"),
    SWIM_KEY_R("weight_cross", MPC(w_cross), 1.0, 0, 1e6, 0, "1/m^2", "weight of the cross-track error"),
    SWIM_KEY_R("weight_cruise", MPC(w_cruise), 1.0, 0, 1e6, 0, "s^2/rad^2", "weight of leaving the cruise gait"),
    SWIM_KEY_R("weight_change", MPC(w_change), 1.0, 0, 1e6, 0, "s^2/rad^2", "weight of gait changes"),
    SWIM_KEY_R("weight_effort", MPC(w_effort), 1.0, 0, 1e6, 0, "1", "weight of the servo effort"),
    SWIM_KEY_R("weight_time", MPC(w_time), 1.0, 0, 1e6, 0, "1/s", "weight of the cycle's period"),
    SWIM_KEY_R("cross_saturation", MPC(cross_saturation), 1.0, 0, 1e4, 0,
               "m", "cross-track error the cost saturates at (0: plain c^2)"),
    SWIM_KEY_B("preview", MPC(preview), "pursue the legs ahead when the horizon reaches them"),
    SWIM_KEY_R("preview_max_turn_deg", MPC(preview_max_turn), M_PI / 180, 0, 180, 0,
               "deg", "the preview stops at a sharper turn between legs"),
    SWIM_KEY_I("starts", MPC(starts), 1, SWIM_MPC_MAX_STARTS, "count", "starting sequences NLopt runs from"),
    SWIM_KEY_I("max_evals", MPC(max_evals), 1, 1000000, "count", "NLopt evaluations per cycle"),
    SWIM_KEY_R("max_time_ms", MPC(max_time), 1e-3, 0, 60000, 0,
               "ms", "NLopt's time per cycle (0: no limit)"),
    SWIM_KEY_R("xtol_rel", MPC(xtol_rel), 1.0, 0, 0.5, 1, "1",
               "NLopt stops when a step changes the gaits by less than this share"),
};
const swim_key_table swim_mpc_keys = SWIM_KEY_TABLE(mpc_keys);

swim_status swim_mpc_settings_validate(const swim_mpc_settings *s, const char **bad_key,
                                       char *why, size_t size)
{
    return swim_keys_validate(&swim_mpc_keys, s, bad_key, why, size);
}

SWIM_SECTION_VALIDATE(mpc, swim_mpc_settings_validate)
const swim_section_part swim_mpc_part = {"controller", &swim_mpc_keys, NULL, 0, NULL, mpc_ok};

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
                         const swim_mpc_settings *s, const swim_estimator_settings *est,
                         swim_mpc **out, char *why, size_t size)
{
    const char *bad;
    char what[200];
    *out = NULL;
    if (swim_mpc_settings_validate(s, &bad, what, sizeof what) != SWIM_OK) {
        snprintf(why, size, "[controller] %s: %s", bad, what);
        return SWIM_ERR_INVALID;
    }
    if (est && swim_estimator_settings_validate(est, &bad, what, sizeof what) != SWIM_OK) {
        snprintf(why, size, "[estimator] %s: %s", bad, what);
        return SWIM_ERR_INVALID;
    }
    swim_mpc *m = calloc(1, sizeof *m);
    if (!m) {
        snprintf(why, size, "out of memory");
        return SWIM_ERR_NOMEM;
    }
    m->map = map;
    m->table = table;
    m->set = *s;
    m->n = 2 * s->horizon;
    m->lo = map->grid.omega_min;
    m->hi = fmin(map->grid.omega_max, map->max_rate / fabs(map->amplitude));
    m->opt = nlopt_create(s->algorithm, (unsigned)m->n);
    if (!m->opt) {
        free(m);
        snprintf(why, size, "out of memory");
        return SWIM_ERR_NOMEM;
    }
    if (configure(m) != SWIM_OK) {
        swim_mpc_free(m);
        snprintf(why, size, "NLopt refused the MPC's settings ([controller] algorithm %s)",
                 nlopt_algorithm_to_string(s->algorithm));
        return SWIM_ERR_INVALID;
    }
    swim_estimator_settings none;
    swim_estimator_settings_default(&none);
    none.enabled = 0;
    m->estimating = est && est->enabled;
    swim_belief_init(&m->belief, map, m->estimating ? est : &none);
    m->effort_cruise = swim_gait_cycle_effort(map->amplitude, table->cruise, table->cruise);
    m->period_cruise = swim_gait_period(table->cruise, table->cruise);
    swim_mpc_reset(m, 0, 0, 0);
    *out = m;
    return SWIM_OK;
}

const swim_mpc_settings *swim_mpc_settings_of(const swim_mpc *m)
{
    return &m->set;
}

void swim_mpc_testing_stop_after(swim_mpc *m, int evaluations)
{
    m->stop_after = evaluations;
}

void swim_mpc_testing_set_estimate(swim_mpc *m, const swim_estimate *e)
{
    m->belief.est = *e;
}

void swim_mpc_testing_end_with(swim_mpc *m, nlopt_result r)
{
    m->end_with = r;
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
    swim_belief_reset(&m->belief, x, y, heading);
    m->have_prev = 0;
    m->have_warm = 0;
}

void swim_mpc_observe(swim_mpc *m, double heading_mean, double x, double y)
{
    swim_mpc_observe_aged(m, heading_mean, x, y, 0);
}

void swim_mpc_observe_aged(swim_mpc *m, double heading_mean, double x, double y, double age)
{
    if (m->have_prev)
        swim_belief_observe_aged(&m->belief, heading_mean, x, y, age);
}

void swim_mpc_tracker_noise(swim_mpc *m, double sigma)
{
    swim_estimator_tracker_noise(&m->belief.filter, sigma);
}

void swim_mpc_know(swim_mpc *m, double current_x, double current_y, double heading_bias)
{
    swim_belief_know(&m->belief, current_x, current_y, heading_bias);
}

int swim_mpc_share_current(swim_mpc *m, double current_x, double current_y, double sigma)
{
    if (!(m->belief.filter.set.enabled &&
          swim_estimator_share_current(&m->belief.filter, current_x, current_y, sigma)))
        return 0;
    swim_estimator_get(&m->belief.filter, &m->belief.est);
    return 1;
}

void swim_mpc_tell_current(swim_mpc *m, double current_x, double current_y)
{
    swim_belief_tell_current(&m->belief, current_x, current_y);
}

void swim_mpc_set_state(swim_mpc *m, const swim_map_start *start, double prev1, double prev2)
{
    m->belief.start = *start;
    m->prev1 = prev1;
    m->prev2 = prev2;
    m->have_prev = 1;
    m->have_warm = 0;
}

long swim_mpc_fallbacks(const swim_mpc *m)
{
    return m->fallbacks;
}

void swim_mpc_results(const swim_mpc *m, long results[SWIM_MPC_RESULT_SLOTS])
{
    memcpy(results, m->results, sizeof m->results);
}

const swim_estimate *swim_mpc_estimate(const swim_mpc *m)
{
    return &m->belief.est;
}

int swim_mpc_estimating(const swim_mpc *m)
{
    return m->estimating;
}

/* NLopt's objective; it also keeps the best point evaluated, which is
 * used when NLopt ends in failure. */
static double objective(unsigned n, const double *u, double *grad, void *data)
{
    swim_mpc *m = data;
    m->evals++;
    if (m->stop_after > 0 && m->evals >= m->stop_after)
        nlopt_force_stop(m->opt);
    double J = swim_mpc_problem_cost(m, &m->prob, u, grad);
    if (isfinite(J) && J < m->best_cost) {
        m->best_cost = J;
        memcpy(m->best_u, u, sizeof(double) * n);
    }
    return J;
}

/* The candidate starting sequence c of family f: 0 the warm start, 1
 * cruise, 2 and 3 the strongest turn right and left for c + 1 cycles then
 * cruise (c < horizon). The heading error wraps, so a local method must
 * start on the right side of the turn; and a turn held over the whole
 * horizon overshoots into a stationary point at the bounds, which a large
 * error would otherwise settle in. Returns 0 when there is no such
 * candidate. */
static int candidate(const swim_mpc *m, int f, int c, double *u)
{
    int n = m->n, N = m->set.horizon;
    if (f == 0) {
        memcpy(u, m->warm, sizeof(double) * n);
        return m->have_warm && c == 0;
    }
    if ((f == 1 && c > 0) || c >= N)
        return 0;
    double cruise = m->prob.cruise;
    for (int q = 0; q < n; q++) {
        int k = q / 2, first = (q & 1) == 0;
        u[q] = f == 1 || k > c ? cruise : (first != (f == 3) ? m->hi : m->lo);
    }
    return 1;
}

/* The best candidate of each family, then the best `want` of those by
 * cost, best first (one a family: two starts of the same turn would find
 * the same minimum); returns how many. */
static int best_starts(swim_mpc *m, double u[][SWIM_MPC_N], int want)
{
    int n = m->n, have = 0;
    double best[4] = {INFINITY, INFINITY, INFINITY, INFINITY}, trial[SWIM_MPC_N];
    double seq[4][SWIM_MPC_N];
    for (int f = 0; f < 4; f++)
        for (int c = 0; candidate(m, f, c, trial); c++) {
            double J = swim_mpc_problem_cost(m, &m->prob, trial, NULL);
            if (J < best[f]) {
                best[f] = J;
                memcpy(seq[f], trial, sizeof(double) * n);
            }
        }
    for (int slot = 0; slot < want; slot++) {
        int pick = -1;
        for (int f = 0; f < 4; f++)
            if (isfinite(best[f]) && (pick < 0 || best[f] < best[pick]))
                pick = f;
        if (pick < 0)
            break;
        memcpy(u[slot], seq[pick], sizeof(double) * n);
        best[pick] = INFINITY;
        have++;
    }
    return have;
}

static int admissible(const swim_mpc *m, const double *u, double J)
{
    int ok = isfinite(J);
    for (int q = 0; ok && q < m->n; q++)
        ok = isfinite(u[q]) && u[q] >= m->lo - 1e-9 && u[q] <= m->hi + 1e-9;
    return ok;
}

/* The baseline: turn by the error in one cycle through the map's inverse,
 * the error taken from the cycle-mean heading a straight cycle would have
 * from here. */
static void baseline(swim_mpc *m, swim_mpc_decision *out)
{
    const swim_estimate *e = &m->belief.est;
    double c = m->table->cruise;
    double hm_next = m->prob.th - e->heading_bias +
                     e->turn_scale * swim_map_transient(m->map, SWIM_TR_OFFSET, c, c, m->prob.h0,
                                                        NULL, NULL, NULL);
    double err = swim_wrap_angle(m->prob.ref[0] - hm_next);
    swim_turn_table_gait(m->table, err, &out->omega1, &out->omega2);
    out->fallback = 1;
    out->cost = NAN;
    m->have_warm = 0;
    m->fallbacks++;
}

/* NLopt from each start; the best result (and NLopt's ending for it). */
static nlopt_result solve(swim_mpc *m, double starts[][SWIM_MPC_N], int count, double *u,
                          double *J)
{
    nlopt_result best_r = NLOPT_FAILURE;
    *J = INFINITY;
    for (int i = 0; i < count; i++) {
        double x[SWIM_MPC_N], f = NAN;
        memcpy(x, starts[i], sizeof x);
        nlopt_result r = nlopt_optimize(m->opt, x, &f);
        if (m->end_with != 0)
            r = m->end_with;
        m->results[(r < -5 ? -5 : r > 6 ? 6 : r) + SWIM_MPC_RESULT_BASE]++;
        if (r == NLOPT_FORCED_STOP)
            return r; /* the caller's stop: no second start */
        if (r > 0 && admissible(m, x, f) && f < *J) {
            *J = f;
            memcpy(u, x, sizeof x);
            best_r = r;
        } else if (!(*J < INFINITY)) {
            best_r = r;
        }
    }
    return best_r;
}

/* The decision of the horizon that begins after the pending gait (NULL:
 * at the next cycle). */
static void decide(swim_mpc *m, const swim_goal *goal, const double *pending,
                   swim_mpc_decision *out)
{
    int n = m->n;
    double u[SWIM_MPC_N], starts[SWIM_MPC_MAX_STARTS][SWIM_MPC_N];
    swim_mpc_problem_of(m, goal, pending, &m->prob);
    m->evals = 0;
    m->best_cost = INFINITY;
    int count = best_starts(m, starts, m->set.starts);
    double J;
    nlopt_result r = solve(m, starts, count, u, &J);
    out->evals = m->evals;
    out->result = r;
    out->rescued = 0;
    int ok = r > 0;
    /* a failure with a best point in hand: that point (not after a forced
     * stop, which is the caller's, nor on bad arguments or memory) */
    if (!ok && (r == NLOPT_FAILURE || r == NLOPT_ROUNDOFF_LIMITED) &&
        admissible(m, m->best_u, m->best_cost)) {
        memcpy(u, m->best_u, sizeof(double) * n);
        J = m->best_cost;
        ok = 1;
        out->rescued = 1;
    }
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
        baseline(m, out);
    }
    m->prev1 = out->omega1;
    m->prev2 = out->omega2;
    m->have_prev = 1;
}

swim_status swim_mpc_decide(swim_mpc *m, const swim_goal *goal, swim_mpc_decision *out)
{
    decide(m, goal, NULL, out);
    swim_belief_swim(&m->belief, out->omega1, out->omega2);
    return SWIM_OK;
}

swim_status swim_mpc_decide_after(swim_mpc *m, const swim_goal *goal, double pending1,
                                  double pending2, swim_mpc_decision *out)
{
    const double pending[2] = {pending1, pending2};
    decide(m, goal, pending, out);
    /* the cycle observed next is the pending one */
    swim_belief_swim(&m->belief, pending1, pending2);
    return SWIM_OK;
}
