/* Model-predictive heading control on the cycle-averaged map.
 *
 * Every cycle it chooses (omega1, omega2) for the next `horizon` cycles by
 * minimising, with NLopt,
 *
 *   sum_k  w_heading e_k^2 + w_cross rho(c_k)
 *        + w_cruise  |u_k - u_cruise|^2 / cruise^2
 *        + w_change  |u_k - u_{k-1}|^2 / cruise^2
 *        + w_effort  effort(u_k) / effort(u_cruise)
 *        + w_time    period(u_k) / period(u_cruise)
 *
 * where e_k = wrap(predicted true cycle-mean heading - reference - crab)
 * and c_k the predicted cross-track error at the end of cycle k, both for
 * the leg cycle k is scheduled to swim (leg preview: the route's switches
 * scheduled from the distance left at the estimated speed over ground, so
 * that the MPC turns in time; swim_mpc_cost.c). rho(c) =
 * c^2 d^2 / (c^2 + d^2) with d = cross_saturation: c^2 near the leg, never
 * more than d^2, so that no cross-track error can swamp the heading term
 * (d = 0: plain c^2). The time term matters because the cost is counted
 * per cycle: without it a slow cycle (a long period) looks as cheap as a
 * quick one.
 *
 * Predictions use the map with its transient table and the tracker's
 * estimates (swim_estimator.h): turn scale and offset on the heading,
 * speed scale, heading bias and the current (c T per cycle) on the
 * position. The crab is the heading offset that holds the reference
 * course against the estimated current across it. NLopt runs from the
 * best `starts` of the candidate sequences (cruise, the hardest turn
 * either way for 1..N cycles then cruise, the last solution shifted), and
 * the best result is kept: at a
 * corner the cost has several minima, and one start lets the decision
 * depend on the warm start's history. Bounds: the map's grid
 * and the servo rate limit. The gradient (for LD_ algorithms) is exact for
 * the interpolant, by forward-mode differentiation through the horizon.
 * When NLopt ends in FAILURE or ROUNDOFF_LIMITED (or a budget stop), the
 * best point it evaluated is used; only without one (or when it was
 * forced to stop) does the cycle fall back to the map-inverse baseline. */
#ifndef SWIM_MPC_H
#define SWIM_MPC_H

#include <nlopt.h>

#include "swim_estimator.h"
#include "swim_geom.h"
#include "swim_goal.h"
#include "swim_keys.h"
#include "swim_section.h"
#include "swim_turn_table.h"

#define SWIM_MPC_MAX_HORIZON 20
#define SWIM_MPC_MAX_STARTS 4
/* NLopt's results run from -5 to 6: slot r + SWIM_MPC_RESULT_BASE */
#define SWIM_MPC_RESULT_BASE 5
#define SWIM_MPC_RESULT_SLOTS 12

typedef struct {
    int horizon;
    double w_heading, w_cross, w_cruise, w_change, w_effort, w_time;
    double cross_saturation;    /* m; 0: plain c^2 */
    int preview;                /* pursue the legs ahead when the horizon reaches them */
    double preview_max_turn;    /* rad: the preview stops at a sharper turn between legs */
    int starts;                 /* NLopt runs from the best this many starting sequences */
    nlopt_algorithm algorithm;
    int max_evals;
    double max_time;            /* s per solve */
    double xtol_rel;
} swim_mpc_settings;

void swim_mpc_settings_default(swim_mpc_settings *s);

/* The MPC's keys of [controller] (swim help keys controller lists them). */
extern const swim_key_table swim_mpc_keys;
/* Its section part (a kind's settings part). */
extern const swim_section_part swim_mpc_part;
swim_status swim_mpc_settings_validate(const swim_mpc_settings *s, const char **bad_key,
                                       char *why, size_t why_size);

typedef struct {
    double omega1, omega2;
    int evals;
    nlopt_result result;
    int fallback;           /* 1 when this decision came from the baseline */
    int rescued;            /* 1 when NLopt failed and its best point was used */
    double cost;
} swim_mpc_decision;

typedef struct swim_mpc swim_mpc;

/* SWIM_ERR_INVALID for settings that the _validate functions refuse or
 * NLopt does not take, SWIM_ERR_NOMEM when out of memory; why says which
 * (the key and what is wrong with it). est may be NULL (no estimation). */
swim_status swim_mpc_new(const swim_map *map, const swim_turn_table *table,
                         const swim_mpc_settings *s, const swim_estimator_settings *est,
                         swim_mpc **out, char *why, size_t why_size);
/* The settings it runs with. */
const swim_mpc_settings *swim_mpc_settings_of(const swim_mpc *m);
void swim_mpc_free(swim_mpc *m);

/* At rest at the start pose. */
void swim_mpc_reset(swim_mpc *m, double x, double y, double heading);
/* What was measured of the cycle just swum (with the gait last decided). */
void swim_mpc_observe(swim_mpc *m, double heading_mean, double x, double y);
/* The same with x, y age s old at the cycle's end (a tracker's latency):
 * the next start is brought forward over that part of the cycle. */
void swim_mpc_observe_aged(swim_mpc *m, double heading_mean, double x, double y, double age);
/* Another's measure of the current here (a fleet's field, m/s, and its
 * standard deviation per axis): taken when the estimator's own is over
 * twice as uncertain; 1 when taken. */
int swim_mpc_share_current(swim_mpc *m, double current_x, double current_y, double sigma);
/* [estimator] told_changes: the plant's current at the cycle's end. */
void swim_mpc_tell_current(swim_mpc *m, double current_x, double current_y);
/* The oracle: the next observe takes the plant's truth as its estimate. */
void swim_mpc_know(swim_mpc *m, double current_x, double current_y, double heading_bias);
/* The tracker's noise on a position (m) as measured with the robot at
 * rest: the estimator's floor on a displacement's noise from the first
 * cycle on (swim_estimator_tracker_noise). */
void swim_mpc_tracker_noise(swim_mpc *m, double sigma);
/* Puts the MPC at a given cycle start, the gait before it being
 * (prev1, prev2): for tabulating its decisions. */
void swim_mpc_set_state(swim_mpc *m, const swim_map_start *start, double prev1, double prev2);
/* Decides the next cycle's gait. */
swim_status swim_mpc_decide(swim_mpc *m, const swim_goal *goal, swim_mpc_decision *out);
/* Decides the gait of the cycle after the next, the next being committed
 * to (pending1, pending2): a robot whose next cycle has begun by the time
 * the last one's measurement arrives. The horizon starts after the
 * pending cycle, predicted on the map with the estimates; the next
 * observation is of the pending cycle. */
swim_status swim_mpc_decide_after(swim_mpc *m, const swim_goal *goal, double pending1,
                                  double pending2, swim_mpc_decision *out);

/* The cost of a gait sequence u (2 * horizon values) from the current
 * start, and its gradient (may be NULL): for tests and benchmarks. */
double swim_mpc_cost(swim_mpc *m, const swim_goal *goal, const double *u, double *grad);
long swim_mpc_fallbacks(const swim_mpc *m);
/* How often NLopt ended each way: results[r + SWIM_MPC_RESULT_BASE]. */
void swim_mpc_results(const swim_mpc *m, long results[SWIM_MPC_RESULT_SLOTS]);
/* The estimate the predictions use (neutral when estimation is off). */
const swim_estimate *swim_mpc_estimate(const swim_mpc *m);
int swim_mpc_estimating(const swim_mpc *m);

#endif
