/* The MPC's cost along the horizon and its exact gradient (forward mode). */
#include <math.h>
#include <string.h>

#include "swim_mpc_private.h"

/* The heading that holds course r against the current across it, given
 * the speed through the water: r - asin(c_left / v), kept within 70 deg. */
static double with_crab(double r, const swim_estimate *e, double v)
{
    double c_left = -e->current_x * cos(r) - e->current_y * sin(r);
    double q = v > 0 ? c_left / v : 0;
    return r - asin(fmax(-0.94, fmin(0.94, q)));
}

/* The legs of the horizon. Each cycle pursues the leg the route will be
 * on when it starts: the switches are scheduled from the distance left to
 * each switch (the acceptance circle or the finish line, whichever comes
 * first; a whole leg less the radius for the legs ahead) at the estimated
 * speed over ground along the leg, cruising, one cycle late. The schedule
 * does not depend on the gaits being optimised, so the cost stays smooth
 * and no gait can earn the next leg's cost early or avoid it. A turn
 * begun before the switch costs progress, which a slow leg cannot afford
 * (against a strong current, turning early sweeps the robot away from the
 * waypoint for good): the horizon does not look past a leg swum at less
 * than half the speed through the water. Nor past a reversal (a turn
 * sharper than preview_max_turn): the robot cannot land on the new leg
 * whatever it does, it must swing out by twice its turning radius, and
 * anticipating the swing costs cross-track on the leg it leaves (measured
 * on out_and_back: 32 -> 34 mm). */

/* Bisection: the map's straight speed rises with the frequency up to the
 * cruise gait (the fastest). */
double swim_mpc_straight_gait(const swim_mpc *m, double speed)
{
    double lo = m->lo, hi = m->table->cruise;
    if (speed <= swim_map_straight_speed(m->map, lo))
        return lo;
    if (speed >= swim_map_straight_speed(m->map, hi))
        return hi;
    for (int i = 0; i < 40 && hi - lo > 1e-6; i++) {
        double mid = 0.5 * (lo + hi);
        if (swim_map_straight_speed(m->map, mid) < speed)
            lo = mid;
        else
            hi = mid;
    }
    return 0.5 * (lo + hi);
}

static double over_ground(const swim_estimate *e, const swim_line *l, double v)
{
    return v + e->current_x * l->ux + e->current_y * l->uy;
}

typedef struct path_state path_state;
static void predict_cycle(const swim_mpc *m, const swim_mpc_problem *p, const double *u, int k,
                          path_state *ps, double *J, double *grad);
static void start_after(const swim_mpc *m, swim_mpc_problem *p, const double *pending);

void swim_mpc_problem_of(const swim_mpc *m, const swim_goal *goal, const double *pending,
                         swim_mpc_problem *p)
{
    const swim_estimate *e = &m->belief.est;
    double v = e->speed_scale * m->table->top_speed;
    p->cruise = m->table->cruise;
    p->w_time = m->set.w_time;
    if (goal->speed > 0 && goal->speed < v) {
        p->w_time = 0; /* a quicker cycle is not the aim */
        p->cruise = swim_mpc_straight_gait(m, goal->speed / e->speed_scale);
        v = goal->speed;
    }
    double period = p->period = swim_gait_period(p->cruise, p->cruise);
    p->ref[0] = goal->crabbed ? goal->heading_ref : with_crab(goal->heading_ref, e, v);
    p->line[0] = goal->leg;
    int legs = 1;
    for (int j = 1; m->set.preview && isfinite(goal->distance) && j <= goal->n_ahead; j++) {
        const swim_line *a = &p->line[j - 1], *b = &goal->ahead[j - 1];
        if (a->ux * b->ux + a->uy * b->uy < cos(m->set.preview_max_turn))
            break;
        p->line[j] = *b;
        p->ref[j] = with_crab(swim_heading_of(b->ux, b->uy), e, v);
        legs = j + 1;
    }
    start_after(m, p, pending);
    double distance = pending ? hypot(goal->waypoint.x - p->x, goal->waypoint.y - p->y)
                              : goal->distance;
    double left = swim_goal_left(goal, p->x, p->y, distance);
    int leg = 0;
    /* after a pending cycle the robot may start the horizon where the
     * course will have switched (within the circle, or past the line): the
     * next leg then, as the course will say at that boundary */
    if (pending && legs > 1 && left <= 0) {
        leg = 1;
        left = fmax(0, goal->ahead_length[0] - goal->accept_radius);
    }
    left = fmax(0, left);
    double reached = 0; /* distance swum by the start of cycle k */
    for (int k = 0; k < m->set.horizon; k++) {
        double speed = over_ground(e, &p->line[leg], v);
        while (leg + 1 < legs && reached >= left + speed * period && speed >= 0.5 * v) {
            leg++;
            left += fmax(0, goal->ahead_length[leg - 1] - goal->accept_radius);
            speed = over_ground(e, &p->line[leg], v);
        }
        p->leg_of[k] = leg;
        reached += fmax(0, speed) * period;
    }
}

