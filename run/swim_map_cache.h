/* The map a run plans on: a given file, or one identified for the
 * scenario's parameters and cached on disk under a hash of them, so the
 * second run with the same parameters starts at once. The cache folder is
 * $SWIM_CACHE_DIR, else $XDG_CACHE_HOME/swimctl, else ~/.cache/swimctl. */
#ifndef SWIM_MAP_CACHE_H
#define SWIM_MAP_CACHE_H

#include "swim_scenario.h"

/* What obtaining a map has to say on the way (all may be NULL): a note
 * ("identifying the map ...", "cached map unusable ..."), and the progress
 * of an identification. */
typedef struct {
    void (*note)(void *user, const char *text);
    swim_map_progress progress;
    void *user;
} swim_map_cache_hooks;

/* map_path may be NULL (use the cache). SWIM_ERR_INVALID for a given file
 * that is not this scenario's map; the identification's status when it
 * fails, SWIM_ERR_MAX_STEPS (err says so) when points did not converge. */
swim_status swim_map_obtain(const swim_scenario *sc, const char *map_path,
                            const swim_map_cache_hooks *hooks, swim_map *map, swim_error *err);

#endif
