/* The simulated sensors around a simulated plant. */
#include "swim_plant_sensed.h"

#include <math.h>
#include <stdlib.h>

#include "swim_geom.h"
#include "swim_rng.h"

#define DEG (M_PI / 180)

void swim_sensor_settings_default(swim_sensor_settings *s)
{
    *s = (swim_sensor_settings){0};
}

#define S(f) offsetof(swim_sensor_settings, f)
static const swim_key keys[] = {
    SWIM_KEY_R("heading_noise_deg", S(heading_noise), DEG, 0, 90, 0,
               "deg", "Gaussian noise on the measured heading"),
    SWIM_KEY_R("heading_bias_deg", S(heading_bias), DEG, -90, 90, 0,
               "deg", "bias of the measured heading"),
    SWIM_KEY_L("seed", S(seed), 0, 2147483647L, "1", "seed of the noise"),
    SWIM_KEY_R("position_noise", S(position_noise), 1.0, 0, 1, 0,
               "m", "the tracker's Gaussian noise on each position axis"),
    SWIM_KEY_R("position_latency", S(position_latency), 1.0, 0, 1, 0,
               "s", "how old the tracker's pose is when the controller gets it"),
    SWIM_KEY_R("position_drop", S(position_drop), 1.0, 0, 0.9, 0,
               "share", "the share of the cycles whose pose the tracker loses"),
};
const swim_key_table swim_sensor_keys = SWIM_KEY_TABLE(keys);

SWIM_SECTION_DEFAULTS(sensor, swim_sensor_settings_default)
/* the key table's ranges are its checks */
const swim_section_part swim_sensor_part = {"disturbance", &swim_sensor_keys, NULL, 0,
                                            sensor_defaults, NULL};

typedef struct {
    swim_plant *inner;
    swim_sensor_settings set;
    swim_rng heading_rng, tracker_rng;
    double x_end, y_end, t_end;     /* the true end of the last cycle */
    int cycles;
} sensed;

/* The poses a live drive gathers while the robot waits at rest (a second,
 * at 30 Hz), drawn from a generator of their own so that the run's draws
 * are as they were: the tracker's noise as the drive measures it. */
#define REST_POSES 30

static double noise_at_rest(const sensed *s)
{
    if (!(s->set.position_noise > 0))
        return NAN;
    swim_rng rng;
    swim_rng_seed(&rng, (uint64_t)s->set.seed ^ 0x3c6ef372fe94f82bULL);
    double x[REST_POSES], y[REST_POSES];
    for (int k = 0; k < REST_POSES; k++) {
        x[k] = s->set.position_noise * swim_rng_gaussian(&rng);
        y[k] = s->set.position_noise * swim_rng_gaussian(&rng);
    }
    return swim_rest_scatter(x, y, REST_POSES);
}

static swim_status sensed_start(void *state, swim_pose start)
{
    sensed *s = state;
    swim_rng_seed(&s->heading_rng, (uint64_t)s->set.seed);
    swim_rng_seed(&s->tracker_rng, (uint64_t)s->set.seed ^ 0xbb67ae8584caa73bULL);
    s->x_end = start.x;
    s->y_end = start.y;
    s->t_end = 0;
    s->cycles = 0;
    return swim_plant_start(s->inner, start);
}

/* The tracker's pose of the cycle's end: pose_age before it (the plant's,
 * or on the line from the cycle before's end), noised, or lost. */
static void track(sensed *s, swim_plant_cycle *c)
{
    const swim_sensor_settings *k = &s->set;
    double x = c->x_seen, y = c->y_seen;
    if (!isfinite(x) || !isfinite(y)) {
        double f = k->position_latency > 0 && c->t > s->t_end
                       ? k->position_latency / (c->t - s->t_end)
                       : 0;
        f = f > 1 ? 1 : f;
        x = c->x - f * (c->x - s->x_end);
        y = c->y - f * (c->y - s->y_end);
    }
    s->x_end = c->x;
    s->y_end = c->y;
    s->t_end = c->t;
    if (k->position_noise > 0) {
        x += k->position_noise * swim_rng_gaussian(&s->tracker_rng);
        y += k->position_noise * swim_rng_gaussian(&s->tracker_rng);
    }
    if (k->position_drop > 0 && swim_rng_uniform(&s->tracker_rng) < k->position_drop)
        x = y = NAN;
    c->x_meas = x;
    c->y_meas = y;
    c->pose_age = k->position_latency;
}

static swim_status sensed_advance(void *state, const swim_plant_command *cmd,
                                  swim_plant_cycle *out)
{
    sensed *s = state;
    swim_plant_command c = *cmd;
    c.sensor_bias = s->set.heading_bias;
    c.sensor_noise = s->set.heading_noise > 0
                         ? s->set.heading_noise * swim_rng_gaussian(&s->heading_rng)
                         : 0;
    c.pose_age = s->set.position_latency;
    swim_status st = swim_plant_advance(s->inner, &c, out);
    if (st == SWIM_OK) {
        track(s, out);
        out->sensor_bias = s->set.heading_bias;
        out->pose_noise = s->cycles++ ? NAN : noise_at_rest(s);
    }
    return st;
}

static double sensed_time(const void *state)
{
    return swim_plant_time(((const sensed *)state)->inner);
}

static void sensed_stop(void *state)
{
    swim_plant_stop(((sensed *)state)->inner);
}

static void sensed_report(const void *state, swim_report *r)
{
    swim_plant_report(((const sensed *)state)->inner, r);
}

static const char *sensed_failure(const void *state, swim_stop_reason *reason)
{
    return swim_plant_failure(((const sensed *)state)->inner, reason);
}

static const swim_plant *sensed_inner(const void *state)
{
    return ((const sensed *)state)->inner;
}

static void sensed_free(void *state)
{
    sensed *s = state;
    if (s)
        swim_plant_free(s->inner);
    free(s);
}

#define SENSED(type_name, decides_, lead_)                                                     \
    {.name = type_name, .decides = decides_, .start = sensed_start, .advance = sensed_advance, \
     .time = sensed_time, .stop = sensed_stop, .report = sensed_report,                       \
     .failure = sensed_failure, .free = sensed_free, .lead = lead_, .inner = sensed_inner}
static const swim_plant_type sensed_types[] = {SENSED("sensed", 0, 0),
                                               SENSED("sensed", 0, 1),
                                               SENSED("sensed", 1, 0)};

swim_status swim_plant_sensed_new(swim_plant *inner, const swim_sensor_settings *set,
                                  swim_plant **out)
{
    const swim_plant_type *t = swim_plant_type_of(inner);
    const swim_plant_type *type = t->decides ? &sensed_types[2] : &sensed_types[t->lead ? 1 : 0];
    void *state;
    swim_status st = swim_plant_create(type, sizeof(sensed), out, &state);
    if (st != SWIM_OK) {
        swim_plant_free(inner);
        return st;
    }
    sensed *s = state;
    s->inner = inner;
    s->set = *set;
    return SWIM_OK;
}
