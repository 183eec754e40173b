#include "swim_scenario.h"

#include <errno.h>
#include <stdarg.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define DEG (M_PI / 180.0)

int swim_parse_double(const char *s, double *out)
{
    char *end;
    while (*s == ' ' || *s == '\t')
        s++;
    if (*s == '\0')
        return 0;
    errno = 0;
    double v = strtod(s, &end);
    while (*end == ' ' || *end == '\t')
        end++;
    if (*end != '\0' || end == s || !isfinite(v) || errno == ERANGE)
        return 0;
    *out = v;
    return 1;
}

int swim_parse_int(const char *s, long min, long max, long *out)
{
    char *end;
    while (*s == ' ' || *s == '\t')
        s++;
    if (*s == '\0')
        return 0;
    errno = 0;
    long v = strtol(s, &end, 10);
    while (*end == ' ' || *end == '\t')
        end++;
    if (*end != '\0' || end == s || errno == ERANGE || v < min || v > max)
        return 0;
    *out = v;
    return 1;
}

int swim_scenario_key_repeatable(const char *section, const char *key)
{
    return (strcmp(section, "gait") == 0 && strcmp(key, "segment") == 0) ||
           (strcmp(section, "waypoints") == 0 && strcmp(key, "wp") == 0) ||
           (strcmp(section, "plan") == 0 && strcmp(key, "step") == 0);
}

/* ---- per-section interpretation ---------------------------------------- */

typedef struct {
    swim_scenario *sc;
    const swim_ini *ini;
    swim_error *err;
    int gait_plain_keys;    /* omega1/omega2/cycles given */
    int gait_segments;      /* segment lines given */
    double omega1, omega2;
    long cycles;
    int flap_arm_given;
    int omega_max_given;
    /* [plant]: the keys it sets, in a robot of its own, merged at the end */
    swim_robot plant_delta;
    int plant_set[32];
    int plant_flap_arm_given, plant_flap_length_given;
    const swim_ini_entry *waypoint_line[SWIM_ROUTE_MAX];
    const swim_ini_entry *plan_line;
} interp;

__attribute__((format(printf, 3, 4)))
static swim_status bad(interp *in, const swim_ini_entry *e, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    swim_error_vset(in->err, e->origin, e->section, e->key, fmt, ap);
    va_end(ap);
    return SWIM_ERR_INVALID;
}

static swim_status number(interp *in, const swim_ini_entry *e, double *v)
{
    if (!swim_parse_double(e->value, v))
        return bad(in, e, "'%s' is not a finite number", e->value);
    return SWIM_OK;
}

/* A key of a swim_param_desc table: parse, range-check, store in SI. */
static swim_status described(interp *in, const swim_ini_entry *e,
                             const swim_param_desc *d, void *obj)
{
    double v;
    swim_status st = number(in, e, &v);
    if (st != SWIM_OK)
        return st;
    char why[256];
    if (swim_param_check(d, v, why, sizeof why) != SWIM_OK)
        return bad(in, e, "%s", why);
    *(double *)((char *)obj + d->offset) = v * d->to_si;
    return SWIM_OK;
}

static swim_status unknown_key(interp *in, const swim_ini_entry *e,
                               const char *known)
{
    return bad(in, e, "unknown key (known: %s)", known);
}

static void list_keys(const swim_param_desc *t, size_t n, const char *extra,
                      char *buf, size_t size)
{
    size_t k = (size_t)snprintf(buf, size, "%s", extra);
    for (size_t i = 0; i < n && k < size; i++)
        k += (size_t)snprintf(buf + k, size - k, "%s%s", k ? ", " : "", t[i].key);
}

static swim_status robot_key(interp *in, const swim_ini_entry *e)
{
    if (strcmp(e->key, "preset") == 0)
        return SWIM_OK; /* applied first, see apply_preset */
    const swim_param_desc *d =
        swim_param_find(swim_robot_params, swim_robot_param_count, e->key);
    if (d && strcmp(e->key, "flap_arm") == 0)
        in->flap_arm_given = 1;
    if (d)
        return described(in, e, d, &in->sc->robot);
    char known[600];
    list_keys(swim_robot_params, swim_robot_param_count, "preset", known,
              sizeof known);
    return unknown_key(in, e, known);
}

