/* The host's watch over a board: servo and sensor against what was seen. */
#include "swim_board_watch.h"

#include <math.h>
#include <stdio.h>

#define DEG (M_PI / 180)

void swim_watch_settings_default(swim_watch_settings *s, const swim_map *map, double amplitude)
{
    s->map = map;
    s->amplitude = amplitude;
    s->mismatch_cycles = 3;
    s->sensor_cycles = 5;
    s->rocking_share = 0.4;
    s->sensor_share = 0.25;
    s->min_rocking = 2 * DEG;
}

void swim_watch_init(swim_board_watch *w, const swim_watch_settings *s)
{
    w->set = *s;
    w->servo_run = w->sensor_run = 0;
}

/* The map's rocking of a gait on the watch's terms: half the range of theta
 * over the cycle less its net turn (the map's range holds the turn). */
static double gait_rocking(const swim_map *m, double omega1, double omega2)
{
    double range = 2 * swim_map_eval(m, SWIM_MAP_ROCKING, omega1, omega2, NULL, NULL);
    double turn = swim_map_eval(m, SWIM_MAP_DTHETA, omega1, omega2, NULL, NULL);
    return 0.5 * fmax(0, range - fabs(turn));
}

/* The servo's part: what the robot's rocking or the pulses say against the
 * gait reported; 1 when they do not do it. */
static int servo_wrong(const swim_watch_settings *s, const swim_watch_cycle *c, char *why,
                       size_t size)
{
    double want = s->map ? gait_rocking(s->map, c->omega1, c->omega2) : NAN;
    if (isfinite(c->seen_range) && isfinite(want) && 0.5 * c->seen_range < s->rocking_share * want) {
        snprintf(why, size, "the robot rocks by %.1f deg where the gait the board reports "
                 "(%.2f, %.2f rad/s) rocks it by %.1f deg", 0.5 * c->seen_range / DEG, c->omega1,
                 c->omega2, want / DEG);
        return 1;
    }
    if (isfinite(c->command_range) && c->command_range < s->amplitude) {
        snprintf(why, size, "its pulses command phi over %.1f deg where the gait it reports "
                 "sweeps %.1f deg", c->command_range / DEG, 2 * s->amplitude / DEG);
        return 1;
    }
    return 0;
}

swim_stop_reason swim_watch_cycle_seen(swim_board_watch *w, const swim_watch_cycle *c, char *why,
                                       size_t size)
{
    const swim_watch_settings *s = &w->set;
    if (!c->swimming) {
        w->servo_run = w->sensor_run = 0;
        return SWIM_STOP_COMPLETED;
    }
    char what[300];
    w->servo_run = servo_wrong(s, c, what, sizeof what) ? w->servo_run + 1 : 0;
    if (w->servo_run >= s->mismatch_cycles) {
        snprintf(why, size, "the servo does not do the gait the board reports, %d cycles in a "
                 "row: %s", w->servo_run, what);
        return SWIM_STOP_SERVO_MISMATCH;
    }
    int blind = isfinite(c->seen_range) && c->seen_range > 2 * s->min_rocking &&
                c->board_range < s->sensor_share * c->seen_range;
    w->sensor_run = blind ? w->sensor_run + 1 : 0;
    if (w->sensor_run >= s->sensor_cycles) {
        snprintf(why, size, "the board's heading sensor does not see the robot rock, %d cycles in "
                 "a row: its samples span %.2f deg, the robot's heading %.1f deg",
                 w->sensor_run, c->board_range / DEG, c->seen_range / DEG);
        return SWIM_STOP_SENSOR_FAULT;
    }
    return SWIM_STOP_COMPLETED;
}
