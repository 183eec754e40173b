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
 * reference is e, the leg through the robot along it. */
#ifndef SWIM_TABLE_GEN_H
#define SWIM_TABLE_GEN_H

#include "swim_mpc.h"

#define SWIM_TABLE_MAX 1025

typedef struct {
    int n, m;                                   /* errors, asymmetries */
    double asym_max;                            /* a spans -asym_max .. +asym_max, rad/s */
    double error[SWIM_TABLE_MAX];               /* rad, the first axis */
    double omega1[SWIM_TABLE_MAX], omega2[SWIM_TABLE_MAX];  /* rad/s, index j * n + i */
    long fallbacks;                             /* MPC decisions that fell back */
} swim_table;

/* The asymmetry of node j and the gait of the cycle before that it stands for. */
double swim_table_asym(const swim_table *t, int j);
void swim_table_prev_gait(const swim_turn_table *turns, double lo, double a, double *w1,
                          double *w2);

/* n >= 3, m = 1 or m - 1 a power of two, n * m <= SWIM_TABLE_MAX. */
swim_status swim_table_generate(const swim_map *map, const swim_turn_table *turns,
                                const swim_mpc_settings *mpc, int n, int m, swim_table *out);

#endif