static swim_status servo_key(interp *in, const swim_ini_entry *e)
{
    const swim_param_desc *d =
        swim_param_find(swim_servo_params, swim_servo_param_count, e->key);
    if (d)
        return described(in, e, d, &in->sc->servo);
    char known[200];
    list_keys(swim_servo_params, swim_servo_param_count, "", known, sizeof known);
    return unknown_key(in, e, known);
}

static swim_status omega(interp *in, const swim_ini_entry *e, double *w)
{
    swim_status st = number(in, e, w);
    if (st == SWIM_OK && !(*w > 0 && *w <= 1000))
        return bad(in, e, "%s rad/s is out of range: need > 0 and <= 1000",
                   e->value);
    return st;
}

/* A whole number in lo..hi into *out. */
static swim_status whole(interp *in, const swim_ini_entry *e, long lo, long hi, long *out)
{
    if (!swim_parse_int(e->value, lo, hi, out))
        return bad(in, e, "'%s' is not a whole number in %ld..%ld", e->value, lo, hi);
    return SWIM_OK;
}

static swim_status whole_int(interp *in, const swim_ini_entry *e, long lo, long hi, int *out)
{
    long v;
    swim_status st = whole(in, e, lo, hi, &v);
    if (st == SWIM_OK)
        *out = (int)v;
    return st;
}

static swim_status gait_key(interp *in, const swim_ini_entry *e)
{
    swim_status st = SWIM_OK;
    if (strcmp(e->key, "omega1") == 0) {
        in->gait_plain_keys = 1;
        return omega(in, e, &in->omega1);
    }
    if (strcmp(e->key, "omega2") == 0) {
        in->gait_plain_keys = 1;
        return omega(in, e, &in->omega2);
    }
    if (strcmp(e->key, "cycles") == 0) {
        in->gait_plain_keys = 1;
        return whole(in, e, 1, 1000000, &in->cycles);
    }
    if (strcmp(e->key, "segment") == 0) {
        char w1[64], w2[64], n[64], extra[2];
        if (sscanf(e->value, "%63s %63s %63s %1s", w1, w2, n, extra) != 3)
            return bad(in, e, "'%s' is not 'omega1 omega2 cycles'", e->value);
        double a, b;
        long c;
        if (!swim_parse_double(w1, &a) || !swim_parse_double(w2, &b) ||
            !(a > 0 && a <= 1000 && b > 0 && b <= 1000))
            return bad(in, e, "'%s': omegas must be numbers in (0, 1000] rad/s",
                       e->value);
        if (!swim_parse_int(n, 1, 1000000, &c))
            return bad(in, e, "'%s': cycles must be a whole number in 1..1000000",
                       e->value);
        if (swim_gait_add(&in->sc->gait, a, b, (int)c) != SWIM_OK)
            return bad(in, e, "more than %d segments", SWIM_GAIT_MAX_SEGMENTS);
        in->gait_segments++;
        return st;
    }
    return unknown_key(in, e, "omega1, omega2, cycles, segment");
}

static swim_status integrator(interp *in, const swim_ini_entry *e, swim_ode_method *out)
{
    int m = swim_ode_method_parse(e->value);
    if (m < 0)
        return bad(in, e, "'%s' is not rk8pd or dopri5", e->value);
    *out = (swim_ode_method)m;
    return SWIM_OK;
}

static swim_status sim_key(interp *in, const swim_ini_entry *e)
{
    swim_sim_settings *s = &in->sc->sim;
    double v;
    swim_status st;
    if (strcmp(e->key, "form") == 0) {
        if (strcmp(e->value, "dimensional") == 0)
            s->form = SWIM_FORM_DIMENSIONAL;
        else if (strcmp(e->value, "nondimensional") == 0)
            s->form = SWIM_FORM_NONDIMENSIONAL;
        else
            return bad(in, e, "'%s' is not dimensional or nondimensional",
                       e->value);
        return SWIM_OK;
    }
    if (strcmp(e->key, "max_steps") == 0) {
        return whole(in, e, 1, 100000000L, &s->max_steps_per_cycle);
    }
    if (strcmp(e->key, "integrator") == 0)
        return integrator(in, e, &s->method);
    double *target = NULL, lo = 0, hi = 0;
    if (strcmp(e->key, "rtol") == 0)
        target = &s->rtol, lo = 1e-14, hi = 0.1;
    else if (strcmp(e->key, "atol") == 0)
        target = &s->atol, lo = 1e-16, hi = 0.1;
    else if (strcmp(e->key, "sample_dt") == 0)
        target = &s->sample_dt, lo = 1e-5, hi = 1e4;
    else
        return unknown_key(in, e, "integrator, rtol, atol, sample_dt, form, max_steps");
    if ((st = number(in, e, &v)) != SWIM_OK)
        return st;
    if (!(v >= lo && v <= hi))
        return bad(in, e, "%g is out of range: need %g..%g", v, lo, hi);
    *target = v;
    return SWIM_OK;
}

