/* The robot and servo keys in a file's header (maps, tables, fits): their
 * canonical text (every output's header begins with it, and a board
 * program's identity hashes it), and the check of a header against a
 * scenario's robot and servo. */
#ifndef SWIM_PARAMS_FILE_H
#define SWIM_PARAMS_FILE_H

#include <stdio.h>

#include "swim_checked.h"
#include "swim_params.h"

/* "# robot.<key> = v" for every robot key (user units, %.17g) and the
 * servo's amplitude and rate limit. */
void swim_params_write(FILE *f, const swim_robot *robot, double amplitude,
                       double max_rate);
/* Compares those lines with the caller's robot and servo (either NULL to
 * skip), each to 1e-12; the error names the line and both values. what:
 * "map", "table". */
swim_status swim_params_check(const char *name, const char *what, const swim_header_kv *kv,
                              int n, const swim_robot *robot, const swim_servo *servo,
                              swim_error *err);

#endif
