/* Waypoints and line-of-sight guidance: legs, switching, the reference heading. */
#include "swim_route.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "swim_number.h"

void swim_route_settings_default(swim_route_settings *s)
{
    s->acceptance_radius = 0.1;
    s->lookahead = 0.3;
    s->integral_gain = 0.0;
}

#define ROUTE(f) offsetof(swim_route_settings, f)
static const swim_key route_keys[] = {
    SWIM_KEY_R("acceptance_radius", ROUTE(acceptance_radius), 1.0, 1e-3, 1e4, 0,
               "m", "a waypoint is reached within it"),
    SWIM_KEY_R("lookahead", ROUTE(lookahead), 1.0, 1e-3, 1e4, 0, "m", "line-of-sight lookahead"),
    SWIM_KEY_R("integral_gain", ROUTE(integral_gain), 1.0, 0, 100, 0,
               "1/m", "integral line of sight, 1/m (0: plain LOS)"),
};
const swim_key_table swim_route_keys = SWIM_KEY_TABLE(route_keys);

swim_status swim_route_settings_validate(const swim_route_settings *s, const char **bad_key,
                                         char *why, size_t size)
{
    return swim_keys_validate(&swim_route_keys, s, bad_key, why, size);
}

swim_status swim_route_init(swim_route *r, const swim_route_settings *s, swim_point start,
                            const swim_point *wp, int n)
{
    if (n < 1 || n > SWIM_ROUTE_MAX)
        return SWIM_ERR_INVALID;
    r->set = *s;
    r->wp[0] = start;
    for (int i = 0; i < n; i++)
        r->wp[i + 1] = wp[i];
    r->n = n;
    r->leg = 1;
    r->integral = 0;
    r->integral_held = 0;
    for (int i = 0; i < n; i++)
        r->miss[i] = INFINITY;
    return SWIM_OK;
}

double swim_route_worst_miss(const swim_route *r)
{
    double w = 0;
    for (int i = 0; i < swim_route_reached(r); i++)
        w = fmax(w, r->miss[i]);
    return w;
}

int swim_route_done(const swim_route *r)
{
    return r->leg > r->n;
}

int swim_route_reached(const swim_route *r)
{
    return r->leg - 1;
}

int swim_route_target(const swim_route *r)
{
    return (r->leg > r->n ? r->n : r->leg) - 1;
}

void swim_route_leg(const swim_route *r, swim_point *from, swim_point *to)
{
    int leg = r->leg > r->n ? r->n : r->leg;
    *from = r->wp[leg - 1];
    *to = r->wp[leg];
}

/* Unit vector of the current leg; a zero-length leg points nowhere in
 * particular, so it takes +y. */
static void leg_frame(const swim_route *r, swim_point *a, double *ux, double *uy,
                      double *len)
{
    swim_point b;
    swim_route_leg(r, a, &b);
    double dx = b.x - a->x, dy = b.y - a->y;
    *len = hypot(dx, dy);
    if (*len > 0) {
        *ux = dx / *len;
        *uy = dy / *len;
    } else {
        *ux = 0;
        *uy = 1;
    }
}

void swim_route_errors(const swim_route *r, swim_point p, double *cross, double *along)
{
    swim_point a;
    double ux, uy, len;
    leg_frame(r, &a, &ux, &uy, &len);
    swim_line line = {a.x, a.y, ux, uy};
    *along = (p.x - a.x) * ux + (p.y - a.y) * uy;
    *cross = swim_cross_track(&line, p.x, p.y); /* left of the direction of travel: + */
}

void swim_route_hold_integral(swim_route *r, int held)
{
    r->integral_held = held;
    if (held)
        r->integral = 0;
}

int swim_route_update(swim_route *r, swim_point p)
{
    int passed = 0;
    while (!swim_route_done(r)) {
        swim_point a = r->wp[r->leg - 1], b = r->wp[r->leg];
        double dx = b.x - a.x, dy = b.y - a.y;
        double to_b = hypot(p.x - b.x, p.y - b.y);
        r->miss[r->leg - 1] = fmin(r->miss[r->leg - 1], to_b);
        /* past the finish line: the projection beyond b */
        int past = (p.x - b.x) * dx + (p.y - b.y) * dy > 0;
        if (to_b > r->set.acceptance_radius && !past)
            break;
        r->passed_at[r->leg - 1] = p;
        r->leg++;
        r->integral = 0;
        passed++;
    }
    return passed;
}

double swim_route_reference(swim_route *r, swim_point p)
{
    swim_point a;
    double ux, uy, len;
    leg_frame(r, &a, &ux, &uy, &len);
    double leg_heading = swim_heading_of(ux, uy);
    if (swim_route_done(r))
        return leg_heading;
    double cross, along;
    swim_route_errors(r, p, &cross, &along);
    double lookahead = r->set.lookahead;
    double e = cross + r->set.integral_gain * r->integral;
    if (r->set.integral_gain > 0 && !r->integral_held) {
        /* anti-windup: the integral alone never asks for more than 45 deg */
        r->integral += cross;
        double cap = lookahead / r->set.integral_gain;
        r->integral = fmax(-cap, fmin(cap, r->integral));
    }
    /* cross > 0 (left of the leg) asks for a turn to the right, which is a
     * negative change of theta */
    return swim_wrap_angle(leg_heading - atan2(e, lookahead));
}

