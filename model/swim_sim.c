/* The simulation driver: lobes, breakpoints, flap-switch events, samples
 * and per-cycle records. */
#include "swim_sim.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define MAX_SWITCHES_PER_LOBE 64

/* Both bodies still at the pose, h = 0 (model.md). */
static void at_rest(swim_sim *sim, swim_pose start)
{
    sim->y[SWIM_S_X] = start.x / sim->l_unit;
    sim->y[SWIM_S_Y] = start.y / sim->l_unit;
    sim->y[SWIM_S_THETA] = start.theta;
    /* the lobe that starts the first cycle is set by swim_sim_cycle; until
     * then phi = phi_dot = 0 */
    sim->rhs.lobe = swim_lobe_make(0.0, 1.0, 1.0, 0, 0.0);
}

/* The uniform part from the start: the steady current, or the last
 * change at or before t = 0; next_change the first one after. */
static void set_uniform_at_start(swim_sim *sim)
{
    const swim_water *w = &sim->set.water;
    double ux = sim->set.current_x, uy = sim->set.current_y, v_unit = sim->l_unit / sim->t_unit;
    sim->next_change = 0;
    while (sim->next_change < w->n_changes && w->change[sim->next_change].t <= 0) {
        ux = w->change[sim->next_change].vx;
        uy = w->change[sim->next_change].vy;
        sim->next_change++;
    }
    sim->rhs.current_x = ux / v_unit;
    sim->rhs.current_y = uy / v_unit;
}

/* The next change, reached: its current from now on. */
static void take_change(swim_sim *sim)
{
    const swim_current_change *c = &sim->set.water.change[sim->next_change++];
    double v_unit = sim->l_unit / sim->t_unit;
    sim->rhs.current_x = c->vx / v_unit;
    sim->rhs.current_y = c->vy / v_unit;
}

/* The right-hand side's factors made again for sim->robot (the
 * dimensional form's), its flap mode, lobe, current and flow kept. */
static void remake_factors(swim_sim *sim)
{
    swim_rhs_ctx old = sim->rhs;
    swim_coeffs c;
    swim_coeffs_from_robot(&sim->robot, &c);
    swim_rhs_ctx_dimensional(&sim->rhs, &c, old.current_x, old.current_y);
    sim->rhs.mode = old.mode;
    sim->rhs.lobe = old.lobe;
    sim->rhs.flow = old.flow;
}

/* The robot's next change, reached: its key set, the factors made again,
 * and h moved so that theta_dot (the outer body's spin) is the same
 * before and after (h = theta_dot + I phi_dot). */
static void take_robot_change(swim_sim *sim)
{
    swim_robot_change_apply(&sim->set.robot_changes.change[sim->next_robot_change++],
                            &sim->robot);
    double inertia_ratio = sim->rhs.inertia_ratio, phi, phi_dot;
    remake_factors(sim);
    swim_lobe_eval(&sim->rhs.lobe, sim->t, &phi, &phi_dot);
    sim->y[SWIM_S_H] += (sim->rhs.inertia_ratio - inertia_ratio) * phi_dot;
}

/* The robot at t = 0: as given, with the changes at 0 (it starts at rest
 * as that robot); next_robot_change the first one after. */
static void robot_from_start(swim_sim *sim)
{
    sim->robot = sim->robot_start;
    sim->next_robot_change = swim_robot_changed_at(&sim->set.robot_changes, 0, &sim->robot);
}

/* The robot as it was at the start, its factors with it. */
static void robot_at_start(swim_sim *sim)
{
    if (sim->set.robot_changes.n == 0)
        return;
    robot_from_start(sim);
    remake_factors(sim);
}

/* The time of the next step of the water or the robot (integration
 * units); INFINITY when none is left. */
static double next_break(const swim_sim *sim)
{
    double t = INFINITY;
    if (sim->next_change < sim->set.water.n_changes)
        t = sim->set.water.change[sim->next_change].t / sim->t_unit;
    if (sim->next_robot_change < sim->set.robot_changes.n)
        t = fmin(t, sim->set.robot_changes.change[sim->next_robot_change].t / sim->t_unit);
    return t;
}

