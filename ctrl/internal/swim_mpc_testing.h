/* Test hooks of the MPC, not part of its interface: stop NLopt after a
 * number of evaluations so that tests can watch the fallback. */
#ifndef SWIM_MPC_TESTING_H
#define SWIM_MPC_TESTING_H

#include "swim_controller.h"
#include "swim_mpc.h"

/* 0: never (the default). */
void swim_mpc_testing_stop_after(swim_mpc *m, int evaluations);
/* The same for the MPC of a kind = mpc controller (other kinds: no-op). */
void swim_ctrl_mpc_testing_stop_after(swim_controller *c, int evaluations);
/* Predictions with this estimate (as if the estimator had reached it). */
void swim_mpc_testing_set_estimate(swim_mpc *m, const swim_estimate *e);
/* Every NLopt run ends with this result instead of its own (0: its own),
 * the best point evaluated kept: to watch the rescue. */
void swim_mpc_testing_end_with(swim_mpc *m, nlopt_result r);

#endif
