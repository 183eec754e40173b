/* A live robot's checks before its port opens, and a virtual tank's parts. */
#include "swim_live.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "swim_elf.h"
#include "swim_outfile.h"

/* What the simulation adds, which a drive does nothing with: the keys the
 * scenario gives of it, named once. */
static void warn_simulation_keys(const swim_scenario *sc, const swim_voice *voice)
{
    static const struct {
        const char *section;
        const swim_key_table *keys;
        const char *key;
    } sim[] = {{"disturbance", NULL, NULL}, {"plant", NULL, NULL}, {"faults", NULL, NULL},
               {"tracker", &swim_tank_tracker_keys, NULL}, {"controller", NULL, "link_corruption"},
               {"estimator", NULL, "truth"}, {"estimator", NULL, "told_changes"}};
    char all[1200] = "", some[600];
    for (size_t i = 0; i < sizeof sim / sizeof sim[0]; i++)
        if (swim_scenario_given(sc, sim[i].section, sim[i].keys, sim[i].key, some, sizeof some))
            snprintf(all + strlen(all), sizeof all - strlen(all), "%s[%s] %s", all[0] ? "; " : "",
                     sim[i].section, some);
    if (all[0])
        swim_voice_say(voice, SWIM_SAY_WARNING, "%s: the simulation's (swim run, swim tank); a "
                       "real robot swims without them", all);
}

static int fenced(const swim_tank_settings *k)
{
    return isfinite(k->x_min) && isfinite(k->x_max) && isfinite(k->y_min) && isfinite(k->y_max);
}

/* The course, the fence, the outputs, the program's identity. */
static swim_status check_before(const swim_scenario *sc, const char *dir,
                                const char *const *names, int n, const swim_voice *voice,
                                swim_error *err)
{
    if (sc->waypoints.n < 1 && sc->plan.n < 1) {
        swim_error_text(err, "%s: [waypoints] needs at least one 'wp = x y' line (or give a "
                        "[plan] of steps)", sc->path);
        return SWIM_ERR_INVALID;
    }
    const swim_tank_settings *k = &sc->tank;
    if (!fenced(k)) {
        swim_error_text(err, "%s: [tank] x_min, x_max, y_min and y_max are needed to move the "
                        "robot: the fence it must stay in, m in the tank's frame (--dry-run "
                        "works without one)", sc->path);
        return SWIM_ERR_INVALID;
    }
    if (sc->initial.x < k->x_min || sc->initial.x > k->x_max || sc->initial.y < k->y_min ||
        sc->initial.y > k->y_max)
        swim_voice_say(voice, SWIM_SAY_NOTE, "note: [initial] (%.3f, %.3f) m is outside the "
                       "fence; the drive starts where the tracker has the robot", sc->initial.x,
                       sc->initial.y);
    swim_status st = swim_outfiles_check(dir, names, n, err);
    if (st == SWIM_OK && sc->firmware_path[0])
        st = swim_run_check_program(sc, err);
    return st == SWIM_OK ? SWIM_OK : SWIM_ERR_INVALID;
}

swim_status swim_run_live_preflight(const swim_scenario *sc, int dry_run, const char *dir,
                                    const char *const *names, int n, const swim_voice *voice,
                                    swim_error *err)
{
    swim_live_config c;
    swim_status st = swim_run_live_config(sc, &c, err);
    if (st == SWIM_OK && !dry_run)
        st = check_before(sc, dir, names, n, voice, err);
    if (st == SWIM_OK)
        warn_simulation_keys(sc, voice);
    return st;
}

swim_status swim_run_tank_config(const swim_scenario *sc, swim_tank_config *c, swim_error *err)
{
    swim_tank_config_default(c);
    if (!sc->firmware_path[0]) {
        swim_error_set(err, sc->path, "controller", "firmware", "is not given: the Uno program "
                       "the tank runs (make firmware)");
        return SWIM_ERR_INVALID;
    }
    if (swim_run_check_program(sc, err) != SWIM_OK)
        return SWIM_ERR_INVALID;
    swim_run_board_config(sc, NULL, &c->board);
    c->board.link_corruption = 0; /* the tank's link is the pseudo-terminal itself */
    c->tracker = sc->tank_tracker;
    c->frame_scale = sc->tracker.units == SWIM_UNITS_MM ? 1e-3 : 1;
    c->frame_origin_x = sc->tracker.origin_x;
    c->frame_origin_y = sc->tracker.origin_y;
    c->frame_rotation = sc->tracker.rotation;
    /* the drive's max_time counts from its swim, after the connection */
    c->max_time = sc->run.max_time + 60;
    c->sensor_bias = sc->sensor.heading_bias;
    c->sensor_noise = sc->sensor.heading_noise;
    c->seed = sc->sensor.seed;
    c->start = sc->initial;
    return SWIM_OK;
}