/* Every step due at or before now taken. */
static void take_breaks(swim_sim *sim)
{
    const swim_water *w = &sim->set.water;
    const swim_robot_changes *rc = &sim->set.robot_changes;
    while (sim->next_change < w->n_changes && w->change[sim->next_change].t / sim->t_unit <= sim->t)
        take_change(sim);
    while (sim->next_robot_change < rc->n &&
           rc->change[sim->next_robot_change].t / sim->t_unit <= sim->t)
        take_robot_change(sim);
}

/* A water that varies gets its flow (the gradient, the gust) and its
 * uniform part at t = 0; a steady one keeps the context's constant. */
static swim_status init_water(swim_sim *sim)
{
    const swim_water *w = &sim->set.water;
    if (!swim_water_varies(w))
        return SWIM_OK;
    sim->flow.t_unit = sim->t_unit;
    sim->flow.v_unit = sim->l_unit / sim->t_unit;
    for (int i = 0; i < 4; i++)
        sim->flow.gradient[i] = w->gradient[i] * sim->t_unit;
    swim_status st = swim_gust_init(&sim->gust, w);
    if (st != SWIM_OK)
        return st;
    sim->flow.gust = sim->gust.n ? &sim->gust : NULL;
    sim->rhs.flow = &sim->flow;
    set_uniform_at_start(sim);
    return SWIM_OK;
}

void swim_sim_current_at(const swim_sim *sim, double x, double y, double *cx, double *cy)
{
    /* what the right-hand side sees: the uniform part in force now and
     * the flow's, in integration units */
    double ux = sim->rhs.current_x, uy = sim->rhs.current_y, v_unit = sim->l_unit / sim->t_unit;
    if (sim->rhs.flow)
        swim_flow_add(sim->rhs.flow, sim->t, x / sim->l_unit, y / sim->l_unit, &ux, &uy);
    *cx = ux * v_unit;
    *cy = uy * v_unit;
}

swim_status swim_sim_init(swim_sim *sim, const swim_robot *robot,
                          double amplitude, const swim_sim_settings *set,
                          swim_pose start)
{
    memset(sim, 0, sizeof *sim);
    sim->set = *set;
    sim->robot_start = *robot;
    if (set->robot_changes.n > 0 && set->form != SWIM_FORM_DIMENSIONAL)
        return SWIM_ERR_INVALID; /* the non-dimensional units are the robot's */
    robot_from_start(sim);
    robot = &sim->robot;
    sim->amplitude = amplitude;
    if (!(set->rtol > 0 && set->atol > 0 && isfinite(set->rtol) &&
          isfinite(set->atol)))
        return SWIM_ERR_INVALID;
    if (set->form == SWIM_FORM_NONDIMENSIONAL) {
        if (!(set->omega_ref > 0 && isfinite(set->omega_ref)))
            return SWIM_ERR_INVALID;
        swim_coeffs_nd c;
        swim_coeffs_nd_from_robot(robot, set->omega_ref, &c);
        swim_rhs_ctx_nondimensional(&sim->rhs, &c, set->current_x,
                                    set->current_y);
        sim->t_unit = 1.0 / set->omega_ref;
        sim->l_unit = robot->flap_length;
    } else {
        swim_coeffs c;
        swim_coeffs_from_robot(robot, &c);
        swim_rhs_ctx_dimensional(&sim->rhs, &c, set->current_x, set->current_y);
        sim->t_unit = 1.0;
        sim->l_unit = 1.0;
    }
    int n = sim->rhs.lagged ? SWIM_S_DIM_LAGGED : SWIM_S_DIM_INSTANT;
    swim_status st = swim_ode_init(&sim->ode, set->integrator, n, swim_rhs, &sim->rhs,
                                   set->rtol, set->atol);
    if (st == SWIM_OK)
        st = init_water(sim);
    if (st != SWIM_OK)
        return st;
    at_rest(sim, start);
    return SWIM_OK;
}