void swim_route_goal(swim_route *r, swim_point p, swim_goal *goal)
{
    swim_point a, b;
    swim_route_leg(r, &a, &b);
    double len = hypot(b.x - a.x, b.y - a.y);
    goal->heading_ref = swim_route_reference(r, p);
    goal->leg = (swim_line){a.x, a.y, (b.x - a.x) / len, (b.y - a.y) / len};
    goal->waypoint = b;
    goal->accept_radius = r->set.acceptance_radius;
    goal->distance = hypot(p.x - b.x, p.y - b.y);
    goal->n_ahead = 0;
    goal->speed = 0; /* the cruise gait */
    goal->crabbed = 0;
    for (int leg = r->leg + 1; !swim_route_done(r) && leg <= r->n && goal->n_ahead < SWIM_GOAL_AHEAD;
         leg++) {
        swim_point from = r->wp[leg - 1], to = r->wp[leg];
        double ln = hypot(to.x - from.x, to.y - from.y);
        goal->ahead[goal->n_ahead] = (swim_line){from.x, from.y, (to.x - from.x) / ln,
                                                 (to.y - from.y) / ln};
        goal->ahead_length[goal->n_ahead++] = ln;
    }
}

double swim_route_length(const swim_route *r)
{
    double s = 0;
    for (int i = 1; i <= r->n; i++)
        s += hypot(r->wp[i].x - r->wp[i - 1].x, r->wp[i].y - r->wp[i - 1].y);
    return s;
}

/* ---- [waypoints] -------------------------------------------------------- */

static void waypoints_default(void *obj)
{
    swim_waypoints *w = obj;
    swim_route_settings_default(&w->settings);
    w->n = 0;
    w->n_named = 0;
}

static swim_status waypoints_ok(const void *obj, const char **bad_key, char *why, size_t size)
{
    return swim_route_settings_validate(&((const swim_waypoints *)obj)->settings, bad_key, why,
                                        size);
}

int swim_route_is_name(const char *s, size_t n)
{
    if (n == 0 || n >= SWIM_NAME_MAX || !isalpha((unsigned char)s[0]))
        return 0;
    for (size_t i = 0; i < n; i++)
        if (!isalnum((unsigned char)s[i]) && s[i] != '_' && s[i] != '-')
            return 0;
    return 1;
}

/* After x y: an optional formation name and an optional hold=T (s);
 * value is the whole, for the message. */
static swim_status wp_extras(swim_waypoints *w, const char *value, const char *rest, char *why,
                             size_t size)
{
    int k = w->n;
    w->formation[k][0] = '\0';
    w->hold[k] = 0;
    while (*rest) {
        while (*rest == ' ' || *rest == '\t')
            rest++;
        size_t n = strcspn(rest, " \t");
        if (n == 0)
            break;
        if (strncmp(rest, "hold=", 5) == 0) {
            char num[64];
            double t;
            snprintf(num, sizeof num, "%.*s", (int)(n - 5 < 63 ? n - 5 : 63), rest + 5);
            if (!swim_parse_double(num, &t) || !(t >= 0 && t <= 1e6)) {
                snprintf(why, size, "hold=%s is not a time in [0, 1e6] s", num);
                return SWIM_ERR_INVALID;
            }
            w->hold[k] = t;
        } else if (swim_route_is_name(rest, n) && !w->formation[k][0]) {
            snprintf(w->formation[k], SWIM_NAME_MAX, "%.*s", (int)n, rest);
        } else {
            snprintf(why, size, "'%.80s' is not 'x y' (two finite numbers, m), nor a fleet's "
                     "'x y NAME hold=T': '%.*s' is neither a formation's name (letters, digits, "
                     "_ and -; one) nor hold=T", value, (int)(n < 60 ? n : 60), rest);
            return SWIM_ERR_INVALID;
        }
        rest += n;
    }
    w->n_named += w->formation[k][0] || w->hold[k] > 0;
    return SWIM_OK;
}

static swim_status wp_key(void *obj, const swim_ini_entry *e, char *why, size_t size)
{
    swim_waypoints *w = obj;
    double v[2];
    /* the two numbers, then what a fleet's waypoint may add */
    char head[128];
    const char *p = e->value;
    for (int f = 0; f < 2; f++) {
        while (*p == ' ' || *p == '\t')
            p++;
        p += strcspn(p, " \t");
    }
    snprintf(head, sizeof head, "%.*s", (int)(p - e->value < 127 ? p - e->value : 127), e->value);
    if (swim_parse_doubles(head, ' ', v, 2) != 2) {
        snprintf(why, size, "'%s' is not 'x y' (two finite numbers, m)", e->value);
        return SWIM_ERR_INVALID;
    }
    if (fabs(v[0]) > 1e5 || fabs(v[1]) > 1e5) {
        snprintf(why, size, "'%s' is farther than 1e5 m", e->value);
        return SWIM_ERR_INVALID;
    }
    if (w->n >= SWIM_ROUTE_MAX) {
        snprintf(why, size, "more than %d waypoints", SWIM_ROUTE_MAX);
        return SWIM_ERR_INVALID;
    }
    if (wp_extras(w, e->value, p, why, size) != SWIM_OK)
        return SWIM_ERR_INVALID;
    w->line[w->n] = e->line;
    w->point[w->n++] = (swim_point){v[0], v[1]};
    return SWIM_OK;
}

static const swim_custom_key waypoint_custom[] = {
    {"wp", wp_key, "X Y [NAME] [hold=T]", "m, s", "",
     "repeatable, in order: a waypoint; a fleet's (swim fleet) may name the formation taken "
     "from it on and a time to hold station there", 1}};

/* the route's keys serve: its settings are the first field */
_Static_assert(offsetof(swim_waypoints, settings) == 0, "the route keys' offsets");
const swim_section_part swim_waypoints_part = {"waypoints", &swim_route_keys,
                                               SWIM_CUSTOM_KEYS(waypoint_custom),
                                               waypoints_default, waypoints_ok};
