/* The fleet's reference, its slots and each robot's course
 * (swim_fleet_guide.h). */
#include "swim_fleet_guide.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "swim_cells.h"

#define HORIZON_S 6.0       /* how far ahead a collision is looked for */
#define MARGIN 1.05         /* the separation kept with this margin */
#define MORPH_SHARE 0.3     /* of the top speed: how fast the slots move to a new formation */
#define RAMP_M 0.5          /* the reference slows over this before a waypoint it stops at */
#define RAMP_LEAST 0.2      /* to this share of its speed */
#define GRID_EVERY_S 0.5    /* the neighbours' cells rebuilt this often */
#define EXTRAPOLATE_MAX_S 3.0

struct swim_fleet_guide {
    const swim_fleet_settings *f;
    const swim_waypoints *w;
    int n;
    double sep, speed;
    swim_fleet_speeds sp;
    swim_point path[SWIM_ROUTE_MAX + 1]; /* path[0]: the robots' centroid */
    int n_path;
    int leg;                /* bound for path[leg]; n_path when every waypoint is reached */
    swim_point ref;
    double psi, psi_dot;    /* the formation's heading, rad, and its rate, rad/s */
    double vref_x, vref_y;  /* the reference's velocity, m/s */
    double t;
    int holding;
    double hold_left;
    int formation, changes, transition, done;
    double transition_since, reach;  /* reach: the formation's largest slot radius, m */
    int slot_of[SWIM_FLEET_MAX];
    /* a change: each robot's slot moves in the formation's frame in a
     * straight line from where the robot was to its new slot, all together
     * over morph_time (the assignment's squared distances make these lines
     * keep their distances: Turpin, Michael and Kumar's CAPT) */
    swim_point from[SWIM_FLEET_MAX];
    double morph_time;
    /* the robots as tracked */
    double x[SWIM_FLEET_MAX], y[SWIM_FLEET_MAX], t_seen[SWIM_FLEET_MAX];
    double vx[SWIM_FLEET_MAX], vy[SWIM_FLEET_MAX];
    int moved[SWIM_FLEET_MAX];      /* a velocity is known */
    /* the neighbours' cells, of the robots where they were taken to be */
    swim_cells cells;
    int head[4 * SWIM_FLEET_MAX], next[SWIM_FLEET_MAX];
    long cell_x[SWIM_FLEET_MAX], cell_y[SWIM_FLEET_MAX];
    double grid_t;
    int have_grid;
};

static const swim_formation *formation_of(const swim_fleet_guide *g)
{
    return &g->f->formation[g->formation];
}

/* Where robot i is taken to be at t: its last pose moved on at its
 * velocity (for at most a few seconds). */
static swim_point robot_at(const swim_fleet_guide *g, int i, double t)
{
    double dt = fmin(EXTRAPOLATE_MAX_S, fmax(0, t - g->t_seen[i]));
    if (!g->moved[i])
        dt = 0;
    return (swim_point){g->x[i] + g->vx[i] * dt, g->y[i] + g->vy[i] * dt};
}

/* How far the slots are on their way from the robots to the new
 * formation: 0 at the change, 1 from morph_time on. */
static double morphed(const swim_fleet_guide *g)
{
    return g->morph_time > 0 ? fmin(1, (g->t - g->transition_since) / g->morph_time) : 1;
}

/* Robot i's slot in the formation's frame now. */
static swim_point slot_in_frame(const swim_fleet_guide *g, int i)
{
    swim_point b = formation_of(g)->slot[g->slot_of[i]], a = g->from[i];
    double f = morphed(g);
    return (swim_point){a.x + f * (b.x - a.x), a.y + f * (b.y - a.y)};
}

swim_point swim_fleet_guide_slot(const swim_fleet_guide *g, int i, int *slot)
{
    if (slot)
        *slot = g->slot_of[i];
    return swim_formation_place(g->ref, g->psi, slot_in_frame(g, i));
}