void swim_sim_reset(swim_sim *sim, swim_pose start)
{
    swim_ode_reset(&sim->ode);
    sim->t = 0;
    memset(sim->y, 0, sizeof sim->y);
    sim->cycle_index = 0;
    sim->next_sample = 0;
    memset(&sim->counts, 0, sizeof sim->counts);
    robot_at_start(sim);
    sim->rhs.mode = -1.0; /* as swim_rhs_ctx_* leave it */
    if (sim->rhs.flow) {
        /* the same water again: the gust from its first draw */
        swim_gust_free(&sim->gust);
        if (swim_gust_init(&sim->gust, &sim->set.water) != SWIM_OK)
            memset(&sim->gust, 0, sizeof sim->gust); /* no memory: no gust, said by cover */
        sim->flow.gust = sim->gust.n ? &sim->gust : NULL;
        set_uniform_at_start(sim);
    }
    at_rest(sim, start);
}

void swim_sim_free(swim_sim *sim)
{
    swim_ode_free(&sim->ode);
    swim_gust_free(&sim->gust);
}

/* Converts an integration-unit state to SI. */
static void to_si(const swim_sim *sim, const double *y, double *out)
{
    double v_unit = sim->l_unit / sim->t_unit;
    for (int i = 0; i < SWIM_S_COUNT; i++)
        out[i] = y[i];
    out[SWIM_S_X] *= sim->l_unit;
    out[SWIM_S_Y] *= sim->l_unit;
    out[SWIM_S_H] /= sim->t_unit;
    out[SWIM_S_VX] *= v_unit;
    out[SWIM_S_VY] *= v_unit;
    out[SWIM_S_QTHETA] *= sim->t_unit;
}

static int open_flap(const swim_sim *sim, const double *y)
{
    /* a lagged flap counts as open from half its full force on */
    if (sim->rhs.lagged && !(y[SWIM_S_FLAP] >= 0.5))
        return 0;
    return (int)sim->rhs.mode;
}

static void make_sample(const swim_sim *sim, double t, const double *y,
                        swim_sample *s)
{
    double si[SWIM_S_COUNT], phi, phi_dot;
    to_si(sim, y, si);
    swim_lobe_eval(&sim->rhs.lobe, t, &phi, &phi_dot);
    s->t = t * sim->t_unit;
    s->x = si[SWIM_S_X];
    s->y = si[SWIM_S_Y];
    s->theta = si[SWIM_S_THETA];
    s->theta_dot = (y[SWIM_S_H] - sim->rhs.inertia_ratio * phi_dot) / sim->t_unit;
    s->phi = phi;
    s->phi_dot = phi_dot / sim->t_unit;
    s->vx = si[SWIM_S_VX];
    s->vy = si[SWIM_S_VY];
    s->open_flap = open_flap(sim, y);
}

void swim_sim_sample_at(swim_sim *sim, const double *t, long n)
{
    sim->sample_t = t;
    sim->n_sample_t = t ? n : 0;
}

/* The k-th sample time in integration units; INFINITY past the last. */
static double sample_time(const swim_sim *sim, long k)
{
    if (sim->sample_t)
        return k < sim->n_sample_t ? sim->sample_t[k] / sim->t_unit : INFINITY;
    return (double)k * sim->set.sample_dt / sim->t_unit;
}

/* Emits the samples in [ode.t_prev, t_end) from the dense output. */
static swim_status emit_samples(swim_sim *sim, double t_end,
                                const swim_observer *obs)
{
    if (!obs || !obs->on_sample || !(sim->sample_t || sim->set.sample_dt > 0))
        return SWIM_OK;
    double y[SWIM_S_COUNT] = {0};
    swim_sample s;
    for (;;) {
        double ts = sample_time(sim, sim->next_sample);
        if (!(ts < t_end))
            break;
        swim_status st = swim_ode_dense(&sim->ode, ts, y);
        if (st != SWIM_OK)
            return st;
        make_sample(sim, ts, y, &s);
        obs->on_sample(obs->user, &s);
        sim->next_sample++;
    }
    return SWIM_OK;
}

/* s theta_dot at t: positive while mode s holds. The quick form reads h off
 * the interpolant each method gives for nothing (exact at the step's ends);
 * the precise form asks for the method's full dense output. */
static double switch_quick(const swim_sim *sim, double t)
{
    double y[SWIM_S_COUNT];
    y[SWIM_S_H] = swim_ode_dense1(&sim->ode, SWIM_S_H, t);
    return sim->rhs.mode * swim_theta_dot(&sim->rhs, t, y);
}

