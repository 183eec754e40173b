/* The servo model: straight moves between pulses, each a breakpoint; a
 * recorded pulse train or a measured phi through it. */
#include "swim_servo_model.h"

#include <gsl/gsl_interp.h>
#include <math.h>
#include <stdlib.h>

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

swim_status swim_servo_model_replay(swim_sim *sim, double max_rate, double max_width,
                                    const swim_servo_pulse *pulse, long n, double t_end,
                                    const swim_observer *obs)
{
    swim_servo_model s;
    swim_servo_model_init(&s, max_rate, max_width);
    swim_status st = SWIM_OK;
    for (long k = 0; k < n && st == SWIM_OK && pulse[k].t < t_end; k++) {
        st = swim_servo_model_advance(&s, sim, pulse[k].t, obs);
        swim_servo_model_period(&s, pulse[k].t);
        swim_servo_model_pulse(&s, pulse[k].t, pulse[k].width, pulse[k].command);
    }
    return st == SWIM_OK ? swim_servo_model_advance(&s, sim, t_end, obs) : st;
}

/* A measured phi between its samples: Steffen's monotone cubic through
 * them (no overshoot between two samples, its slope continuous), swum as
 * straight moves of at most FOLLOW_STEP: a phi_dot that only jumps at the
 * samples would flip the flaps where the robot did not. */
#define FOLLOW_STEP 0.002 /* s: a lobe's curve off its chords by under 1e-4 rad */

swim_status swim_sim_follow_measured(swim_sim *sim, const double *t, const double *phi,
                                     long n, double offset, double t_end,
                                     const swim_observer *obs)
{
    /* the robot at rest at t = 0 is the first knot: phi = 0 there */
    double *kt = malloc(sizeof(double) * (size_t)(n + 1)), *kp = malloc(sizeof(double) * (size_t)(n + 1));
    if (!kt || !kp) {
        free(kt);
        free(kp);
        return SWIM_ERR_NOMEM;
    }
    long m = 0;
    kt[m] = 0;
    kp[m++] = 0;
    for (long k = 0; k < n; k++)
        if (isfinite(phi[k]) && t[k] > kt[m - 1] + TINY) {
            kt[m] = t[k];
            kp[m++] = phi[k] + offset;
        }
    gsl_interp *in = m >= 3 ? gsl_interp_alloc(gsl_interp_steffen, (size_t)m) : NULL;
    gsl_interp_accel *acc = in ? gsl_interp_accel_alloc() : NULL;
    if (in && acc)
        gsl_interp_init(in, kt, kp, (size_t)m);
    swim_status st = (m >= 3 && !(in && acc)) ? SWIM_ERR_NOMEM : SWIM_OK;
    double t0 = 0, phi0 = 0, last = kt[m - 1];
    while (st == SWIM_OK && t0 < t_end - TINY) {
        double t1 = fmin(t_end, t0 + FOLLOW_STEP), p1;
        if (t1 >= last)
            p1 = kp[m - 1]; /* held after the last sample */
        else if (in)
            p1 = gsl_interp_eval(in, kt, kp, t1, acc);
        else
            p1 = kp[0] + (kp[1] - kp[0]) * t1 / kt[1];
        st = swim_sim_follow(sim, t1, phi0, (p1 - phi0) / (t1 - t0), obs);
        t0 = t1;
        phi0 = p1;
    }
    gsl_interp_accel_free(acc);
    gsl_interp_free(in);
    free(kt);
    free(kp);
    return st;
}
