/* The MPC's state, shared by its files (swim_mpc.c: settings, NLopt and the
 * decision; swim_mpc_cost.c: the cost and its gradient). */
#ifndef SWIM_MPC_PRIVATE_H
#define SWIM_MPC_PRIVATE_H

#include "swim_mpc.h"

#define SWIM_MPC_N (2 * SWIM_MPC_MAX_HORIZON)

/* What one decision pursues: the current leg (0) and the legs ahead, each
 * with its reference heading (crab included) and line, and the leg each
 * cycle of the horizon is scheduled to swim. */
typedef struct {
    double ref[1 + SWIM_GOAL_AHEAD];
    swim_line line[1 + SWIM_GOAL_AHEAD];
    int leg_of[SWIM_MPC_MAX_HORIZON];
    /* where the horizon starts: the next cycle's start, or the start after
     * a pending cycle (a gait already committed to) predicted on the map */
    double th, h0, x, y;
    double p1, p2;          /* the gait before the horizon */
    /* the straight gait the cost leaves and its period: the cruise gait's,
     * or the slower one of the goal's speed */
    double cruise, period;
    double w_time;          /* the time term's weight: none when a speed is asked */
} swim_mpc_problem;

struct swim_mpc {
    const swim_map *map;
    const swim_turn_table *table;
    swim_mpc_settings set;
    nlopt_opt opt;
    int n;                          /* 2 * horizon */
    double lo, hi;                  /* bounds of every omega */
    swim_belief belief;            /* the start of the next cycle, the estimates */
    int estimating;
    int have_prev;                  /* a gait was swum (or set) before the next cycle */
    double prev1, prev2;
    double warm[SWIM_MPC_N];
    int have_warm;
    double effort_cruise, period_cruise;
    long fallbacks;
    long results[SWIM_MPC_RESULT_SLOTS];
    /* the problem being solved */
    swim_mpc_problem prob;
    int evals;
    double best_cost, best_u[SWIM_MPC_N];
    int stop_after;                 /* test hook: force a stop after this many evaluations */
    nlopt_result end_with;          /* test hook: the result every run ends with (0: its own) */
};

/* The straight gait (omega, omega) that swims at speed m/s through still
 * water on the map (the slowest there is, or the cruise gait, beyond its
 * range). */
double swim_mpc_straight_gait(const swim_mpc *m, double speed);
/* Sets up the problem of a goal: references with the crab, lines, preview;
 * the horizon after the pending gait (pending NULL: none). */
void swim_mpc_problem_of(const swim_mpc *m, const swim_goal *goal, const double *pending,
                         swim_mpc_problem *p);
double swim_mpc_problem_cost(const swim_mpc *m, const swim_mpc_problem *p, const double *u,
                             double *grad);

#endif
