/* The simulated robot: the full model as the loop's plant, one cycle of
 * the gait it is given at a time. Its measurement is the cycle's true mean
 * heading plus the sensor's error the loop gives. */
#include <math.h>
#include <stdlib.h>

#include "swim_plant.h"

/* The last samples, for where the robot was a tracker's latency ago. */
#define RING 512

typedef struct {
    swim_model_config cfg;
    swim_sim sim;
    int ready;              /* sim holds an initialised simulation */
    double ring_t[RING], ring_x[RING], ring_y[RING];
    long ring_n;            /* samples seen; the last RING are kept */
} model_plant;

/* The outputs' observer, with every sample also kept in the ring. */
static void keep_sample(void *user, const swim_sample *s)
{
    model_plant *m = user;
    long i = m->ring_n++ % RING;
    m->ring_t[i] = s->t;
    m->ring_x[i] = s->x;
    m->ring_y[i] = s->y;
    if (m->cfg.observer.on_sample)
        m->cfg.observer.on_sample(m->cfg.observer.user, s);
}

static int pass_cycle(void *user, const swim_cycle *c)
{
    model_plant *m = user;
    return m->cfg.observer.on_cycle ? m->cfg.observer.on_cycle(m->cfg.observer.user, c) : 0;
}

static void pass_switch(void *user, double t, const double *state, int open_flap)
{
    model_plant *m = user;
    if (m->cfg.observer.on_switch)
        m->cfg.observer.on_switch(m->cfg.observer.user, t, state, open_flap);
}

/* Where the robot was at t, between the kept samples around it; 0 when
 * the ring does not reach back so far (then the caller says so). */
static int position_at(const model_plant *m, double t, double *x, double *y)
{
    long first = m->ring_n > RING ? m->ring_n - RING : 0;
    for (long k = m->ring_n - 1; k > first; k--) {
        long i = k % RING, j = (k - 1) % RING;
        if (m->ring_t[j] <= t && t <= m->ring_t[i]) {
            double f = m->ring_t[i] > m->ring_t[j] ? (t - m->ring_t[j]) / (m->ring_t[i] - m->ring_t[j]) : 0;
            *x = m->ring_x[j] + f * (m->ring_x[i] - m->ring_x[j]);
            *y = m->ring_y[j] + f * (m->ring_y[i] - m->ring_y[j]);
            return 1;
        }
    }
    return 0;
}

static swim_status model_start(void *state, swim_pose start)
{
    model_plant *m = state;
    m->ring_n = 0;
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
    /* a tracker's latency: the samples of the output's grid kept (without
     * a grid the loop interpolates between the cycles' ends) */
    swim_observer ring = {keep_sample, pass_cycle, m, pass_switch};
    int delayed = cmd->pose_age > 0 && m->sim.set.sample_dt > 0;
    swim_status st = swim_sim_cycle(&m->sim, cmd->omega1, cmd->omega2,
                                    delayed ? &ring : &m->cfg.observer, &c);
    if (st != SWIM_OK)
        return st;
    out->cycles = 1;
    out->t = c.t_end;
    out->x = c.state_end[SWIM_S_X];
    out->y = c.state_end[SWIM_S_Y];
    out->x_seen = out->y_seen = NAN;
    out->x_meas = out->x;
    out->y_meas = out->y;
    if (delayed && !position_at(m, c.t_end - cmd->pose_age, &out->x_seen, &out->y_seen))
        out->x_seen = out->y_seen = NAN;
    swim_sim_current_at(&m->sim, out->x, out->y, &out->current_x, &out->current_y);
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
