/* The belief: the map's view of the robot at each cycle start, corrected
 * every cycle by the estimator (the first cycles from rest through the
 * full model, the rest through the map). */
#include "swim_estimator.h"

#include <math.h>
#include <string.h>

#include "swim_geom.h"

void swim_belief_init(swim_belief *t, const swim_map *map, const swim_estimator_settings *s)
{
    memset(t, 0, sizeof *t);
    t->map = map;
    swim_estimator_init(&t->filter, s);
    swim_belief_reset(t, 0, 0, 0);
}

void swim_belief_reset(swim_belief *t, double x, double y, double heading)
{
    swim_estimator_settings set = t->filter.set; /* init clears the filter, settings too */
    swim_estimator_init(&t->filter, &set);
    swim_estimate_neutral(&t->est);
    swim_map_start_rest(x, y, heading, &t->start);
    t->cycles = 0;
    t->from_rest = 0;
    t->rest_heading = heading;
    t->knows = 0;
    t->told = 0;
    t->told_x = t->told_y = NAN;
    t->gait_change = 0;
    t->heading = heading;
    t->x = x;
    t->y = y;
}

void swim_belief_know(swim_belief *t, double current_x, double current_y, double heading_bias)
{
    swim_estimate_neutral(&t->truth);
    t->truth.current_x = current_x;
    t->truth.current_y = current_y;
    t->truth.heading_bias = heading_bias;
    t->knows = 1;
}

void swim_belief_tell_current(swim_belief *t, double current_x, double current_y)
{
    if (isfinite(t->told_x) && (current_x != t->told_x || current_y != t->told_y))
        t->told = 1;
    t->told_x = current_x;
    t->told_y = current_y;
}

void swim_belief_swim(swim_belief *t, double omega1, double omega2)
{
    t->gait_change = t->cycles ? hypot(omega1 - t->prev1, omega2 - t->prev2) : 0;
    t->prev1 = omega1;
    t->prev2 = omega2;
}

/* The first cycles' model: where the full model swims from rest in the
 * estimated current, the speed scale on the still-water stroke (its
 * heading row says nothing; the bias has its own test, bias_from_rest). */
typedef struct {
    swim_rest_cycle rc;
    double still[2];        /* m: the displacement in still water */
    double turn;            /* rad: the robot's own stroke turned by its measured heading's
                             * difference from the model's (less the bias) */
} rest_model;

/* v turned by a (rad). */
static void turned(const double v[2], double a, double out[2])
{
    double c = cos(a), s = sin(a);
    out[0] = c * v[0] - s * v[1];
    out[1] = s * v[0] + c * v[1];
}

/* m/s: the step of the current for the Jacobian's differences */
#define REST_DC 1e-3
/* m: the first cycle's noise along the way it swims (it says nothing there) */
#define REST_ALONG_SIGMA 1.0

static swim_status rest_displacement(void *ctx, const double *x, double h[3],
                                     double H[3][SWIM_EST_N])
{
    rest_model *m = ctx;
    double cx = x[SWIM_EST_CX], cy = x[SWIM_EST_CY], d[3][2], hm;
    const double at[3][2] = {{cx, cy}, {cx + REST_DC, cy}, {cx, cy + REST_DC}};
    for (int k = 0; k < 3; k++) {
        swim_status st = swim_rest_cycle_displacement(&m->rc, at[k][0], at[k][1], &d[k][0],
                                                      &d[k][1], &hm);
        if (st != SWIM_OK)
            return st;
    }
    memset(H, 0, sizeof(double) * 3 * SWIM_EST_N);
    h[0] = 0;
    /* the stroke along the heading the robot had; the current's share as
     * the model swam it */
    double stroke[2];
    turned(m->still, m->turn, stroke);
    for (int a = 0; a < 2; a++) {
        h[a + 1] = x[SWIM_EST_SPEED_SCALE] * stroke[a] + d[0][a] - m->still[a];
        H[a + 1][SWIM_EST_CX] = (d[1][a] - d[0][a]) / REST_DC;
        H[a + 1][SWIM_EST_CY] = (d[2][a] - d[0][a]) / REST_DC;
        H[a + 1][SWIM_EST_SPEED_SCALE] = stroke[a];
    }
    return SWIM_OK;
}