static swim_status initial_key(interp *in, const swim_ini_entry *e)
{
    swim_pose *p = &in->sc->initial;
    double v;
    double *target;
    double scale = 1.0, limit = 1e6;
    if (strcmp(e->key, "x") == 0)
        target = &p->x;
    else if (strcmp(e->key, "y") == 0)
        target = &p->y;
    else if (strcmp(e->key, "heading_deg") == 0)
        target = &p->theta, scale = DEG, limit = 3600;
    else
        return unknown_key(in, e, "x, y, heading_deg");
    swim_status st = number(in, e, &v);
    if (st != SWIM_OK)
        return st;
    if (fabs(v) > limit)
        return bad(in, e, "|%g| exceeds %g", v, limit);
    *target = v * scale;
    return SWIM_OK;
}

/* A number in [lo, hi] into *target. */
static swim_status ranged(interp *in, const swim_ini_entry *e, double lo, double hi,
                          double *target)
{
    double v;
    swim_status st = number(in, e, &v);
    if (st != SWIM_OK)
        return st;
    if (!(v >= lo && v <= hi))
        return bad(in, e, "%g is out of range: need %g..%g", v, lo, hi);
    *target = v;
    return SWIM_OK;
}

static swim_status controller_key(interp *in, const swim_ini_entry *e)
{
    swim_scenario *sc = in->sc;
    swim_mpc_settings *m = &sc->mpc;
    const char *k = e->key;
    if (strcmp(k, "kind") == 0) {
        static const char *const kinds[] = {"open", "pid", "mpc", "table"};
        for (int i = 0; i < 4; i++)
            if (strcmp(e->value, kinds[i]) == 0) {
                snprintf(sc->controller, sizeof sc->controller, "%s", kinds[i]);
                return SWIM_OK;
            }
        return bad(in, e, "'%s' is not open, pid, mpc or table", e->value);
    }
    if (strcmp(k, "algorithm") == 0) {
        char name[64];
        snprintf(name, sizeof name, "%s", e->value);
        nlopt_algorithm a = nlopt_algorithm_from_string(name);
        if ((int)a < 0 || strcmp(nlopt_algorithm_to_string(a), name) != 0)
            return bad(in, e, "'%s' is not an NLopt algorithm (for example LD_SLSQP, "
                       "LN_BOBYQA, LN_COBYLA)", e->value);
        /* these need a subsidiary optimiser, which swim does not set up (and
         * NLopt 2.7 crashes without one) */
        if (strstr(name, "AUGLAG") || strstr(name, "MLSL"))
            return bad(in, e, "'%s' needs a subsidiary optimizer; use a local one such as "
                       "LD_LBFGS, LD_SLSQP, LD_MMA, LN_BOBYQA or LN_COBYLA", e->value);
        m->algorithm = a;
        return SWIM_OK;
    }
    if (strcmp(k, "horizon") == 0) {
        return whole_int(in, e, 1, SWIM_MPC_MAX_HORIZON, &m->horizon);
    }
    if (strcmp(k, "max_evals") == 0) {
        return whole_int(in, e, 1, 1000000, &m->max_evals);
    }
    if (strcmp(k, "table") == 0) {
        if (strlen(e->value) >= sizeof sc->table_path || !*e->value)
            return bad(in, e, "the path must be 1..%zu characters", sizeof sc->table_path - 1);
        snprintf(sc->table_path, sizeof sc->table_path, "%s", e->value);
        return SWIM_OK;
    }
    if (strcmp(k, "max_time_ms") == 0) { /* 0: no time limit (reproducible runs) */
        double v;
        swim_status st = ranged(in, e, 0, 60000, &v);
        m->max_time = v * 1e-3;
        return st;
    }
    struct { const char *key; double *target; double lo, hi; } nums[] = {
        {"weight_heading", &m->w_heading, 0, 1e6}, {"weight_cross", &m->w_cross, 0, 1e6},
        {"weight_cruise", &m->w_cruise, 0, 1e6},   {"weight_change", &m->w_change, 0, 1e6},
        {"weight_effort", &m->w_effort, 0, 1e6},   {"weight_time", &m->w_time, 0, 1e6},
        {"kp", &sc->pid.kp, 0, 100},
        {"ki", &sc->pid.ki, 0, 100},               {"kd", &sc->pid.kd, 0, 100},
    };
    for (size_t i = 0; i < sizeof nums / sizeof nums[0]; i++)
        if (strcmp(k, nums[i].key) == 0)
            return ranged(in, e, nums[i].lo, nums[i].hi, nums[i].target);
    return unknown_key(in, e, "kind, algorithm, horizon, weight_heading, weight_cross, "
                              "weight_cruise, weight_change, weight_effort, weight_time, max_evals, "
                              "max_time_ms, kp, ki, kd, table");
}

