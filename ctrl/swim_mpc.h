/* Model-predictive heading control on the cycle-averaged map.
 *
 * Every cycle it chooses (omega1, omega2) for the next `horizon` cycles by
 * minimising, with NLopt,
 *
 *   sum_k  w_heading e_k^2 + w_cross c_k^2
 *        + w_cruise  |u_k - u_cruise|^2 / cruise^2
 *        + w_change  |u_k - u_{k-1}|^2 / cruise^2
 *        + w_effort  effort(u_k) / effort(u_cruise)
 *        + w_time    period(u_k) / period(u_cruise)
 *
 * where e_k = wrap(predicted cycle-mean heading - reference), c_k the
 * predicted cross-track error to the current leg at the end of cycle k,
 * and u_cruise the fastest straight gait (so that with nothing to correct
 * it swims straight and fast). The time term matters because the cost is
 * counted per cycle: without it a slow cycle (a long period) looks as
 * cheap as a quick one. Predictions use the map with its transient
 * table (swim_map_step); the start is corrected every cycle from the
 * measured cycle-mean heading and position (swim_map_correct). Bounds: the
 * map's grid and the servo rate limit. The gradient (for LD_ algorithms)
 * is exact for the interpolant, by forward-mode differentiation through
 * the horizon. When NLopt fails or returns a non-finite point, the cycle
 * falls back to the map-inverse baseline and the fallback is counted. */
#ifndef SWIM_MPC_H
#define SWIM_MPC_H

#include <nlopt.h>

#include "swim_geom.h"
#include "swim_keys.h"
#include "swim_turn_table.h"

#define SWIM_MPC_MAX_HORIZON 20

typedef struct {
    int horizon;
    double w_heading, w_cross, w_cruise, w_change, w_effort, w_time;
    nlopt_algorithm algorithm;
    int max_evals;
    double max_time;        /* s per solve */
    double xtol_rel;
} swim_mpc_settings;

void swim_mpc_settings_default(swim_mpc_settings *s);

/* The MPC's keys of [controller]: algorithm, horizon, the weights,
 * max_evals, max_time_ms. */
extern const swim_key_table swim_mpc_keys;
swim_status swim_mpc_settings_validate(const swim_mpc_settings *s, const char **bad_key,
                                       char *why, size_t why_size);

typedef struct {
    double omega1, omega2;
    int evals;
    nlopt_result result;
    int fallback;           /* 1 when this decision came from the baseline */
    double cost;
} swim_mpc_decision;

typedef struct swim_mpc swim_mpc;

/* SWIM_ERR_INVALID for settings that swim_mpc_settings_validate refuses or
 * NLopt does not take, SWIM_ERR_NOMEM when out of memory. */
swim_status swim_mpc_new(const swim_map *map, const swim_turn_table *table,
                         const swim_mpc_settings *s, swim_mpc **out);
void swim_mpc_free(swim_mpc *m);

/* At rest at the start pose. */
void swim_mpc_reset(swim_mpc *m, double x, double y, double heading);
/* What was measured of the cycle just swum (with the gait last decided). */
void swim_mpc_observe(swim_mpc *m, double heading_mean, double x, double y);
/* Puts the MPC at a given cycle start, the gait before it being
 * (prev1, prev2): for tabulating its decisions. */
void swim_mpc_set_state(swim_mpc *m, const swim_map_start *start, double prev1, double prev2);
/* Decides the next cycle's gait. */
swim_status swim_mpc_decide(swim_mpc *m, double heading_ref, const swim_line *leg,
                            swim_mpc_decision *out);

/* The cost of a gait sequence u (2 * horizon values) from the current
 * start, and its gradient (may be NULL): for tests and benchmarks. */
double swim_mpc_cost(swim_mpc *m, double heading_ref, const swim_line *leg,
                     const double *u, double *grad);
long swim_mpc_fallbacks(const swim_mpc *m);

#endif
