/* The map a run plans on: given, or identified once and cached under a hash. */
#include "swim_map_cache.h"

#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>

#include "swim_map_io.h"
#include "swim_outfile.h"

static int cache_dir(char *out, size_t size)
{
    const char *d = getenv("SWIM_CACHE_DIR");
    if (d && *d)
        return snprintf(out, size, "%s", d) < (int)size ? 0 : -1;
    d = getenv("XDG_CACHE_HOME");
    if (d && *d)
        return snprintf(out, size, "%s/swimctl", d) < (int)size ? 0 : -1;
    d = getenv("HOME");
    if (d && *d)
        return snprintf(out, size, "%s/.cache/swimctl", d) < (int)size ? 0 : -1;
    return snprintf(out, size, ".swimctl-cache") < (int)size ? 0 : -1;
}

static void note(const swim_map_cache_hooks *h, const char *fmt, const char *a, const char *b)
{
    char text[2400];
    if (!h || !h->note)
        return;
    snprintf(text, sizeof text, fmt, a, b);
    h->note(h->user, text);
}

swim_status swim_map_obtain(const swim_scenario *sc, const char *map_path,
                            const swim_map_cache_hooks *hooks, swim_map *map, swim_error *err)
{
    const swim_robot *robot = swim_scenario_map_robot(sc);
    if (map_path) {
        swim_status st = swim_map_load(map_path, robot, &sc->servo, map, err);
        return st == SWIM_OK || st == SWIM_ERR_NOMEM ? st : SWIM_ERR_INVALID;
    }
    char dir[800], path[1024];
    if (cache_dir(dir, sizeof dir) != 0) {
        swim_error_set(err, sc->path, NULL, NULL, "the map cache's folder path is too long");
        return SWIM_ERR_IO;
    }
    uint64_t key = swim_map_params_hash(robot, sc->servo.amplitude, sc->servo.max_rate,
                                        &sc->map_grid, &sc->steady);
    snprintf(path, sizeof path, "%s/map-%016" PRIx64 ".csv", dir, key);
    /* an entry is used only if it is a regular file of exactly these
     * parameters; one that is something else is left alone, and not
     * written to (a FIFO would block) */
    struct stat st_;
    int exists = lstat(path, &st_) == 0, keep_out = exists && !S_ISREG(st_.st_mode);
    if (exists) {
        if (swim_map_load_exact(path, robot, &sc->servo, &sc->map_grid, &sc->steady, map,
                                err) == SWIM_OK)
            return SWIM_OK;
        note(hooks, "cached map unusable (%s); identifying again", err->msg, "");
    }
    note(hooks, "identifying the map for these parameters (cached as %s)%s", path, "");
    swim_status st = swim_map_build(map, robot, sc->servo.amplitude, sc->servo.max_rate,
                                    &sc->map_grid, &sc->steady, hooks ? hooks->progress : NULL,
                                    hooks ? hooks->user : NULL);
    if (st != SWIM_OK) {
        swim_error_set(err, sc->path, NULL, NULL, "identifying the map failed: %s",
                       swim_status_string(st));
        return st;
    }
    int total = map->n * map->n, conv = swim_map_converged_count(map);
    if (conv < total) {
        swim_map_free(map);
        swim_error_set(err, sc->path, NULL, NULL,
                       "%d map points did not converge within %d cycles ([map] max_cycles)",
                       total - conv, sc->steady.max_cycles);
        return SWIM_ERR_MAX_STEPS; /* a run that failed, not bad input */
    }
    if (keep_out || swim_make_dirs(dir) != 0 || swim_map_write(path, map, err) != SWIM_OK)
        note(hooks, "could not cache the map in %s (going on without)%s", dir, "");
    return SWIM_OK;
}