swim_point swim_fleet_guide_reference(const swim_fleet_guide *g, double *heading)
{
    if (heading)
        *heading = g->psi;
    return g->ref;
}

void swim_fleet_guide_state(const swim_fleet_guide *g, swim_fleet_state *s)
{
    s->formation = g->formation;
    s->transition = g->transition;
    s->holding = g->holding;
    s->changes = g->changes;
    s->waypoint = g->leg - 1;
    s->done = g->done;
}

/* Robots to the slots of formation k: each robot's place in the
 * formation's frame now, then the assignment of least total squared
 * distance (which also has the least total distance's lines not crossing,
 * and keeps the lines' distances as the slots move along them). */
static void assign(swim_fleet_guide *g, int k)
{
    const swim_formation *fm = &g->f->formation[k];
    int n = g->n;
    double c = cos(g->psi), s = sin(g->psi), longest = 0;
    for (int i = 0; i < n; i++) { /* the inverse of swim_formation_place */
        swim_point p = robot_at(g, i, g->t);
        double dx = p.x - g->ref.x, dy = p.y - g->ref.y;
        g->from[i] = (swim_point){dx * c + dy * s, -dx * s + dy * c};
    }
    g->formation = k;
    g->reach = 0;
    for (int j = 0; j < n; j++)
        g->reach = fmax(g->reach, hypot(fm->slot[j].x, fm->slot[j].y));
    int to[SWIM_FLEET_MAX];
    if (swim_formation_assign(g->from, fm->slot, n, to) == SWIM_OK)
        memcpy(g->slot_of, to, sizeof(int) * (size_t)n);
    else /* out of memory: in order, as a last resort */
        for (int i = 0; i < n; i++)
            g->slot_of[i] = i;
    for (int i = 0; i < n; i++) {
        swim_point b = fm->slot[g->slot_of[i]];
        longest = fmax(longest, hypot(b.x - g->from[i].x, b.y - g->from[i].y));
    }
    g->morph_time = longest / (MORPH_SHARE * g->sp.top);
    g->transition = 1;
    g->transition_since = g->t;
}

static int formation_index(const swim_fleet_guide *g, const char *name)
{
    const swim_formation *fm = swim_formation_find(g->f, name);
    return fm ? (int)(fm - g->f->formation) : g->formation;
}

swim_fleet_guide *swim_fleet_guide_new(const swim_fleet_settings *f, const swim_waypoints *w,
                                       double separation, double speed,
                                       swim_fleet_speeds speeds)
{
    if (f->n < 1 || w->n < 1 || !w->formation[0][0])
        return NULL;
    swim_fleet_guide *g = calloc(1, sizeof *g);
    if (!g)
        return NULL;
    g->f = f;
    g->w = w;
    g->n = f->n;
    g->sep = separation;
    g->speed = speed;
    g->sp = speeds;
    double cx = 0, cy = 0;
    for (int i = 0; i < g->n; i++) {
        g->x[i] = f->x[i];
        g->y[i] = f->y[i];
        cx += f->x[i] / g->n;
        cy += f->y[i] / g->n;
    }
    g->path[0] = (swim_point){cx, cy};
    for (int k = 0; k < w->n; k++)
        g->path[k + 1] = w->point[k];
    g->n_path = w->n + 1;
    g->leg = 1;
    g->ref = g->path[0];
    double dx = g->path[1].x - cx, dy = g->path[1].y - cy;
    g->psi = hypot(dx, dy) > 1e-9 ? swim_heading_of(dx, dy) : f->heading[0];
    g->formation = formation_index(g, w->formation[0]);
    assign(g, g->formation);
    g->changes = 0;
    g->cells = (swim_cells){separation * MARGIN + 2 * speeds.top * HORIZON_S,
                            swim_cells_buckets(g->n) - 1, g->head, g->next, g->cell_x,
                            g->cell_y, 0};
    return g;
}

void swim_fleet_guide_free(swim_fleet_guide *g)
{
    free(g);
}