static swim_status switch_precise(swim_sim *sim, double t, double *g)
{
    double y[SWIM_S_COUNT] = {0};
    swim_status st = swim_ode_dense(&sim->ode, t, y);
    *g = sim->rhs.mode * swim_theta_dot(&sim->rhs, t, y);
    return st;
}

/* Brackets [a, b] with g(a) > 0 >= g(b) down to round-off in t by the
 * Anderson-Bjorck variant of regula falsi, on the precise dense output;
 * *t_out is b, on the new side. */
static swim_status locate_switch(swim_sim *sim, double a, double ga, double b,
                                 double gb, double *t_out)
{
    swim_status st = SWIM_OK;
    for (int it = 0; it < 200; it++) {
        double tol = 4 * 2.2e-16 * fmax(fabs(a), fabs(b)) + 1e-300;
        if (b - a <= tol || gb == 0.0)
            break;
        double m = b - gb * (b - a) / (gb - ga);
        if (!(m > a && m < b))
            m = 0.5 * (a + b);
        /* Keep the bracket shrinking on both sides. */
        if (m - a < 1e-3 * (b - a) || b - m < 1e-3 * (b - a))
            m = 0.5 * (a + b);
        double gm;
        if ((st = switch_precise(sim, m, &gm)) != SWIM_OK)
            break;
        if (gm > 0) {
            double f = 1.0 - gm / ga;
            gb *= f > 0 ? f : 0.5;
            a = m;
            ga = gm;
        } else {
            b = m;
            gb = gm;
        }
    }
    *t_out = b;
    return st;
}

/* The first sign change of the switch function over the last step, checked
 * at the middle and the end, so that two switches inside one step are not
 * missed (steps are a small part of a lobe, so more would not find more).
 * The quick form finds the change (it is exact at the ends); the middle is
 * read again on the precise form only when there is a change to bracket. */
static swim_status find_switch(swim_sim *sim, int *found, double *t_switch)
{
    double a, h;
    swim_ode_last_step(&sim->ode, &a, &h);
    double b = sim->ode.t, m = a + 0.5 * h;
    double ga = switch_quick(sim, a), gm = switch_quick(sim, m), gb = switch_quick(sim, b);
    swim_status st;
    *found = 0;
    if (!(ga > 0))
        ga = 1e-300; /* restarted exactly on a switch */
    if (!(gm < 0) && !(gb < 0))
        return SWIM_OK;
    if ((st = switch_precise(sim, m, &gm)) != SWIM_OK)
        return st;
    if (gm < 0) {
        *found = 1;
        return locate_switch(sim, a, ga, m, gm, t_switch);
    }
    if (!(gb < 0))
        return SWIM_OK; /* the quick form's dip at the middle was not there */
    *found = 1;
    return locate_switch(sim, m, gm > 0 ? gm : 1e-300, b, gb, t_switch);
}

/* Ends the step at the located switch. Where the dense output is less
 * accurate than the step (RK8PD's interpolant), Newton's method on the state
 * that stepping gives polishes the time: g' = s (h' - I phi_ddot), with
 * h' ~ theta_dot^2 vanishing at the root, so -s I phi_ddot suffices. A small
 * correction moves the state by a midpoint step (error O(dt^3), far below
 * the tolerance for the dt the interpolant leaves); a large one, which a
 * poor interpolant could ask for, cuts the step again. */
static swim_status end_at_switch(swim_sim *sim, double *t_switch)
{
    swim_ode *ode = &sim->ode;
    swim_status st = swim_ode_truncate(ode, *t_switch);
    double t_lo, t_reach, step0, step_size;
    swim_ode_cut_range(ode, &t_lo, &t_reach);
    for (int it = 0; it < 4 && st == SWIM_OK; it++) {
        double phi, phi_dot;
        swim_lobe_eval(&sim->rhs.lobe, *t_switch, &phi, &phi_dot);
        double w = sim->rhs.lobe.omega;
        double g = sim->rhs.mode * swim_theta_dot(&sim->rhs, *t_switch, ode->y);
        double dg = sim->rhs.mode * sim->rhs.inertia_ratio * w * w * phi;
        if (!(dg != 0.0))
            break;
        double dt = -g / dg, t_new = *t_switch + dt;
        if (!(fabs(dt) > 1e-13 * fmax(1.0, fabs(*t_switch))) ||
            !(t_new > t_lo && t_new <= t_reach))
            break;
        *t_switch = t_new;
        swim_ode_last_step(ode, &step0, &step_size);
        st = fabs(dt) < 1e-4 * step_size ? swim_ode_nudge(ode, t_new)
                                           : swim_ode_truncate(ode, t_new);
    }
    return st;
}

