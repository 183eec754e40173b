/* The servo model: straight moves between pulses, each a breakpoint. */
#include "swim_servo_model.h"

#include <math.h>

#define TINY 1e-9           /* s: shorter moves are not integrated (1/16 of an AVR cycle) */

void swim_servo_model_init(swim_servo_model *s, double max_rate, double max_width)
{
    s->max_rate = max_rate;
    s->max_width = max_width;
    s->t = 0;
    s->phi = s->target = 0;
    s->speed = max_rate;
    s->period = 0.02;
    s->last_period = 0;
    s->fall_at = -1;
    s->fall_target = s->fall_width = 0;
    s->stuck = 0;
}

void swim_servo_model_period(swim_servo_model *s, double t)
{
    if (s->last_period > 0 && t - s->last_period < 0.1)
        s->period = t - s->last_period;
    s->last_period = t;
}

void swim_servo_model_pulse(swim_servo_model *s, double t, double width, double command)
{
    s->fall_at = t + width;
    s->fall_width = width;
    s->fall_target = command;
}

/* The pulse has ended: the servo goes to the new command so as to be there
 * when the longest next pulse would end, at its rate limit at most. */
static void take_command(swim_servo_model *s)
{
    s->target = s->stuck ? s->phi : s->fall_target;
    double to_next = s->period + s->max_width - s->fall_width;
    s->speed = fmin(fabs(s->target - s->phi) / to_next, s->max_rate);
    if (!(s->speed > 0))
        s->speed = s->max_rate;
    s->fall_at = -1;
}

swim_status swim_servo_model_advance(swim_servo_model *s, swim_sim *sim, double t,
                                     const swim_observer *obs)
{
    swim_status st = SWIM_OK;
    while (st == SWIM_OK && s->t < t) {
        double until = t;
        if (s->fall_at >= 0 && s->fall_at <= t)
            until = fmax(s->fall_at, s->t);
        double gap = s->target - s->phi, rate = s->speed;
        double reach = s->t + fabs(gap) / rate, end = fmin(until, reach);
        double r = gap > 0 ? rate : -rate;
        if (end > s->t + TINY) {
            st = swim_sim_follow(sim, end, s->phi, r, obs);
            s->phi = end >= reach ? s->target : s->phi + r * (end - s->t);
            s->t = end;
        } else if (end >= reach) { /* there already, to round-off */
            s->phi = s->target;
        }
        if (st == SWIM_OK && until > s->t + TINY) { /* on the command: hold */
            st = swim_sim_follow(sim, until, s->phi, 0, obs);
            s->t = until;
        } else if (until > s->t) {
            s->t = until; /* a sliver below the integrator's resolution */
        }
        if (s->fall_at >= 0 && s->fall_at <= s->t)
            take_command(s);
    }
    return st;
}