/* rho(c) = c^2 d^2 / (c^2 + d^2) and its derivative (d = 0: c^2). */
static double saturated(double c, double d, double *slope)
{
    if (d <= 0) {
        *slope = 2 * c;
        return c * c;
    }
    double c2 = c * c, d2 = d * d, q = c2 + d2;
    *slope = 2 * c * d2 * d2 / (q * q);
    return c2 * d2 / q;
}

/* The predicted state at a cycle start and its derivatives with respect
 * to every variable (only those of earlier cycles are nonzero). */
struct path_state {
    double th, h0, x, y;    /* theta at the start (measured frame), h, position */
    double dth[SWIM_MPC_N], dh0[SWIM_MPC_N], dx[SWIM_MPC_N], dy[SWIM_MPC_N];
};

/* The terms of cycle k that do not depend on the prediction: leaving the
 * cruise gait, changing gait, effort, time (and their gradient). */
static double gait_terms(const swim_mpc *m, const swim_mpc_problem *p, const double *u, int k,
                         double p1, double p2, double *grad)
{
    const swim_mpc_settings *s = &m->set;
    double cruise = p->cruise, c2 = cruise * cruise;
    double w1 = u[2 * k], w2 = u[2 * k + 1];
    double a1 = w1 - cruise, a2 = w2 - cruise, b1 = w1 - p1, b2 = w2 - p2;
    double eff = swim_gait_cycle_effort(m->map->amplitude, w1, w2) / m->effort_cruise;
    double per = swim_gait_period(w1, w2) / p->period;
    if (grad) {
        /* d effort / d omega: the same for both omegas and every cycle */
        double de = swim_gait_cycle_effort(m->map->amplitude, 1, 0) / m->effort_cruise;
        double dp1 = -M_PI / (w1 * w1) / p->period;
        double dp2 = -M_PI / (w2 * w2) / p->period;
        grad[2 * k] += 2 * s->w_cruise * a1 / c2 + 2 * s->w_change * b1 / c2 +
                       s->w_effort * de + p->w_time * dp1;
        grad[2 * k + 1] += 2 * s->w_cruise * a2 / c2 + 2 * s->w_change * b2 / c2 +
                           s->w_effort * de + p->w_time * dp2;
        if (k > 0) { /* the change term also pulls on the cycle before */
            grad[2 * k - 2] -= 2 * s->w_change * b1 / c2;
            grad[2 * k - 1] -= 2 * s->w_change * b2 / c2;
        }
    }
    return s->w_cruise * (a1 * a1 + a2 * a2) / c2 + s->w_change * (b1 * b1 + b2 * b2) / c2 +
           s->w_effort * eff + p->w_time * per;
}

/* One predicted cycle from ps with gait (w1, w2) = u[2k..2k+1]: its
 * tracking terms (heading and cross-track, for the leg scheduled) into *J
 * and grad, and ps advanced to the next cycle's start. */
