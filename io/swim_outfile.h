/* Output files written whole or not at all: data goes to a temporary file
 * beside the target, which is renamed over it only after every write and
 * the close succeeded. A failed run never leaves half a file behind. */
#ifndef SWIM_OUTFILE_H
#define SWIM_OUTFILE_H

#include <stdio.h>
#include "swim_ini.h"

typedef struct {
    FILE *f;
    char path[1024];
    char tmp[1040];
} swim_outfile;

swim_status swim_outfile_open(swim_outfile *of, const char *path, swim_error *err);
/* Closes and renames; on any earlier write error removes the temporary. */
swim_status swim_outfile_commit(swim_outfile *of, swim_error *err);
void swim_outfile_abort(swim_outfile *of);

#endif
