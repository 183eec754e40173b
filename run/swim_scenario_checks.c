/* What no one part of a scenario can check: the robot's flap arm and
 * angles, a gait against the servo, [plant] over [robot], the course's
 * waypoints against its start, a map against the servo, the trajectory's
 * size; then each part's own checks. A failure is named at the key that
 * gave it, or among several at the one given last. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "swim_scenario_parts.h"

typedef struct {
    swim_scenario *sc;
    const swim_ini *ini;
    swim_error *err;
} checks;

/* The n-th entry (from 0) of a repeatable key, or the last when fewer. */
static const swim_ini_entry *nth_entry(const swim_ini *ini, const char *section,
                                       const char *key, int n)
{
    const swim_ini_entry *found = NULL;
    for (size_t i = 0, k = 0; i < ini->count; i++)
        if (strcmp(ini->entry[i].section, section) == 0 && strcmp(ini->entry[i].key, key) == 0) {
            found = &ini->entry[i];
            if ((int)k++ == n)
                break;
        }
    return found;
}

/* An error about [section] key at the line of e (the file if none). */
static swim_status refuse_at(checks *c, const swim_ini_entry *e, const char *section,
                             const char *key, const char *why)
{
    char where[SWIM_ORIGIN_MAX];
    if (e)
        swim_ini_where(e, where, sizeof where);
    else
        swim_ini_place(c->ini->file ? c->ini->file : "scenario", 0, where, sizeof where);
    swim_error_set(c->err, where, section, key, "%s", why);
    return SWIM_ERR_INVALID;
}

/* An error about [section] key at the line that gave it (the file if none). */
static swim_status refuse(checks *c, const char *section, const char *key, const char *why)
{
    return refuse_at(c, swim_ini_last(c->ini, section, key), section, key, why);
}

/* An error about a constraint between keys: named at the key given last
 * (an override counts as after the file), the others with where they came
 * from (or "default"). keys: n pairs of section, key. */
static swim_status refuse_among(checks *c, const char *const (*keys)[2], int n, const char *why)
{
    const swim_ini_entry *at = NULL;
    int which = 0;
    for (int i = 0; i < n; i++) {
        const swim_ini_entry *e = swim_ini_last(c->ini, keys[i][0], keys[i][1]);
        if (e && (!at || e > at)) {
            at = e;
            which = i;
        }
    }
    char text[600];
    size_t len = (size_t)snprintf(text, sizeof text, "%s (with", why);
    for (int i = 0, first = 1; i < n && len < sizeof text; i++) {
        if (i == which)
            continue;
        const swim_ini_entry *e = swim_ini_last(c->ini, keys[i][0], keys[i][1]);
        char where[SWIM_ORIGIN_MAX + 4] = "(default)";
        if (e) {
            memcpy(where, "at ", 4);
            swim_ini_where(e, where + 3, sizeof where - 3);
        }
        len += (size_t)snprintf(text + len, sizeof text - len, "%s [%s] %s %s",
                                first ? "" : ",", keys[i][0], keys[i][1], where);
        first = 0;
    }
    if (len < sizeof text)
        snprintf(text + len, sizeof text - len, ")");
    return refuse_at(c, at, keys[which][0], keys[which][1], text);
}

/* A part's own checks, named at its section. */
static swim_status check_part(checks *c, const swim_section_part *p, const void *obj)
{
    const char *key;
    char why[300];
    if (swim_section_validate(p, obj, &key, why, sizeof why) == SWIM_OK)
        return SWIM_OK;
    return refuse(c, p->section, key, why);
}

static swim_status check_robot(checks *c, const char *section, swim_robot *r)
{
    /* The lift acts mid-flap (Sec. III): r_f follows L unless given. */
    if (!swim_ini_last(c->ini, "robot", "flap_arm") &&
        !(strcmp(section, "plant") == 0 && swim_ini_last(c->ini, "plant", "flap_arm")))
        r->flap_arm = 0.5 * r->flap_length;
    const char *key;
    char why[300];
    if (swim_robot_validate(r, &key, why, sizeof why) == SWIM_OK)
        return SWIM_OK;
    if (strcmp(key, "flap_open_deg") == 0 && r->flap_location + r->flap_open > M_PI / 2) {
        const char *const pair[2][2] = {{section, "flap_location_deg"}, {section, "flap_open_deg"}};
        return refuse_among(c, pair, 2, why);
    }
    return refuse(c, section, key, why);
}

