/* Campaign files (a shard or a merged campaign): the campaign's identity
 * in the header, one row per variant and kind, and a checksum line. The
 * identity carries the whole configuration (a fingerprint of the scenario
 * file's text, every -s override, the map and the program's version), so
 * that shards of different campaigns cannot be merged. */
#ifndef SWIM_CAMPAIGN_FILE_H
#define SWIM_CAMPAIGN_FILE_H

#include <stdio.h>

#include "swim_campaign.h"
#include "swim_ini.h"

#define SWIM_CAMPAIGN_MAX_VARIANTS 1000000L

typedef struct {
    char scenario[1024];    /* the path as given (it may hold blanks) */
    char config[17];        /* fnv1a64, hex, of all that makes the variants what they are */
    char version[64];
    long variants;
    long seed;
    long shard_k, shard_m;  /* 0, 0: a merged file */
} swim_campaign_id;

/* A shard "K/M" (1 <= K <= M <= 100000): 1 and *k, *m, or 0. */
int swim_campaign_shard_parse(const char *text, long *k, long *m);

/* The identity's fingerprint: the scenario's text (standard input counts
 * as unknown text), the overrides in order, the map's checksum and the
 * version. */
swim_status swim_campaign_config(const char *scenario, const char *const *overrides,
                                 int n_overrides, unsigned long long map_checksum,
                                 char config[17], swim_error *err);

/* The whole file, with its checksum line. */
void swim_campaign_file_write(FILE *f, const swim_campaign_id *id, const swim_campaign_row *rows,
                              long n);

/* Reads a file: its identity and its rows, appended to *rows (grown with
 * realloc; *count and *cap updated). Every row is checked (a row a
 * campaign writes, of a variant below the count, of this shard). */
swim_status swim_campaign_file_read(const char *path, swim_campaign_id *id,
                                    swim_campaign_row **rows, long *count, long *cap,
                                    swim_error *err);
/* The same from text in memory (fuzzing); name is used in messages. */
swim_status swim_campaign_file_parse(const char *name, const char *text, size_t size,
                                     swim_campaign_id *id, swim_campaign_row **rows, long *count,
                                     long *cap, swim_error *err);

#endif
