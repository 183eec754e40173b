/* Controller tables as files: a C99 header for the firmware (static const
 * arrays in flash, with every parameter as comments and constants) and the
 * same table as CSV (a checked file, like maps). Both load back on the
 * host for `[controller] kind = table`, refused when made with other robot
 * or servo parameters or edited. */
#ifndef SWIM_TABLE_IO_H
#define SWIM_TABLE_IO_H

#include <stdint.h>

#include "swim_ini.h"
#include "swim_params.h"
#include "swim_table_gen.h"

typedef enum { SWIM_TABLE_Q15 = 0, SWIM_TABLE_FLOAT } swim_table_type;

/* What the file records besides the values. */
typedef struct {
    swim_table_type type;
    const char *scenario, *map_path;
    uint64_t map_checksum;
    const swim_robot *robot;
    double amplitude, max_rate;
    const char *controller;     /* one line describing the MPC settings */
} swim_table_meta;

/* q15 of SWIM_FW_OMEGA_SCALE, rounded, and the inverse. */
int16_t swim_table_omega_q15(double omega);
double swim_table_omega_of_q15(int16_t q);

swim_status swim_table_write_header(const char *path, const swim_table *t,
                                    const swim_table_meta *meta, swim_error *err);
swim_status swim_table_write_csv(const char *path, const swim_table *t,
                                 const swim_table_meta *meta, swim_error *err);

/* A loaded table: values as stored (q15 quantised for q15 tables), n
 * errors by m asymmetries (over +-SWIM_FW_OMEGA_SCALE), index j * n + i. */
int swim_table_shift(int m); /* the firmware's a_shift for m asymmetries */
typedef struct {
    swim_table_type type;
    int n, m;
    int16_t q1[SWIM_TABLE_MAX], q2[SWIM_TABLE_MAX];
    float f1[SWIM_TABLE_MAX], f2[SWIM_TABLE_MAX];
} swim_table_loaded;

/* .h or .csv by the name's ending. */
swim_status swim_table_load(const char *path, const swim_robot *robot, const swim_servo *servo,
                            swim_table_loaded *out, swim_error *err);

#endif