static void predict_cycle(const swim_mpc *m, const swim_mpc_problem *p, const double *u, int k,
                          path_state *ps, double *J, double *grad)
{
    const swim_mpc_settings *s = &m->set;
    const swim_estimate *e = &m->belief.est;
    double w1 = u[2 * k], w2 = u[2 * k + 1];
    double v[SWIM_TR_NFIELDS], g1[SWIM_TR_NFIELDS], g2[SWIM_TR_NFIELDS], gh[SWIM_TR_NFIELDS];
    swim_map_transient_all(m->map, w1, w2, ps->h0, v, grad ? g1 : NULL, grad ? g2 : NULL,
                           grad ? gh : NULL);
    double ht = ps->th + e->turn_scale * v[SWIM_TR_OFFSET] - e->heading_bias;
    double f = v[SWIM_TR_DFORWARD], l = v[SWIM_TR_DLATERAL], ks = e->speed_scale;
    double sn = sin(ht), cs = cos(ht), T = swim_gait_period(w1, w2);
    /* the current at the cycle's start: the estimate's, moved along its
     * gradient from where the horizon starts */
    const double *G = e->gradient;
    double rx = ps->x - m->belief.start.x, ry = ps->y - m->belief.start.y;
    double cx = e->current_x + G[0] * rx + G[1] * ry, cy = e->current_y + G[2] * rx + G[3] * ry;
    double x1 = ps->x + ks * (-sn * f + cs * l) + T * cx;
    double y1 = ps->y + ks * (cs * f + sn * l) + T * cy;
    const swim_line *line = &p->line[p->leg_of[k]];
    double err = swim_wrap_angle(ht - p->ref[p->leg_of[k]]), slope;
    double cross = swim_cross_track(line, x1, y1);
    *J += s->w_heading * err * err + s->w_cross * saturated(cross, s->cross_saturation, &slope);
    int last = grad ? 2 * k + 1 : -1;
    for (int q = 0; q <= last; q++) {
        double own1 = q == 2 * k, own2 = q == 2 * k + 1;
        double dvar[SWIM_TR_NFIELDS];
        for (int fi = 0; fi < SWIM_TR_NFIELDS; fi++)
            dvar[fi] = gh[fi] * ps->dh0[q] + own1 * g1[fi] + own2 * g2[fi];
        double dht = ps->dth[q] + e->turn_scale * dvar[SWIM_TR_OFFSET];
        double df = dvar[SWIM_TR_DFORWARD], dl = dvar[SWIM_TR_DLATERAL];
        double dT = own1 * (-M_PI / (w1 * w1)) + own2 * (-M_PI / (w2 * w2));
        double dx1 = ps->dx[q] + ks * ((-cs * f - sn * l) * dht - sn * df + cs * dl) + dT * cx +
                     T * (G[0] * ps->dx[q] + G[1] * ps->dy[q]);
        double dy1 = ps->dy[q] + ks * ((-sn * f + cs * l) * dht + cs * df + sn * dl) + dT * cy +
                     T * (G[2] * ps->dx[q] + G[3] * ps->dy[q]);
        double dc = -dx1 * line->uy + dy1 * line->ux;
        grad[q] += 2 * s->w_heading * err * dht + s->w_cross * slope * dc;
        ps->dth[q] += e->turn_scale * dvar[SWIM_TR_DTHETA];
        ps->dh0[q] = dvar[SWIM_TR_HEND];
        ps->dx[q] = dx1;
        ps->dy[q] = dy1;
    }
    ps->th += e->turn_scale * v[SWIM_TR_DTHETA] + e->turn_offset;
    ps->h0 = v[SWIM_TR_HEND];
    ps->x = x1;
    ps->y = y1;
}

/* The horizon's start: the belief's next start, or that start swum on
 * through the pending cycle (on the map, with the estimates, as every
 * cycle of the horizon is), the gait before the horizon the pending one. */
static void start_after(const swim_mpc *m, swim_mpc_problem *p, const double *pending)
{
    path_state ps;
    memset(&ps, 0, sizeof ps);
    ps.th = m->belief.start.theta_start;
    ps.h0 = m->belief.start.h0;
    ps.x = m->belief.start.x;
    ps.y = m->belief.start.y;
    double cruise = m->table->cruise;
    p->p1 = m->have_prev ? m->prev1 : cruise;
    p->p2 = m->have_prev ? m->prev2 : cruise;
    if (pending) {
        double unused = 0;
        p->leg_of[0] = 0; /* its cost is nobody's: only the state moves on */
        predict_cycle(m, p, pending, 0, &ps, &unused, NULL);
        p->p1 = pending[0];
        p->p2 = pending[1];
    }
    p->th = ps.th;
    p->h0 = ps.h0;
    p->x = ps.x;
    p->y = ps.y;
}

double swim_mpc_problem_cost(const swim_mpc *m, const swim_mpc_problem *p, const double *u,
                             double *grad)
{
    int n = m->n, N = m->set.horizon;
    path_state ps;
    memset(&ps, 0, sizeof ps);
    ps.th = p->th;
    ps.h0 = p->h0;
    ps.x = p->x;
    ps.y = p->y;
    double p1 = p->p1, p2 = p->p2;
    double J = 0;
    if (grad)
        memset(grad, 0, sizeof(double) * n);
    for (int k = 0; k < N; k++) {
        predict_cycle(m, p, u, k, &ps, &J, grad);
        J += gait_terms(m, p, u, k, p1, p2, grad);
        p1 = u[2 * k];
        p2 = u[2 * k + 1];
    }
    return J;
}

double swim_mpc_cost(swim_mpc *m, const swim_goal *goal, const double *u, double *grad)
{
    swim_mpc_problem p;
    swim_mpc_problem_of(m, goal, NULL, &p);
    return swim_mpc_problem_cost(m, &p, u, grad);
}