static swim_status waypoints_key(interp *in, const swim_ini_entry *e)
{
    swim_scenario *sc = in->sc;
    if (strcmp(e->key, "wp") == 0) {
        char a[64], b[64], extra[2];
        double x, y;
        if (sscanf(e->value, "%63s %63s %1s", a, b, extra) != 2 ||
            !swim_parse_double(a, &x) || !swim_parse_double(b, &y))
            return bad(in, e, "'%s' is not 'x y' (two finite numbers, m)", e->value);
        if (fabs(x) > 1e5 || fabs(y) > 1e5)
            return bad(in, e, "'%s' is farther than 1e5 m", e->value);
        if (sc->n_waypoints >= SWIM_ROUTE_MAX)
            return bad(in, e, "more than %d waypoints", SWIM_ROUTE_MAX);
        sc->waypoint[sc->n_waypoints].x = x;
        sc->waypoint[sc->n_waypoints].y = y;
        sc->n_waypoints++;
        in->waypoint_line[sc->n_waypoints - 1] = e;
        return SWIM_OK;
    }
    if (strcmp(e->key, "acceptance_radius") == 0)
        return ranged(in, e, 1e-3, 1e4, &sc->route.acceptance_radius);
    if (strcmp(e->key, "lookahead") == 0)
        return ranged(in, e, 1e-3, 1e4, &sc->route.lookahead);
    if (strcmp(e->key, "integral_gain") == 0)
        return ranged(in, e, 0, 100, &sc->route.integral_gain);
    return unknown_key(in, e, "wp, acceptance_radius, lookahead, integral_gain");
}

static swim_status plan_key(interp *in, const swim_ini_entry *e)
{
    swim_plan *p = &in->sc->plan;
    if (strcmp(e->key, "step") == 0) {
        int rc = swim_plan_add(p, e->value);
        if (rc == -2)
            return bad(in, e, "more than %d steps", SWIM_PLAN_MAX);
        if (rc != 0)
            return bad(in, e, "'%s' is not 'forward N', 'turn DEG' or 'out_and_back N'",
                       e->value);
        if (!in->plan_line)
            in->plan_line = e;
        return SWIM_OK;
    }
    if (strcmp(e->key, "tolerance_deg") == 0) {
        double v;
        swim_status st = ranged(in, e, 0.1, 90, &v);
        p->tolerance = v * DEG;
        return st;
    }
    if (strcmp(e->key, "timeout") == 0) {
        return whole_int(in, e, 1, 10000, &p->timeout);
    }
    return unknown_key(in, e, "step, tolerance_deg, timeout");
}

static swim_status plant_key(interp *in, const swim_ini_entry *e)
{
    const swim_param_desc *d =
        swim_param_find(swim_robot_params, swim_robot_param_count, e->key);
    if (!d) {
        char known[600];
        list_keys(swim_robot_params, swim_robot_param_count, "", known, sizeof known);
        return unknown_key(in, e, known);
    }
    if (strcmp(e->key, "flap_arm") == 0)
        in->plant_flap_arm_given = 1;
    if (strcmp(e->key, "flap_length") == 0)
        in->plant_flap_length_given = 1;
    in->sc->plant_differs = 1;
    return described(in, e, d, &in->plant_delta);
}