/* The first cycle's mean heading, as the sensor's bias says it. */
static swim_status rest_heading_model(void *ctx, const double *x, double h[3],
                                      double H[3][SWIM_EST_N])
{
    (void)ctx;
    memset(H, 0, sizeof(double) * 3 * SWIM_EST_N);
    h[0] = x[SWIM_EST_HEADING_BIAS];
    h[1] = h[2] = 0;
    H[0][SWIM_EST_HEADING_BIAS] = 1;
    return SWIM_OK;
}

/* The first cycle's mean heading off the model's by over REST_BIAS_SIGMAS
 * heading_sigma: the sensor's bias, when the robot went where the map's
 * robot goes in still water (within REST_AGREE position_sigma) and not
 * where its stroke turned by that much would have taken it (a robot
 * unlike its map that turns otherwise is told by where it went). A
 * smaller difference is left to the regular cycles, so that one noisy
 * heading does not become a lasting bias; in a current the test cannot
 * tell, and is not made. The pose at rest is the robot's. */
#define REST_AGREE 2.0
#define REST_BIAS_SIGMAS 3.0

static void bias_from_rest(swim_belief *t, const rest_model *m, double heading_mean,
                           double model_heading, double dx, double dy)
{
    const swim_estimator_settings *s = &t->filter.set;
    double off = swim_wrap_angle(heading_mean - model_heading);
    if (!(fabs(off) > REST_BIAS_SIGMAS * s->heading_sigma))
        return;
    double stroke[2];
    turned(m->still, off, stroke);
    double as_map = hypot(dx - m->still[0], dy - m->still[1]);
    double as_turned = hypot(dx - stroke[0], dy - stroke[1]);
    if (!(as_map < REST_AGREE * swim_estimator_position_sigma(&t->filter) && as_map < as_turned))
        return;
    const double z[3] = {off, 0, 0};
    const double R[3][3] = {{s->heading_sigma * s->heading_sigma, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    swim_estimator_update_iterated(&t->filter, z, R, NULL, rest_heading_model, NULL, 1);
}

/* Cycle k (0 or 1) of the run, from rest: its displacement a measurement
 * of the current through the full model (three linearisations: the share
 * of the current a robot at rest takes up depends on the current). */
static void observe_from_rest(swim_belief *t, int k, double heading_mean, double dx, double dy,
                              double age)
{
    rest_model m = {{t->map, k + 1, {0}, {0}, t->rest_heading, age}, {0, 0}, 0};
    t->rest1[k] = t->prev1;
    t->rest2[k] = t->prev2;
    for (int i = 0; i <= k; i++) {
        m.rc.omega1[i] = t->rest1[i];
        m.rc.omega2[i] = t->rest2[i];
    }
    double hm;
    if (!(age < swim_gait_period(t->prev1, t->prev2)) ||
        swim_rest_cycle_displacement(&m.rc, 0, 0, &m.still[0], &m.still[1], &hm) != SWIM_OK)
        return;
    double len = hypot(m.still[0], m.still[1]);
    if (!(len > 0))
        return;
    if (k == 0)
        bias_from_rest(t, &m, heading_mean, hm, dx, dy);
    /* a robot that turned otherwise than the model by more than its
     * sensor's noise swam its stroke along the heading it had */
    double turn = swim_wrap_angle(heading_mean - t->filter.x[SWIM_EST_HEADING_BIAS] - hm);
    if (fabs(turn) > REST_BIAS_SIGMAS * t->filter.set.heading_sigma)
        m.turn = turn;
    const double z[3] = {0, dx, dy};
    /* The first cycle: across the way it swims the robot's own
     * displacement is small and known, and that part measures the
     * current; along it a robot weaker or stronger than its map looks like
     * a current (a robot at rest takes up its speed through its mass and
     * drag, which the speed scale does not scale), so that part says
     * nothing and the speed scale is held. The second (a cycle whose
     * period differs from the first's: a current adds in proportion to the
     * period, the robot's own stroke does not) tells the two apart. */
    double ux = m.still[0] / len, uy = m.still[1] / len;
    double ps = swim_estimator_position_sigma(&t->filter);
    double along = k == 0 ? REST_ALONG_SIGMA : ps;
    double sa2 = along * along, sc2 = ps * ps;
    double R[3][3] = {{1, 0, 0},
                      {0, sa2 * ux * ux + sc2 * uy * uy, (sa2 - sc2) * ux * uy},
                      {0, (sa2 - sc2) * ux * uy, sa2 * uy * uy + sc2 * ux * ux}};
    int held[SWIM_EST_N] = {0};
    held[SWIM_EST_SPEED_SCALE] = k == 0;
    if (swim_estimator_update_iterated(&t->filter, z, R, held, rest_displacement, &m, 3) !=
        SWIM_OK)
        return;
    swim_estimator_moved(&t->filter, dx, dy);
    swim_estimator_get(&t->filter, &t->est);
}

void swim_belief_observe(swim_belief *t, double heading_mean, double x, double y)
{
    swim_belief_observe_aged(t, heading_mean, x, y, 0);
}

void swim_belief_observe_aged(swim_belief *t, double heading_mean, double x, double y,
                              double age)
{
    double v[SWIM_TR_NFIELDS];
    swim_map_transient_all(t->map, t->prev1, t->prev2, t->start.h0, v, NULL, NULL, NULL);
    /* From the second cycle on (the first starts from rest, where the map's
     * displacement is far off): the map's change of cycle-mean heading from
     * the cycle before is its dtheta - offset there plus the offset here. */
    swim_est_prediction p = {t->base + v[SWIM_TR_OFFSET], v[SWIM_TR_DFORWARD],
                             v[SWIM_TR_DLATERAL], swim_gait_period(t->prev1, t->prev2),
                             t->gait_change};
    int seen = isfinite(x) && isfinite(y);
    if (!seen) {
        /* the tracker lost the pose: where the estimates say the robot is */
        double dx, dy;
        swim_estimator_predict_displacement(&t->filter, &p, heading_mean, &dx, &dy);
        x = t->x + dx;
        y = t->y + dy;
    }
    if (t->knows) { /* the oracle: the plant's own */
        t->est = t->truth;
        t->knows = 0;
    } else if (t->cycles < SWIM_REST_CYCLES && t->filter.set.enabled && seen &&
               t->from_rest == t->cycles) {
        observe_from_rest(t, t->cycles, heading_mean, x - t->x, y - t->y, age);
        t->from_rest++;
    } else if (t->cycles >= 1 && t->filter.set.enabled) {
        swim_est_measurement m = {swim_wrap_angle(heading_mean - t->heading), heading_mean,
                                  x - t->x, y - t->y, seen};
        if (t->told)
            swim_estimator_current_changed(&t->filter);
        t->told = 0;
        swim_estimator_update(&t->filter, &p, &m);
        swim_estimator_get(&t->filter, &t->est);
    }
    /* the next start, through the map with the estimates */
    const swim_estimate *e = &t->est;
    t->base = v[SWIM_TR_DTHETA] - v[SWIM_TR_OFFSET];
    t->start.theta_start = heading_mean + e->turn_scale * t->base + e->turn_offset;
    t->start.h0 = v[SWIM_TR_HEND];
    t->start.x = x;
    t->start.y = y;
    if (age > 0 && p.period > 0) { /* the last age s of the cycle, predicted */
        double dx, dy, f = fmin(1, age / p.period);
        swim_estimator_predict_displacement(&t->filter, &p, heading_mean, &dx, &dy);
        t->start.x += f * dx;
        t->start.y += f * dy;
    }
    t->heading = heading_mean;
    t->x = x;
    t->y = y;
    t->cycles++;
}
