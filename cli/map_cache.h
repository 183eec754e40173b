/* The map a run plans on: a given file, or one identified for the
 * scenario's parameters and cached on disk under a hash of them, so the
 * second run with the same parameters starts at once. The cache folder is
 * $SWIM_CACHE_DIR, else $XDG_CACHE_HOME/swimctl, else ~/.cache/swimctl. */
#ifndef SWIM_MAP_CACHE_H
#define SWIM_MAP_CACHE_H

#include "swim_scenario.h"

/* map_path may be NULL (use the cache). Prints what it does on stderr.
 * Returns an exit code (SWIM_EXIT_OK on success). */
int swim_cli_obtain_map(const char *cmd, const swim_scenario *sc, const char *map_path,
                        swim_map *map);

#endif