static swim_status check_gait(checks *c)
{
    swim_scenario *sc = c->sc;
    swim_gait_keys *k = &sc->gait_keys;
    char why[300];
    int seg;
    swim_gait_keys_finish(k, sc->servo.amplitude);
    sc->gait = k->gait;
    sc->gait_given = k->given;
    if (swim_gait_validate(&sc->gait, sc->servo.max_rate, &seg, why, sizeof why) == SWIM_OK) {
        sc->sim.omega_ref = sc->gait.segment[0].omega1;
        return SWIM_OK;
    }
    /* a segment's line names itself; omega1 and omega2 are named with the
     * servo keys they are measured against, at whichever came last */
    if (k->segments)
        return refuse_at(c, nth_entry(c->ini, "gait", "segment", seg), "gait", "segment", why);
    const char *faster = k->omega2 > k->omega1 ? "omega2" : "omega1";
    const char *const keys[3][2] = {{"gait", faster}, {"servo", "max_rate"},
                                    {"servo", "amplitude_deg"}};
    return refuse_among(c, keys, 3, why);
}

/* [plant]'s keys over [robot]'s. */
static swim_status check_plant_keys(checks *c)
{
    swim_scenario *sc = c->sc;
    sc->plant = sc->robot;
    for (size_t i = 0; i < swim_robot_keys.count; i++)
        if (swim_ini_last(c->ini, "plant", swim_robot_keys.key[i].key)) {
            size_t off = swim_robot_keys.key[i].offset;
            *(double *)((char *)&sc->plant + off) = *(double *)((char *)&sc->plant_keys + off);
            sc->plant_differs = 1;
        }
    if (!swim_ini_last(c->ini, "plant", "flap_length")) {
        const char *key;
        char why[300];
        if (swim_robot_validate(&sc->plant, &key, why, sizeof why) == SWIM_OK)
            return SWIM_OK;
        return refuse(c, "plant", key, why);
    }
    return check_robot(c, "plant", &sc->plant);
}

/* [plant] change: the dimensional form's, and each robot it makes one. */
static swim_status check_plant_changes(checks *c)
{
    swim_scenario *sc = c->sc;
    const swim_robot_changes *rc = &sc->plant_changes;
    if (rc->n > 0 && sc->sim.form != SWIM_FORM_DIMENSIONAL)
        return refuse_at(c, nth_entry(c->ini, "plant", "change", 0), "plant", "change",
                         "a robot that changes needs [sim] form = dimensional");
    swim_robot r = sc->plant;
    for (int i = 0; i < rc->n; i++) {
        swim_robot_change_apply(&rc->change[i], &r);
        const char *key;
        char why[300], text[400];
        if (swim_robot_validate(&r, &key, why, sizeof why) == SWIM_OK)
            continue;
        snprintf(text, sizeof text, "the robot it makes from %g s on: %s: %s", rc->change[i].t,
                 key, why);
        return refuse_at(c, nth_entry(c->ini, "plant", "change", i), "plant", "change", text);
    }
    return SWIM_OK;
}

/* [plant]: the keys it names over [robot]'s. */
static swim_status check_plant(checks *c)
{
    swim_status st = check_plant_keys(c);
    return st == SWIM_OK ? check_plant_changes(c) : st;
}

static swim_status check_course(checks *c)
{
    const swim_scenario *sc = c->sc;
    const swim_waypoints *w = &sc->waypoints;
    if (w->n > 0 && sc->plan.n > 0)
        return refuse_at(c, nth_entry(c->ini, "plan", "step", 0), "plan", "step",
                         "give [waypoints] or [plan], not both");
    /* A waypoint on the start (or on the one before) makes a leg of no
     * length and no direction. */
    for (int i = 0; i < w->n; i++) {
        swim_point prev = i ? w->point[i - 1] : (swim_point){sc->initial.x, sc->initial.y};
        if (hypot(w->point[i].x - prev.x, w->point[i].y - prev.y) < 1e-9) {
            char why[100];
            snprintf(why, sizeof why, "waypoint %d is on the %s", i + 1,
                     i ? "waypoint before it" : "start point");
            return refuse_at(c, nth_entry(c->ini, "waypoints", "wp", i), "waypoints", "wp", why);
        }
    }
    return SWIM_OK;
}

