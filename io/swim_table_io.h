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
#include <stdio.h>

#include "swim_table_data.h"

/* What the file records besides the values. */
typedef struct {
    const char *scenario, *map_path;
    uint64_t map_checksum;
    const swim_robot *robot;
    double amplitude, max_rate;
    const char *controller;     /* one line describing the MPC settings */
} swim_table_meta;

/* The values as swim_table_quantise made them (v->type says q15 or float).
 * The header also carries the program's identity (swim_identity.h). */
void swim_table_write_header(FILE *f, const swim_table_values *v, const swim_table_meta *meta);
swim_status swim_table_write_csv(FILE *f, const swim_table_values *v,
                                 const swim_table_meta *meta);

/* .h or .csv by the name's ending. */
/* The same from text in memory (NUL-terminated at size; tests, fuzzing):
 * name's ending (.h or not) says which kind of file it is. */
swim_status swim_table_parse(const char *name, const char *text, size_t size,
                             const swim_robot *robot, const swim_servo *servo,
                             swim_table_values *out, swim_error *err);
swim_status swim_table_load(const char *path, const swim_robot *robot, const swim_servo *servo,
                            swim_table_values *out, swim_error *err);

#endif
