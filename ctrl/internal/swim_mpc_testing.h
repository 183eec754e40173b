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

#endif