void swim_fleet_guide_seen(swim_fleet_guide *g, int i, double t, double x, double y)
{
    if (!(isfinite(x) && isfinite(y))) {
        swim_point p = robot_at(g, i, t); /* lost: where it would be */
        g->x[i] = p.x;
        g->y[i] = p.y;
        g->t_seen[i] = t;
        return;
    }
    double dt = t - g->t_seen[i];
    if (dt > 0.2) {
        double vx = (x - g->x[i]) / dt, vy = (y - g->y[i]) / dt;
        double a = g->moved[i] ? 0.5 : 1; /* a cycle's displacement, lightly smoothed */
        g->vx[i] = (1 - a) * g->vx[i] + a * vx;
        g->vy[i] = (1 - a) * g->vy[i] + a * vy;
        g->moved[i] = 1;
    }
    g->x[i] = x;
    g->y[i] = y;
    g->t_seen[i] = t;
}

/* 1 when every robot, seen since the transition began, is within half
 * the separation of its slot (at the start, before any robot has swum a
 * cycle, the fleet is not yet in formation: it is where it was put). */
static int settled(const swim_fleet_guide *g)
{
    for (int i = 0; i < g->n; i++) {
        if (!(g->t_seen[i] > g->transition_since))
            return 0;
        swim_point s = swim_fleet_guide_slot(g, i, NULL), p = robot_at(g, i, g->t);
        if (hypot(s.x - p.x, s.y - p.y) > 0.5 * g->sep)
            return 0;
    }
    return 1;
}

/* The share of its speed the reference keeps: 1 until the robot furthest
 * behind its slot (along the leg) is half a separation behind, none at
 * two and a half. */
static double pace(const swim_fleet_guide *g, double ux, double uy)
{
    double lag = 0;
    for (int i = 0; i < g->n; i++) {
        swim_point s = swim_fleet_guide_slot(g, i, NULL), p = robot_at(g, i, g->t);
        lag = fmax(lag, (s.x - p.x) * ux + (s.y - p.y) * uy);
    }
    return fmax(0, fmin(1, 1 - (lag - 0.5 * g->sep) / (2 * g->sep)));
}

/* The reference reaches waypoint path[leg]: its formation from now on,
 * its hold. */
static void arrive(swim_fleet_guide *g)
{
    int k = g->leg - 1;
    g->ref = g->path[g->leg];
    if (g->w->formation[k][0]) {
        int next = formation_index(g, g->w->formation[k]);
        if (next != g->formation) {
            assign(g, next);
            g->changes++;
        }
    }
    if (g->w->hold[k] > 0) {
        g->holding = 1;
        g->hold_left = g->w->hold[k];
    }
    g->leg++;
}

/* The reference, the formation's heading and the transition at t. */
static void advance(swim_fleet_guide *g, double t)
{
    double dt = t - g->t;
    if (!(dt > 0) || g->done)
        return;
    g->t = t;
    g->vref_x = g->vref_y = 0;
    double want = g->psi;
    if (g->holding) {
        g->hold_left -= dt;
        if (g->hold_left <= 0)
            g->holding = 0;
    } else if (g->leg < g->n_path) {
        swim_point to = g->path[g->leg];
        double dx = to.x - g->ref.x, dy = to.y - g->ref.y, d = hypot(dx, dy);
        if (d < 1e-9) {
            arrive(g);
        } else {
            /* a waypoint it stops at (a hold, the last): approached slowly,
             * so that the robots arrive in their slots, not past them */
            int stops = g->leg == g->n_path - 1 || g->w->hold[g->leg - 1] > 0;
            double ramp = stops ? fmax(RAMP_LEAST, fmin(1, d / RAMP_M)) : 1;
            double ux = dx / d, uy = dy / d, v = g->speed * ramp * pace(g, ux, uy), step = v * dt;
            want = swim_heading_of(ux, uy);
            if (step >= d) {
                arrive(g);
            } else {
                g->ref.x += ux * step;
                g->ref.y += uy * step;
                g->vref_x = ux * v;
                g->vref_y = uy * v;
            }
        }
    }
    /* the outer slot turning at the reference's speed at most */
    double rate = g->speed / fmax(0.1, g->reach), turn = swim_wrap_angle(want - g->psi);
    double most = rate * dt;
    turn = fmax(-most, fmin(most, turn));
    g->psi = swim_wrap_angle(g->psi + turn);
    g->psi_dot = turn / dt;
    /* a transition lasts while the slots move, then until the robots are
     * in them or settle_time has passed */
    if (g->transition && morphed(g) >= 1 &&
        (t - g->transition_since - g->morph_time >= g->f->settle_time || settled(g)))
        g->transition = 0;
    if (g->leg >= g->n_path && !g->holding && !g->transition)
        g->done = 1;
}