static swim_status disturbance_key(interp *in, const swim_ini_entry *e)
{
    swim_scenario *sc = in->sc;
    double v;
    swim_status st;
    if (strcmp(e->key, "current_x") == 0)
        return ranged(in, e, -10, 10, &sc->sim.current_x);
    if (strcmp(e->key, "current_y") == 0)
        return ranged(in, e, -10, 10, &sc->sim.current_y);
    if (strcmp(e->key, "heading_noise_deg") == 0) {
        st = ranged(in, e, 0, 90, &v);
        sc->heading_noise = v * DEG;
        return st;
    }
    if (strcmp(e->key, "heading_bias_deg") == 0) {
        st = ranged(in, e, -90, 90, &v);
        sc->heading_bias = v * DEG;
        return st;
    }
    if (strcmp(e->key, "seed") == 0) {
        long n;
        st = whole(in, e, 0, 2147483647L, &n);
        sc->seed = (unsigned long)n;
        return st;
    }
    return unknown_key(in, e, "current_x, current_y, heading_noise_deg, "
                              "heading_bias_deg, seed");
}

static swim_status run_key(interp *in, const swim_ini_entry *e)
{
    if (strcmp(e->key, "max_time") == 0)
        return ranged(in, e, 1e-3, 1e6, &in->sc->max_time);
    if (strcmp(e->key, "hold_cycles") == 0) {
        return whole_int(in, e, 0, 1000000, &in->sc->hold_cycles);
    }
    return unknown_key(in, e, "max_time, hold_cycles");
}

static swim_status map_key(interp *in, const swim_ini_entry *e)
{
    swim_scenario *sc = in->sc;
    double v;
    swim_status st;
    if (strcmp(e->key, "method") == 0) {
        if (!swim_steady_method_parse(e->value, &sc->steady.method))
            return bad(in, e, "'%s' is not broyden, newton or forward", e->value);
        return SWIM_OK;
    }
    if (strcmp(e->key, "points") == 0) {
        return whole_int(in, e, 4, 201, &sc->map_grid.points);
    }
    if (strcmp(e->key, "integrator") == 0)
        return integrator(in, e, &sc->steady.sim.method);
    if (strcmp(e->key, "h0_points") == 0) {
        return whole_int(in, e, 4, SWIM_MAP_MAX_H0, &sc->map_grid.h0_points);
    }
    if (strcmp(e->key, "max_cycles") == 0) {
        return whole_int(in, e, 1, 100000, &sc->steady.max_cycles);
    }
    double *target = NULL, lo = 0, hi = 0;
    if (strcmp(e->key, "omega_min") == 0)
        target = &sc->map_grid.omega_min, lo = 0.05, hi = 1000;
    else if (strcmp(e->key, "omega_max") == 0)
        target = &sc->map_grid.omega_max, lo = 0.05, hi = 1000, in->omega_max_given = 1;
    else if (strcmp(e->key, "residual") == 0)
        target = &sc->steady.residual, lo = 1e-13, hi = 1e-2;
    else if (strcmp(e->key, "rtol") == 0)
        target = &sc->steady.sim.rtol, lo = 1e-14, hi = 1e-3;
    else if (strcmp(e->key, "atol") == 0)
        target = &sc->steady.sim.atol, lo = 1e-16, hi = 1e-3;
    else
        return unknown_key(in, e, "omega_min, omega_max, points, h0_points, method, "
                                  "residual, integrator, rtol, atol, max_cycles");
    if ((st = number(in, e, &v)) != SWIM_OK)
        return st;
    if (!(v >= lo && v <= hi))
        return bad(in, e, "%g is out of range: need %g..%g", v, lo, hi);
    *target = v;
    return SWIM_OK;
}

typedef struct {
    const char *name;
    swim_status (*apply)(interp *, const swim_ini_entry *);
} section_def;

static const section_def sections[] = {
    {"robot", robot_key},   {"servo", servo_key},     {"gait", gait_key},
    {"sim", sim_key},       {"initial", initial_key},     {"map", map_key},
    {"controller", controller_key}, {"waypoints", waypoints_key},
    {"plant", plant_key},   {"disturbance", disturbance_key}, {"run", run_key},
    {"plan", plan_key},
};

static const char *origin_of(const swim_ini *ini, const char *section,
                             const char *key)
{
    const char *o = ini->file;
    for (size_t i = 0; i < ini->count; i++)
        if (strcmp(ini->entry[i].section, section) == 0 &&
            strcmp(ini->entry[i].key, key) == 0)
            o = ini->entry[i].origin;
    return o;
}

