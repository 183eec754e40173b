/* The controller table for firmware: the MPC's decision (omega1, omega2)
 * over two inputs, the heading error e (n points from -pi to +pi) and the
 * asymmetry a = omega1 - omega2 of the gait of the cycle just swum (m
 * points over +-8 rad/s, the firmware's whole q15 range, with m - 1 a power
 * of two so that the board's lookup needs no division; m = 1: a straight
 * cruise before).
 *
 * The second input is there because the error alone does not say what the
 * MPC knows: the gait just swum goes on turning the heading into the next
 * cycle (its heading change minus its offset, up to 80 deg for the strongest
 * turn), so the same error needs a different gait after a turn than after
 * a straight cycle. Measured in closed loop (README): with the error alone
 * the table's heading error is 2 to 4 times the MPC's; with both, within
 * the 1.25x target.
 *
 * Each entry is the MPC's decision in the situation the table meets: the
 * cycle just swum had cycle-mean heading 0 and the fastest gait of
 * asymmetry a (one lobe at the top speed), from its steady h0; the
 * reference is e, the leg through the robot along it. At +-pi left and
 * right are a tie: each end takes its neighbour's decision, so that
 * interpolation never blends a left turn with a right one. */
#ifndef SWIM_TABLE_GEN_H
#define SWIM_TABLE_GEN_H

#include "swim_mpc.h"
#include "swim_table_data.h"

/* The situation node (i, j) of an n x m table stands for: the start the
 * MPC decides from, the gait just swum, and the heading error it is asked
 * for (the end nodes ask for their neighbours'). */
typedef struct {
    swim_map_start start;
    double prev1, prev2;
    double error;           /* the node's own error */
    double asked;           /* the error the MPC is asked to correct */
} swim_table_situation;

void swim_table_situation_at(const swim_map *map, const swim_turn_table *turns, int n, int m,
                             int i, int j, swim_table_situation *out);

/* n x m must satisfy swim_table_shape_ok. */
swim_status swim_table_generate(const swim_map *map, const swim_turn_table *turns,
                                const swim_mpc_settings *mpc, int n, int m, swim_table *out);

#endif