/* ---- the neighbours --------------------------------------------------------- */

static void wanted(const swim_fleet_guide *g, int i, double t, double *vx_out, double *vy_out);

static void build_grid(swim_fleet_guide *g, double t)
{
    double x[SWIM_FLEET_MAX], y[SWIM_FLEET_MAX];
    for (int i = 0; i < g->n; i++) {
        swim_point p = robot_at(g, i, t);
        x[i] = p.x;
        y[i] = p.y;
    }
    swim_cells_fill(&g->cells, x, y, g->n);
    g->grid_t = t;
    g->have_grid = 1;
}

/* How soon (s) two robots at relative position (px, py) closing at (vx,
 * vy) come within r; INFINITY when they do not; 0 when already within and
 * closing. */
static double time_to_within(double px, double py, double vx, double vy, double r)
{
    double pv = px * vx + py * vy, pp = px * px + py * py, vv = vx * vx + vy * vy;
    if (pp < r * r)
        return pv > 0 ? 0 : INFINITY;
    if (pv <= 0 || vv < 1e-18)
        return INFINITY;
    double disc = pv * pv - vv * (pp - r * r);
    if (disc < 0)
        return INFINITY;
    return (pv - sqrt(disc)) / vv;
}

typedef struct {
    int n;
    double px[SWIM_FLEET_MAX], py[SWIM_FLEET_MAX], vx[SWIM_FLEET_MAX], vy[SWIM_FLEET_MAX];
} neighbours;

static void neighbours_of(swim_fleet_guide *g, int i, double t, swim_point at, neighbours *nb)
{
    if (!g->have_grid || t - g->grid_t > GRID_EVERY_S)
        build_grid(g, t);
    int near[SWIM_FLEET_MAX];
    int n = swim_cells_near(&g->cells, at.x, at.y, near, g->n);
    nb->n = 0;
    for (int k = 0; k < n; k++) {
        int j = near[k];
        swim_point p = robot_at(g, j, t);
        if (j == i || hypot(p.x - at.x, p.y - at.y) > g->cells.cell)
            continue;
        nb->px[nb->n] = p.x - at.x;
        nb->py[nb->n] = p.y - at.y;
        /* what the neighbour wants: the formation is every robot's plan,
         * free of the tracker's noise */
        wanted(g, j, t, &nb->vx[nb->n], &nb->vy[nb->n]);
        nb->n++;
    }
}

/* A candidate velocity's cost: its distance from the wanted one, and the
 * collisions it heads for (reciprocal: each of two robots takes half). */
static double candidate_cost(const swim_fleet_guide *g, const neighbours *nb, double vx,
                             double vy, double wx, double wy, double ox, double oy)
{
    double top = g->sp.top, r = g->sep * MARGIN;
    double J = ((vx - wx) * (vx - wx) + (vy - wy) * (vy - wy)) / (top * top);
    for (int k = 0; k < nb->n; k++) {
        double rx = 2 * vx - ox - nb->vx[k], ry = 2 * vy - oy - nb->vy[k];
        double tc = time_to_within(nb->px[k], nb->py[k], rx, ry, r);
        if (tc < HORIZON_S)
            J += 1.0 * (HORIZON_S / fmax(tc, 0.05) - 1);
    }
    return J;
}

