/* The controller table a board runs: the MPC's decisions over (heading
 * error, asymmetry of the last gait), and the same decisions as the board
 * stores them (q15 or float). One quantisation rule serves swim export,
 * campaigns and tests: round to the nearest, but never past the servo's
 * limit (rounding up past it rounds down instead). */
#ifndef SWIM_TABLE_DATA_H
#define SWIM_TABLE_DATA_H

#include <stdint.h>

#include "swim_names.h"

#include "swim_status.h"

#define SWIM_TABLE_MAX 1025

typedef struct {
    int n, m;                                   /* errors, asymmetries */
    double error[SWIM_TABLE_MAX];               /* rad, the first axis */
    double omega1[SWIM_TABLE_MAX], omega2[SWIM_TABLE_MAX];  /* rad/s, index j * n + i */
    long fallbacks;                             /* MPC decisions that fell back */
} swim_table;

/* The table's nodes, one grid for the generator, the files and the
 * firmware's lookup: error i of n spans -pi..pi (rad), asymmetry j of m
 * spans -SWIM_FW_OMEGA_SCALE..+SWIM_FW_OMEGA_SCALE (rad/s; 0 when m = 1). */
double swim_table_node_error(int i, int n);
double swim_table_node_asym(int j, int m);

typedef enum { SWIM_TABLE_Q15 = 0, SWIM_TABLE_FLOAT } swim_table_type;
/* The types by name ("q15", "float"), in the enum's order. */
extern const swim_names swim_table_types;
const char *swim_table_type_name(swim_table_type t);

/* The values as stored: n errors by m asymmetries (over
 * +-SWIM_FW_OMEGA_SCALE), index j * n + i; both forms are filled (for a
 * q15 table the floats are its q15 values, for a float table the q15
 * values are its floats rounded). */
typedef struct {
    swim_table_type type;
    int n, m;
    int16_t q1[SWIM_TABLE_MAX], q2[SWIM_TABLE_MAX];
    float f1[SWIM_TABLE_MAX], f2[SWIM_TABLE_MAX];
} swim_table_values;

/* The values' checksum, over their text as the header prints them (the
 * header's SWIM_TABLE_CHECKSUM, and a table's fingerprint). */
uint64_t swim_table_values_checksum(const swim_table_values *v);

/* q15 of SWIM_FW_OMEGA_SCALE rad/s, rounded (saturating), and back. */
int16_t swim_table_omega_q15(double omega);
double swim_table_omega_of_q15(int16_t q);
/* An angle in q15 of pi, wrapped as the board's int16 angles wrap, and back. */
int16_t swim_table_angle_q15(double angle);
double swim_table_angle_of_q15(int16_t q);
/* The firmware's a_shift for m asymmetries. */
int swim_table_shift(int m);
/* n >= 3, m = 1 or m - 1 a power of two, n * m <= SWIM_TABLE_MAX. */
int swim_table_shape_ok(int n, int m);

/* The stored value of one decision: the nearest q15 or float at or below
 * top (rad/s). */
double swim_table_stored(swim_table_type type, double omega, double top);

/* Quantises every decision by swim_table_stored. SWIM_ERR_INVALID when a
 * stored value is outside [omega_min, top] (*bad_entry, *bad_value say
 * which); out is filled either way. */
swim_status swim_table_quantise(const swim_table *t, swim_table_type type, double omega_min,
                                double top, swim_table_values *out, int *bad_entry,
                                double *bad_value);

#endif
