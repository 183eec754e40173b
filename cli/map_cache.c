/* The map a run plans on: given, or identified once and cached under a hash. */
#include "map_cache.h"

#include <errno.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli_common.h"
#include "swim_map_io.h"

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

int swim_cli_obtain_map(const char *cmd, const swim_scenario *sc, const char *map_path,
                        swim_map *map)
{
    swim_error err;
    if (map_path) {
        if (swim_map_load(map_path, &sc->robot, &sc->servo, map, &err) != SWIM_OK)
            return swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s", err.msg);
        return SWIM_EXIT_OK;
    }
    char dir[800], path[1024];
    if (cache_dir(dir, sizeof dir) != 0)
        return swim_cli_error(cmd, SWIM_EXIT_RUN, "cache folder path too long");
    uint64_t key = swim_map_params_hash(&sc->robot, sc->servo.amplitude, sc->servo.max_rate,
                                        &sc->map_grid, &sc->steady);
    snprintf(path, sizeof path, "%s/map-%016" PRIx64 ".csv", dir, key);
    /* an entry is used only if it is a regular file of exactly these
     * parameters; one that is something else is left alone, and not
     * written to (a FIFO would block) */
    struct stat st_;
    int exists = lstat(path, &st_) == 0, keep_out = exists && !S_ISREG(st_.st_mode);
    if (exists) {
        if (swim_map_load_exact(path, &sc->robot, &sc->servo, &sc->map_grid, &sc->steady, map,
                                &err) == SWIM_OK)
            return SWIM_EXIT_OK;
        fprintf(stderr, "swim %s: cached map unusable (%s); identifying again\n", cmd, err.msg);
    }
    fprintf(stderr, "swim %s: identifying the map for these parameters (cached as %s)\n",
            cmd, path);
    swim_status st = swim_map_build(map, &sc->robot, sc->servo.amplitude, sc->servo.max_rate,
                                    &sc->map_grid, &sc->steady,
                                    isatty(2) ? swim_cli_progress : NULL, NULL);
    if (st != SWIM_OK)
        return swim_cli_run_failed(cmd, st, 0);
    int total = map->n * map->n, conv = swim_map_converged_count(map);
    if (conv < total) {
        swim_map_free(map);
        return swim_cli_error(cmd, SWIM_EXIT_RUN,
                              "%d map points did not converge within %d cycles ([map] max_cycles)",
                              total - conv, sc->steady.max_cycles);
    }
    if (keep_out || swim_cli_make_dirs(dir) != 0 || swim_map_write(path, map, &err) != SWIM_OK)
        fprintf(stderr, "swim %s: could not cache the map in %s (going on without)\n", cmd, dir);
    return SWIM_EXIT_OK;
}