static swim_status apply_preset(interp *in)
{
    const char *name = "paper";
    const swim_ini_entry *pe = NULL;
    for (size_t i = 0; i < in->ini->count; i++) {
        const swim_ini_entry *e = &in->ini->entry[i];
        if (strcmp(e->section, "robot") == 0 && strcmp(e->key, "preset") == 0)
            pe = e, name = e->value;
    }
    if (swim_robot_preset(name, &in->sc->robot) != SWIM_OK)
        return bad(in, pe, "unknown preset '%s' (known: paper)", name);
    snprintf(in->sc->preset, sizeof in->sc->preset, "%s", name);
    return SWIM_OK;
}

static swim_status check_duplicates(interp *in)
{
    const swim_ini *ini = in->ini;
    for (size_t i = 0; i < ini->count; i++) {
        const swim_ini_entry *e = &ini->entry[i];
        if (swim_scenario_key_repeatable(e->section, e->key))
            continue;
        for (size_t j = 0; j < i; j++)
            if (strcmp(ini->entry[j].section, e->section) == 0 &&
                strcmp(ini->entry[j].key, e->key) == 0)
                return bad(in, e, "duplicate key (first given at %s)",
                           ini->entry[j].origin);
    }
    return SWIM_OK;
}

static swim_status finish(interp *in)
{
    swim_scenario *sc = in->sc;
    const char *bad_key;
    char why[300];
    /* The lift acts mid-flap (Sec. III): r_f follows L unless given. */
    if (!in->flap_arm_given)
        sc->robot.flap_arm = 0.5 * sc->robot.flap_length;
    if (swim_robot_validate(&sc->robot, &bad_key, why, sizeof why) != SWIM_OK) {
        swim_error_set(in->err, origin_of(in->ini, "robot", bad_key), "robot",
                       bad_key, "%s", why);
        return SWIM_ERR_INVALID;
    }
    if (swim_servo_validate(&sc->servo, &bad_key, why, sizeof why) != SWIM_OK) {
        swim_error_set(in->err, origin_of(in->ini, "servo", bad_key), "servo",
                       bad_key, "%s", why);
        return SWIM_ERR_INVALID;
    }
    sc->gait.amplitude = sc->servo.amplitude;
    if (!in->gait_segments)
        swim_gait_add(&sc->gait, in->omega1, in->omega2, (int)in->cycles);
    int seg;
    if (swim_gait_validate(&sc->gait, sc->servo.max_rate, &seg, why,
                           sizeof why) != SWIM_OK) {
        /* name the line of the offending segment, or of omega1 */
        const char *key = in->gait_segments ? "segment" : "omega1";
        const char *where = origin_of(in->ini, "gait", key);
        int k = 0;
        for (size_t i = 0; in->gait_segments && i < in->ini->count; i++) {
            const swim_ini_entry *e = &in->ini->entry[i];
            if (strcmp(e->section, "gait") == 0 && strcmp(e->key, "segment") == 0 &&
                k++ == seg)
                where = e->origin;
        }
        swim_error_set(in->err, where, "gait", key, "%s", why);
        return SWIM_ERR_INVALID;
    }
    sc->sim.omega_ref = sc->gait.segment[0].omega1;

    /* The plant: the robot with [plant]'s keys. */
    sc->plant = sc->robot;
    for (size_t i = 0; i < swim_robot_param_count; i++)
        if (in->plant_set[i]) {
            size_t off = swim_robot_params[i].offset;
            *(double *)((char *)&sc->plant + off) = *(double *)((char *)&in->plant_delta + off);
        }
    if (in->plant_flap_length_given && !in->plant_flap_arm_given && !in->flap_arm_given)
        sc->plant.flap_arm = 0.5 * sc->plant.flap_length;
    if (swim_robot_validate(&sc->plant, &bad_key, why, sizeof why) != SWIM_OK) {
        swim_error_set(in->err, origin_of(in->ini, "plant", bad_key), "plant", bad_key,
                       "%s", why);
        return SWIM_ERR_INVALID;
    }
    if (sc->n_waypoints > 0 && sc->plan.n > 0) {
        swim_error_set(in->err, in->plan_line->origin, "plan", "step",
                       "give [waypoints] or [plan], not both");
        return SWIM_ERR_INVALID;
    }
    /* A waypoint on the start (or on the one before) makes a leg of no
     * length and no direction. */
    for (int i = 0; i < sc->n_waypoints; i++) {
        swim_point prev = i ? sc->waypoint[i - 1] : (swim_point){sc->initial.x, sc->initial.y};
        if (hypot(sc->waypoint[i].x - prev.x, sc->waypoint[i].y - prev.y) < 1e-9) {
            const swim_ini_entry *e = in->waypoint_line[i];
            swim_error_set(in->err, e->origin, "waypoints", "wp",
                           "waypoint %d is on the %s", i + 1,
                           i ? "waypoint before it" : "start point");
            return SWIM_ERR_INVALID;
        }
    }

    /* The map spans the servo's whole range unless told otherwise. */
    swim_map_grid *g = &sc->map_grid;
    if (!in->omega_max_given)
        g->omega_max = sc->servo.max_rate / sc->servo.amplitude;
    if (!(g->omega_max > g->omega_min)) {
        swim_error_set(in->err, origin_of(in->ini, "map", in->omega_max_given ?
                                          "omega_max" : "omega_min"),
                       "map", in->omega_max_given ? "omega_max" : "omega_min",
                       "omega_min %g must be below omega_max %g", g->omega_min,
                       g->omega_max);
        return SWIM_ERR_INVALID;
    }
    return SWIM_OK;
}