/* The velocity over ground robot i takes: the wanted one, or the nearest
 * of the candidates that the neighbours leave it, among those it can swim
 * in the current (c). */
static void avoid(swim_fleet_guide *g, int i, double t, swim_point at, double cx, double cy,
                  double *vx, double *vy)
{
    neighbours nb;
    neighbours_of(g, i, t, at, &nb);
    if (nb.n == 0)
        return;
    double wx = *vx, wy = *vy, ox = wx, oy = wy;
    double best = candidate_cost(g, &nb, wx, wy, wx, wy, ox, oy), bx = wx, by = wy;
    double top = g->sp.top;
    for (int a = 0; a < 24; a++)
        for (int s = 1; s <= 4; s++) {
            double v = top * s / 4, ang = a * M_PI / 12;
            double ux = cx + v * cos(ang), uy = cy + v * sin(ang); /* over ground */
            double J = candidate_cost(g, &nb, ux, uy, wx, wy, ox, oy);
            if (J < best) {
                best = J;
                bx = ux;
                by = uy;
            }
        }
    *vx = bx;
    *vy = by;
}

/* The velocity over ground robot i wants at t, where it is taken to be:
 * its slot's velocity (the reference's, the formation's turn, its way to
 * a new formation) and its gap over pursuit_time. */
static void wanted(const swim_fleet_guide *g, int i, double t, double *vx_out, double *vy_out)
{
    swim_point at = robot_at(g, i, t), slot = swim_fleet_guide_slot(g, i, NULL);
    double rx = slot.x - g->ref.x, ry = slot.y - g->ref.y;
    double vx = g->vref_x - g->psi_dot * ry, vy = g->vref_y + g->psi_dot * rx;
    if (morphed(g) < 1) {
        swim_point b = formation_of(g)->slot[g->slot_of[i]], a = g->from[i];
        double mx = (b.x - a.x) / g->morph_time, my = (b.y - a.y) / g->morph_time;
        vx += mx * cos(g->psi) - my * sin(g->psi);
        vy += mx * sin(g->psi) + my * cos(g->psi);
    }
    double ex = slot.x - at.x, ey = slot.y - at.y, tau = g->f->pursuit_time;
    double px = ex / tau, py = ey / tau, pull = hypot(px, py), most = 0.6 * g->sp.top;
    if (pull > most) {
        px *= most / pull;
        py *= most / pull;
    }
    *vx_out = vx + px;
    *vy_out = vy + py;
}

int swim_fleet_guide_goal(swim_fleet_guide *g, int i, double t, double current_x,
                          double current_y, swim_goal *goal, int *target)
{
    advance(g, t);
    if (g->done)
        return 1;
    double cx = isfinite(current_x) ? current_x : 0, cy = isfinite(current_y) ? current_y : 0;
    swim_point at = robot_at(g, i, t), slot = swim_fleet_guide_slot(g, i, NULL);
    double ex = slot.x - at.x, ey = slot.y - at.y, vx, vy;
    wanted(g, i, t, &vx, &vy);
    avoid(g, i, t, at, cx, cy, &vx, &vy);
    /* through the water, within what the robot can swim: its heading
     * there is the reference (a course nearly still over ground says
     * nothing of where to point, the water does), the line the course's */
    double wx = vx - cx, wy = vy - cy, w = hypot(wx, wy);
    double heading = w > 1e-6 ? swim_heading_of(wx, wy) : swim_heading_of(ex, ey);
    double course = hypot(vx, vy) > 2e-3 ? swim_heading_of(vx, vy) : heading;
    *goal = swim_goal_plain(heading, swim_line_along(at.x, at.y, course));
    goal->crabbed = 1;
    goal->speed = w >= g->sp.top ? 0 : fmax(g->sp.slowest, w);
    *target = g->leg - 1 < g->w->n ? g->leg - 1 : g->w->n - 1;
    return 0;
}
