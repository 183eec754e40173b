/* The simulated sensors, a plant around a simulated plant (the full model,
 * the board in the loop): what a real robot's sensors would add to what
 * the plant swims, and nothing the loop itself does, so that nothing
 * simulated can reach a real robot's loop (swim drive never wraps its
 * robot in one).
 *
 *   heading   the sensor's bias and a Gaussian drawn once a cycle, given
 *             to the plant to apply where the sensor is (the model adds
 *             them to the cycle's mean; the board's ADC reads them);
 *   tracker   the position at the cycle's end as a tracker gives it: the
 *             pose position_latency old (the plant's own samples, or on
 *             the line from the cycle before's end when it has none), with
 *             Gaussian noise on each axis, and lost in a share of the
 *             cycles (x_meas, y_meas NAN).
 *
 * The draws come from two streams seeded by [disturbance] seed, the
 * heading's and the tracker's, so that each keeps its sequence whatever
 * the other does. */
#ifndef SWIM_PLANT_SENSED_H
#define SWIM_PLANT_SENSED_H

#include "swim_plant.h"

/* The sensors of [disturbance]. */
typedef struct {
    double heading_noise, heading_bias;     /* rad */
    long seed;                              /* of the noise (and the gust's) */
    double position_noise;                  /* m on each axis */
    double position_latency;                /* s: the age of the pose at the cycle's end */
    double position_drop;                   /* share of the cycles whose pose is lost */
} swim_sensor_settings;

void swim_sensor_settings_default(swim_sensor_settings *s);
/* [disturbance]: heading_noise_deg, heading_bias_deg, seed, position_noise,
 * position_latency, position_drop, checked by their ranges. */
extern const swim_key_table swim_sensor_keys;
/* The scenario's part of [disturbance]: the sensors. */
extern const swim_section_part swim_sensor_part;

/* The plant inner seen through the sensors s; the new plant owns inner
 * (freed with it, also when this fails: SWIM_ERR_NOMEM). It decides, and
 * leads, as inner does. */
swim_status swim_plant_sensed_new(swim_plant *inner, const swim_sensor_settings *s,
                                  swim_plant **out);

#endif
