/* A JSON document (cJSON) to a file, for the commands' summaries. */
#ifndef SWIM_JSON_H
#define SWIM_JSON_H

#include <cjson/cJSON.h>
#include <stdio.h>

#include "swim_ini.h"

/* Prints o to f with a final newline and deletes o; SWIM_ERR_NOMEM (err
 * naming path) when cJSON could not print it. */
swim_status swim_json_emit(FILE *f, cJSON *o, const char *path, swim_error *err);

#endif