swim_status swim_scenario_from_ini(const swim_ini *ini, swim_scenario *sc,
                                   swim_error *err)
{
    memset(sc, 0, sizeof *sc);
    snprintf(sc->path, sizeof sc->path, "%s", ini->file);
    swim_servo_default(&sc->servo);
    swim_sim_settings_default(&sc->sim);
    swim_steady_settings_default(&sc->steady);
    swim_mpc_settings_default(&sc->mpc);
    swim_plan_init(&sc->plan);
    swim_pid_gains_default(&sc->pid);
    swim_route_settings_default(&sc->route);
    snprintf(sc->controller, sizeof sc->controller, "mpc");
    sc->max_time = 600;
    sc->map_grid.omega_min = 1.0;
    sc->map_grid.points = 41;
    sc->map_grid.h0_points = 9;
    static interp zero;
    interp in = zero;
    in.sc = sc;
    in.ini = ini;
    in.err = err;
    in.omega1 = in.omega2 = 5.0;
    in.cycles = 20;
    swim_status st;
    if ((st = check_duplicates(&in)) != SWIM_OK || (st = apply_preset(&in)) != SWIM_OK)
        return st;
    for (size_t i = 0; i < ini->count; i++) {
        const swim_ini_entry *e = &ini->entry[i];
        const section_def *def = NULL;
        for (size_t k = 0; k < sizeof sections / sizeof sections[0]; k++)
            if (strcmp(sections[k].name, e->section) == 0)
                def = &sections[k];
        if (!def) {
            swim_error_set(err, e->origin, e->section, NULL,
                           "unknown section (known: robot, servo, gait, sim, "
                           "initial, map, controller, waypoints, plan, plant, "
                           "disturbance, run)");
            return SWIM_ERR_INVALID;
        }
        if (strcmp(e->section, "gait") == 0)
            sc->gait_given = 1;
        if (strcmp(e->section, "plant") == 0 && strcmp(e->key, "preset") != 0) {
            const swim_param_desc *d =
                swim_param_find(swim_robot_params, swim_robot_param_count, e->key);
            if (d)
                in.plant_set[d - swim_robot_params] = 1;
        }
        if ((st = def->apply(&in, e)) != SWIM_OK)
            return st;
        if (in.gait_plain_keys && in.gait_segments)
            return bad(&in, e, "%s",
                       "give either omega1/omega2/cycles or segment lines, not both");
    }
    return finish(&in);
}

swim_status swim_scenario_load(const char *path, const char *const *overrides,
                               int n_overrides, swim_scenario *sc,
                               swim_error *err)
{
    swim_ini ini;
    swim_ini_init(&ini);
    swim_status st = swim_ini_read_file(&ini, path, err);
    for (int i = 0; st == SWIM_OK && i < n_overrides; i++)
        st = swim_ini_override(&ini, overrides[i], swim_scenario_key_repeatable,
                               err);
    if (st == SWIM_OK)
        st = swim_scenario_from_ini(&ini, sc, err);
    swim_ini_free(&ini);
    return st;
}