static swim_status check_map(checks *c)
{
    swim_map_grid *g = &c->sc->map_grid;
    const char *key;
    char why[300];
    /* The map spans the servo's whole range unless told otherwise. */
    swim_map_grid_for_servo(g, &c->sc->servo);
    if (swim_map_grid_validate(g, &key, why, sizeof why) == SWIM_OK)
        return SWIM_OK;
    /* omega_min against the servo's limit: the key given is omega_min */
    if (strcmp(key, "omega_max") == 0 && !swim_ini_last(c->ini, "map", "omega_max"))
        key = "omega_min";
    return refuse(c, "map", key, why);
}

/* Every controller kind's settings, named at the section of their part. */
static swim_status check_kinds(checks *c)
{
    for (int k = 0; k < SWIM_CTRL_KINDS; k++) {
        const swim_controller_type *t = swim_controller_types[k];
        const char *section, *key;
        char why[300];
        if (t->settings_size &&
            swim_ctrl_settings_validate(t, swim_ctrl_settings_get(&c->sc->ctrl, t), &section,
                                        &key, why, sizeof why) != SWIM_OK)
            return refuse(c, section, key, why);
    }
    c->sc->controller = c->sc->kind->controller;
    return SWIM_OK;
}

/* The trajectory the scenario would write (about 160 bytes a row, a row
 * every sample_dt over the gait, or over max_time for a course) within
 * [sim] max_output_mb: a sample_dt of 1e-5 s over a long run is terabytes. */
static swim_status check_output_size(checks *c)
{
    const swim_scenario *sc = c->sc;
    double gait_s = 0,
           course_s = sc->waypoints.n > 0 || sc->plan.n > 0 ? sc->run.max_time : 0;
    for (int i = 0; i < sc->gait.n_segments; i++)
        gait_s += sc->gait.segment[i].cycles *
                  swim_gait_period(sc->gait.segment[i].omega1, sc->gait.segment[i].omega2);
    double seconds = fmax(gait_s, course_s), mb = seconds / sc->sim.sample_dt * 160 / 1e6;
    if (!(sc->sim.sample_dt > 0) || mb <= sc->sim.max_output_mb)
        return SWIM_OK;
    char why[300];
    snprintf(why, sizeof why, "a row every %g s over %.4g s of swimming is about %.3g MB of "
             "trajectory, above [sim] max_output_mb = %g", sc->sim.sample_dt, seconds, mb,
             sc->sim.max_output_mb);
    const char *const keys[3][2] = {
        {"sim", "sample_dt"},
        {"sim", "max_output_mb"},
        {course_s >= gait_s ? "run" : "gait",
         course_s >= gait_s ? "max_time" : sc->gait_keys.segments ? "segment" : "cycles"}};
    return refuse_among(c, keys, 3, why);
}

/* The parts the checks above have seen to already. */
static int checked_above(const swim_section_part *p)
{
    return p == &swim_robot_part || p == &swim_gait_part || p == &swim_map_grid_part ||
           !strcmp(p->section, "plant");
}

swim_status swim_scenario_check(swim_scenario *sc, const swim_ini *ini, swim_error *err)
{
    checks c = {sc, ini, err};
    sc->sim.water.seed = (unsigned long long)sc->sensor.seed; /* the gust's, with the sensor's */
    swim_status st;
    if ((st = check_robot(&c, "robot", &sc->robot)) != SWIM_OK ||
        (st = check_part(&c, &swim_servo_part, &sc->servo)) != SWIM_OK ||
        (st = check_gait(&c)) != SWIM_OK || (st = check_plant(&c)) != SWIM_OK ||
        (st = check_course(&c)) != SWIM_OK || (st = check_map(&c)) != SWIM_OK ||
        (st = check_kinds(&c)) != SWIM_OK)
        return st;
    for (size_t i = 0; i < swim_scenario_n_parts; i++) {
        const swim_bound_part *b = &swim_scenario_parts[i];
        if (!checked_above(b->part) &&
            (st = check_part(&c, b->part, (const char *)sc + b->offset)) != SWIM_OK)
            return st;
    }
    return check_output_size(&c);
}
