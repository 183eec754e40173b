/* The simulated robot: the full model as the loop's plant, one cycle of
 * the gait it is given at a time. Its measurement is the cycle's true mean
 * heading plus the sensor's error the loop gives. */
#include <math.h>
#include <stdlib.h>

#include "swim_plant.h"

typedef struct {
    swim_model_config cfg;
    swim_sim sim;
    int ready;              /* sim holds an initialised simulation */
} model_plant;

static swim_status model_start(void *state, swim_pose start)
{
    model_plant *m = state;
    if (m->ready) {
        swim_sim_reset(&m->sim, start);
        return SWIM_OK;
    }
    swim_status st = swim_sim_init(&m->sim, &m->cfg.robot, m->cfg.amplitude, &m->cfg.sim, start);
    if (st != SWIM_OK)
        swim_sim_free(&m->sim); /* safe after a failed init */
    m->ready = st == SWIM_OK;
    return st;
}

static swim_status model_advance(void *state, const swim_plant_command *cmd,
                                 swim_plant_cycle *out)
{
    model_plant *m = state;
    swim_cycle c;
    swim_status st = swim_sim_cycle(&m->sim, cmd->omega1, cmd->omega2, &m->cfg.observer, &c);
    if (st != SWIM_OK)
        return st;
    out->cycles = 1;
    out->t = c.t_end;
    out->x = c.state_end[SWIM_S_X];
    out->y = c.state_end[SWIM_S_Y];
    out->heading_true = c.theta_mean;
    out->heading_meas = c.theta_mean + cmd->sensor_bias + cmd->sensor_noise;
    out->heading_ref = cmd->heading_ref;
    out->omega1 = cmd->omega1;
    out->omega2 = cmd->omega2;
    out->status = NULL;
    return SWIM_OK;
}

static double model_time(const void *state)
{
    return swim_sim_time(&((const model_plant *)state)->sim);
}

static void model_stop(void *state)
{
    (void)state; /* a simulated robot just stops being simulated */
}

static void model_free(void *state)
{
    model_plant *m = state;
    if (m && m->ready)
        swim_sim_free(&m->sim);
    free(m);
}

const swim_plant_type swim_plant_model = {
    .name = "model",
    .start = model_start,
    .advance = model_advance,
    .time = model_time,
    .stop = model_stop,
    .free = model_free,
};

/* The same robot, as a live robot's loop drives it: each gait decided a
 * cycle ahead (it swims the committed gait the loop gives it). */
const swim_plant_type swim_plant_model_ahead = {
    .name = "model_ahead",
    .lead = 1,
    .start = model_start,
    .advance = model_advance,
    .time = model_time,
    .stop = model_stop,
    .free = model_free,
};

swim_status swim_plant_model_new(const swim_model_config *cfg, swim_plant **out)
{
    void *state;
    swim_status st = swim_plant_create(cfg->ahead ? &swim_plant_model_ahead : &swim_plant_model,
                                       sizeof(model_plant), out, &state);
    if (st == SWIM_OK)
        ((model_plant *)state)->cfg = *cfg;
    return st;
}