/* A switch opens the other flap, which starts closed. */
static void switch_flap(swim_sim *sim, double mode)
{
    if (mode != sim->rhs.mode)
        sim->y[SWIM_S_FLAP] = 0.0;
    sim->rhs.mode = mode;
}

/* At a lobe start theta_dot may have jumped through zero (the impulse of
 * phi_ddot), so the mode is read off the state. */
static void set_mode_from_state(swim_sim *sim)
{
    double phi, phi_dot;
    swim_lobe_eval(&sim->rhs.lobe, sim->t, &phi, &phi_dot);
    double theta_dot = sim->y[SWIM_S_H] - sim->rhs.inertia_ratio * phi_dot;
    if (theta_dot != 0.0)
        switch_flap(sim, theta_dot > 0 ? 1.0 : -1.0);
    else /* the servo drives the outer body the other way */
        switch_flap(sim, phi_dot > 0 ? -1.0 : 1.0);
}

static void track_theta(swim_cycle *c, double theta)
{
    if (theta < c->theta_min)
        c->theta_min = theta;
    if (theta > c->theta_max)
        c->theta_max = theta;
}

static swim_status lobe_run(swim_sim *sim, const swim_lobe *lobe,
                                 const swim_observer *obs, swim_cycle *c,
                                 long *steps)
{
    swim_status st;
    sim->rhs.lobe = *lobe;
    set_mode_from_state(sim);
    if (sim->rhs.flow && sim->gust.n &&
        (st = swim_gust_cover(&sim->gust, lobe->t_end * sim->t_unit + 1.0)) != SWIM_OK)
        return st;
    if ((st = swim_ode_restart(&sim->ode, sim->t, sim->y)) != SWIM_OK)
        return st;
    int switches = 0;
    while (sim->ode.t < lobe->t_end) {
        if (++*steps > sim->set.max_steps_per_cycle)
            return SWIM_ERR_MAX_STEPS;
        /* a step of the current or the robot is a breakpoint: the
         * integrator stops at it, and once there (by a step, a flap switch
         * or a lobe's start) the new one holds from a restart */
        double tc = next_break(sim);
        if (tc <= sim->t) {
            take_breaks(sim);
            if ((st = swim_ode_restart(&sim->ode, sim->t, sim->y)) != SWIM_OK)
                return st;
            continue;
        }
        double t_stop = fmin(tc, lobe->t_end);
        if ((st = swim_ode_step(&sim->ode, t_stop)) != SWIM_OK)
            return st;
        double t_switch;
        int found;
        if ((st = find_switch(sim, &found, &t_switch)) != SWIM_OK)
            return st;
        if (found) {
            if (++switches > MAX_SWITCHES_PER_LOBE)
                return SWIM_ERR_CHATTER;
            if ((st = end_at_switch(sim, &t_switch)) != SWIM_OK ||
                (st = emit_samples(sim, t_switch, obs)) != SWIM_OK)
                return st;
            for (int i = 0; i < sim->ode.n; i++)
                sim->y[i] = sim->ode.y[i];
            sim->t = t_switch;
            switch_flap(sim, -sim->rhs.mode);
            sim->counts.events++;
            c->flap_switches++;
            track_theta(c, sim->y[SWIM_S_THETA]);
            if (obs && obs->on_switch) {
                double si[SWIM_S_COUNT];
                to_si(sim, sim->y, si);
                obs->on_switch(obs->user, t_switch * sim->t_unit, si,
                               (int)sim->rhs.mode);
            }
            if (t_switch >= lobe->t_end)
                break;
            if ((st = swim_ode_restart(&sim->ode, sim->t, sim->y)) != SWIM_OK)
                return st;
            continue;
        }
        if ((st = emit_samples(sim, sim->ode.t, obs)) != SWIM_OK)
            return st;
        sim->t = sim->ode.t;
        for (int i = 0; i < sim->ode.n; i++)
            sim->y[i] = sim->ode.y[i];
    }
    sim->t = lobe->t_end;
    track_theta(c, sim->y[SWIM_S_THETA]);
    return SWIM_OK;
}

