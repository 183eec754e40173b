/* The servo model: straight moves between pulses, each a breakpoint; a
 * recorded pulse train through it. */
#include "swim_servo_model.h"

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

/* Each straight move of the servo, from phi0 at rate (rad/s) up to t_end. */
typedef swim_status (*servo_move)(void *user, double t_end, double phi0, double rate);

static swim_status walk(swim_servo_model *s, double t, servo_move move, void *user)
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
            st = move(user, end, s->phi, r);
            s->phi = end >= reach ? s->target : s->phi + r * (end - s->t);
            s->t = end;
        } else if (end >= reach) { /* there already, to round-off */
            s->phi = s->target;
        }
        if (st == SWIM_OK && until > s->t + TINY) { /* on the command: hold */
            st = move(user, until, s->phi, 0);
            s->t = until;
        } else if (until > s->t) {
            s->t = until; /* a sliver below the integrator's resolution */
        }
        if (s->fall_at >= 0 && s->fall_at <= s->t)
            take_command(s);
    }
    return st;
}

typedef struct {
    swim_sim *sim;
    const swim_observer *obs;
} sim_mover;

static swim_status move_sim(void *user, double t_end, double phi0, double rate)
{
    const sim_mover *m = user;
    return swim_sim_follow(m->sim, t_end, phi0, rate, m->obs);
}

swim_status swim_servo_model_advance(swim_servo_model *s, swim_sim *sim, double t,
                                     const swim_observer *obs)
{
    sim_mover m = {sim, obs};
    return walk(s, t, move_sim, &m);
}

static swim_status walk_pulses(double max_rate, double max_width, const swim_servo_pulse *pulse,
                               long n, double t_end, servo_move move, void *user)
{
    swim_servo_model s;
    swim_servo_model_init(&s, max_rate, max_width);
    swim_status st = SWIM_OK;
    for (long k = 0; k < n && st == SWIM_OK && pulse[k].t < t_end; k++) {
        st = walk(&s, pulse[k].t, move, user);
        swim_servo_model_period(&s, pulse[k].t);
        swim_servo_model_pulse(&s, pulse[k].t, pulse[k].width, pulse[k].command);
    }
    return st == SWIM_OK ? walk(&s, t_end, move, user) : st;
}

swim_status swim_servo_model_replay(swim_sim *sim, double max_rate, double max_width,
                                    const swim_servo_pulse *pulse, long n, double t_end,
                                    const swim_observer *obs)
{
    sim_mover m = {sim, obs};
    return walk_pulses(max_rate, max_width, pulse, n, t_end, move_sim, &m);
}

static swim_status add_corner(swim_servo_path *c, double t, double phi)
{
    if (c->n == c->cap) {
        long cap = c->cap ? 2 * c->cap : 1024;
        double *nt = realloc(c->t, sizeof(double) * (size_t)cap);
        if (nt)
            c->t = nt;
        double *np = nt ? realloc(c->phi, sizeof(double) * (size_t)cap) : NULL;
        if (!np)
            return SWIM_ERR_NOMEM;
        c->phi = np;
        c->cap = cap;
    }
    c->t[c->n] = t;
    c->phi[c->n++] = phi;
    return SWIM_OK;
}

static swim_status move_corner(void *user, double t_end, double phi0, double rate)
{
    swim_servo_path *c = user;
    double t0 = c->t[c->n - 1];
    return add_corner(c, t_end, phi0 + rate * (t_end - t0));
}

swim_status swim_servo_model_path(double max_rate, double max_width,
                                  const swim_servo_pulse *pulse, long n, double t_end,
                                  swim_servo_path *path)
{
    *path = (swim_servo_path){0};
    swim_status st = add_corner(path, 0, 0);
    if (st == SWIM_OK)
        st = walk_pulses(max_rate, max_width, pulse, n, t_end, move_corner, path);
    if (st != SWIM_OK)
        swim_servo_path_free(path);
    return st;
}

void swim_servo_path_free(swim_servo_path *path)
{
    free(path->t);
    free(path->phi);
    *path = (swim_servo_path){0};
}