swim_status swim_sim_cycle(swim_sim *sim, double omega1, double omega2,
                           const swim_observer *obs, swim_cycle *out)
{
    swim_cycle c;
    swim_status st = SWIM_OK;
    long steps = 0;
    double w1 = omega1 * sim->t_unit, w2 = omega2 * sim->t_unit;
    double t0 = sim->t;

    memset(&c, 0, sizeof c);
    c.index = sim->cycle_index;
    c.omega1 = omega1;
    c.omega2 = omega2;
    sim->y[SWIM_S_QTHETA] = 0.0;
    swim_sim_state_si(sim, c.state_start);
    c.t_start = t0 * sim->t_unit;
    c.theta_start = c.theta_min = c.theta_max = sim->y[SWIM_S_THETA];

    for (int half = 0; half < 2 && st == SWIM_OK; half++) {
        swim_lobe lobe = swim_lobe_make(t0, w1, w2, half, sim->amplitude);
        st = lobe_run(sim, &lobe, obs, &c, &steps);
    }
    sim->counts.ode = sim->ode.counts;
    if (st != SWIM_OK)
        return st;
    swim_sim_state_si(sim, c.state_end);
    c.t_end = sim->t * sim->t_unit;
    c.theta_mean = sim->y[SWIM_S_QTHETA] / (sim->t - t0);
    sim->cycle_index++;
    sim->counts.cycles++;
    if (out)
        *out = c;
    if (obs && obs->on_cycle && obs->on_cycle(obs->user, &c))
        return SWIM_ERR_STOPPED;
    return SWIM_OK;
}

swim_status swim_sim_follow(swim_sim *sim, double t_end, double phi0, double rate,
                            const swim_observer *obs)
{
    double te = t_end / sim->t_unit;
    if (!(te > sim->t))
        return SWIM_OK;
    swim_cycle c;
    memset(&c, 0, sizeof c);
    c.theta_min = c.theta_max = sim->y[SWIM_S_THETA];
    long steps = 0;
    swim_lobe ramp = swim_lobe_ramp(sim->t, te, phi0, rate * sim->t_unit);
    swim_status st = lobe_run(sim, &ramp, obs, &c, &steps);
    sim->counts.ode = sim->ode.counts;
    return st;
}

double swim_sim_theta_integral(const swim_sim *sim)
{
    return sim->y[SWIM_S_QTHETA] * sim->t_unit;
}

swim_status swim_sim_gait(swim_sim *sim, const swim_gait *gait,
                          const swim_observer *obs)
{
    for (int i = 0; i < gait->n_segments; i++) {
        const swim_segment *seg = &gait->segment[i];
        for (int k = 0; k < seg->cycles; k++) {
            swim_status st = swim_sim_cycle(sim, seg->omega1, seg->omega2, obs,
                                            NULL);
            if (st != SWIM_OK)
                return st;
        }
    }
    if (obs && obs->on_sample) {
        swim_sample s;
        swim_sim_sample_now(sim, &s);
        obs->on_sample(obs->user, &s);
    }
    return SWIM_OK;
}

void swim_sim_state_si(const swim_sim *sim, double *state)
{
    to_si(sim, sim->y, state);
}

void swim_sim_set_state_si(swim_sim *sim, const double *state)
{
    double v_unit = sim->l_unit / sim->t_unit;
    for (int i = 0; i < SWIM_S_COUNT; i++)
        sim->y[i] = state[i];
    sim->y[SWIM_S_X] /= sim->l_unit;
    sim->y[SWIM_S_Y] /= sim->l_unit;
    sim->y[SWIM_S_H] *= sim->t_unit;
    sim->y[SWIM_S_VX] /= v_unit;
    sim->y[SWIM_S_VY] /= v_unit;
    sim->y[SWIM_S_QTHETA] /= sim->t_unit;
}

double swim_sim_time(const swim_sim *sim)
{
    return sim->t * sim->t_unit;
}

void swim_sim_sample_now(const swim_sim *sim, swim_sample *s)
{
    make_sample(sim, sim->t, sim->y, s);
}
