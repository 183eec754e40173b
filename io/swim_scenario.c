/* Scenario files: each entry looked up in its section's key tables and
 * stored, the few keys no table holds (presets, gaits, waypoints, steps,
 * paths) handled here, then the checks across keys. */
#include "swim_scenario.h"

#include <math.h>
#include <stdint.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "swim_checked.h"

typedef struct {
    swim_scenario *sc;
    const swim_ini *ini;
    swim_error *err;
    int gait_plain_keys;    /* omega1/omega2/cycles given */
    int gait_segments;      /* segment lines given */
    double omega1, omega2;
    long cycles;
    /* [plant]: the keys it sets, in a robot of its own, merged at the end */
    swim_robot plant_delta;
    int plant_set[32];
    const swim_ini_entry *waypoint_line[SWIM_ROUTE_MAX];
    const swim_ini_entry *plan_line;
} interp;

__attribute__((format(printf, 3, 4)))
static swim_status bad(interp *in, const swim_ini_entry *e, const char *fmt, ...)
{
    char where[SWIM_ORIGIN_MAX];
    swim_ini_where(e, where, sizeof where);
    va_list ap;
    va_start(ap, fmt);
    swim_error_vset(in->err, where, e->section, e->key, fmt, ap);
    va_end(ap);
    return SWIM_ERR_INVALID;
}

swim_status swim_scenario_set_entry(const swim_ini_entry *e, const swim_key *k, void *obj,
                                    swim_error *err)
{
    char why[300], where[SWIM_ORIGIN_MAX];
    double v;
    long n;
    swim_status st = SWIM_OK;
    if (k->kind == SWIM_KEY_CHOICE) {
        st = swim_key_set_name(k, obj, e->value, why, sizeof why);
    } else if (k->kind == SWIM_KEY_REAL) {
        if (!swim_parse_double(e->value, &v)) {
            snprintf(why, sizeof why, "'%s' is not a finite decimal number", e->value);
            st = SWIM_ERR_INVALID;
        }
    } else if (!swim_parse_int(e->value, (long)k->min, (long)k->max, &n)) {
        snprintf(why, sizeof why, "'%s' is not a whole number in %ld..%ld", e->value,
                 (long)k->min, (long)k->max);
        st = SWIM_ERR_INVALID;
    } else {
        v = (double)n;
    }
    if (st == SWIM_OK && k->kind != SWIM_KEY_CHOICE)
        st = swim_key_set(k, obj, v, why, sizeof why);
    if (st != SWIM_OK) {
        swim_ini_where(e, where, sizeof where);
        swim_error_set(err, where, e->section, e->key, "%s", why);
        return SWIM_ERR_INVALID;
    }
    return SWIM_OK;
}

static swim_status set_key(interp *in, const swim_ini_entry *e, const swim_key *k, void *obj)
{
    return swim_scenario_set_entry(e, k, obj, in->err);
}

/* ---- keys no table holds ---------------------------------------------- */

static swim_status preset_key(interp *in, const swim_ini_entry *e)
{
    (void)in;
    (void)e;
    return SWIM_OK; /* applied before every other key */
}

static swim_status omega(interp *in, const swim_ini_entry *e, double *w)
{
    if (!swim_parse_double(e->value, w))
        return bad(in, e, "'%s' is not a finite decimal number", e->value);
    if (!(*w > 0 && *w <= 1000))
        return bad(in, e, "%s rad/s is out of range: need > 0 and <= 1000", e->value);
    return SWIM_OK;
}

/* omega1, omega2 and cycles are one segment; segment lines a sequence. */
static swim_status gait_plain(interp *in, const swim_ini_entry *e, swim_status st)
{
    in->sc->gait_given = 1;
    if (st == SWIM_OK)
        in->gait_plain_keys = 1;
    if (st == SWIM_OK && in->gait_segments)
        return bad(in, e, "give either omega1/omega2/cycles or segment lines, not both");
    return st;
}

static swim_status gait_omega1(interp *in, const swim_ini_entry *e)
{
    return gait_plain(in, e, omega(in, e, &in->omega1));
}

static swim_status gait_omega2(interp *in, const swim_ini_entry *e)
{
    return gait_plain(in, e, omega(in, e, &in->omega2));
}

static swim_status gait_cycles(interp *in, const swim_ini_entry *e)
{
    if (!swim_parse_int(e->value, 1, 1000000, &in->cycles))
        return gait_plain(in, e, bad(in, e, "'%s' is not a whole number in 1..1000000", e->value));
    return gait_plain(in, e, SWIM_OK);
}

static swim_status gait_segment(interp *in, const swim_ini_entry *e)
{
    in->sc->gait_given = 1;
    char w1[64], w2[64], n[64], extra[2];
    if (sscanf(e->value, "%63s %63s %63s %1s", w1, w2, n, extra) != 3)
        return bad(in, e, "'%s' is not 'omega1 omega2 cycles'", e->value);
    double a, b;
    long c;
    if (!swim_parse_double(w1, &a) || !swim_parse_double(w2, &b) ||
        !(a > 0 && a <= 1000 && b > 0 && b <= 1000))
        return bad(in, e, "'%s': omegas must be numbers in (0, 1000] rad/s", e->value);
    if (!swim_parse_int(n, 1, 1000000, &c))
        return bad(in, e, "'%s': cycles must be a whole number in 1..1000000", e->value);
    if (swim_gait_add(&in->sc->gait, a, b, (int)c) != SWIM_OK)
        return bad(in, e, "more than %d segments", SWIM_GAIT_MAX_SEGMENTS);
    in->gait_segments++;
    if (in->gait_plain_keys)
        return bad(in, e, "give either omega1/omega2/cycles or segment lines, not both");
    return SWIM_OK;
}

/* A path in the file is the file's: relative to its folder (one on the
 * command line is relative to where the command runs). */
static swim_status path_key(interp *in, const swim_ini_entry *e, char *out, size_t size)
{
    if (swim_ini_path(e, e->value, out, size) != 0)
        return bad(in, e, "the path must be 1..%zu characters", size - 1);
    return SWIM_OK;
}

static swim_status table_key(interp *in, const swim_ini_entry *e)
{
    swim_ini_where(e, in->sc->table_where, sizeof in->sc->table_where);
    return path_key(in, e, in->sc->table_path, sizeof in->sc->table_path);
}

static swim_status firmware_key(interp *in, const swim_ini_entry *e)
{
    swim_ini_where(e, in->sc->firmware_where, sizeof in->sc->firmware_where);
    return path_key(in, e, in->sc->firmware_path, sizeof in->sc->firmware_path);
}

static swim_status waypoint_key(interp *in, const swim_ini_entry *e)
{
    swim_scenario *sc = in->sc;
    char a[64], b[64], extra[2];
    double x, y;
    if (sscanf(e->value, "%63s %63s %1s", a, b, extra) != 2 || !swim_parse_double(a, &x) ||
        !swim_parse_double(b, &y))
        return bad(in, e, "'%s' is not 'x y' (two finite numbers, m)", e->value);
    if (fabs(x) > 1e5 || fabs(y) > 1e5)
        return bad(in, e, "'%s' is farther than 1e5 m", e->value);
    if (sc->n_waypoints >= SWIM_ROUTE_MAX)
        return bad(in, e, "more than %d waypoints", SWIM_ROUTE_MAX);
    sc->waypoint[sc->n_waypoints] = (swim_point){x, y};
    in->waypoint_line[sc->n_waypoints++] = e;
    return SWIM_OK;
}

/* "forward N", "turn DEG" or "out_and_back N": the word from the
 * planner's table of primitives, the number by the one rule for numbers. */
static swim_status step_key(interp *in, const swim_ini_entry *e)
{
    char word[32], arg[64], extra[2], names[100];
    if (sscanf(e->value, "%31s %63s %1s", word, arg, extra) != 2) {
        swim_names_list(&swim_plan_primitives, names, sizeof names);
        return bad(in, e, "'%s' is not a primitive (%s) and its argument", e->value, names);
    }
    char why[200];
    const swim_primitive_def *d = swim_names_parse(&swim_plan_primitives, word, why, sizeof why);
    if (!d)
        return bad(in, e, "%s", why);
    double v = 0;
    long n = 0;
    int ok = d->whole ? swim_parse_int(arg, (long)d->min, (long)d->max, &n)
                      : swim_parse_double(arg, &v) && v >= d->min && v <= d->max;
    if (!ok)
        return bad(in, e, "'%s': %s takes %s", e->value, d->name, d->argument);
    if (in->sc->plan.n + d->steps > SWIM_PLAN_MAX)
        return bad(in, e, "more than %d steps", SWIM_PLAN_MAX);
    if (swim_plan_add(&in->sc->plan, d->primitive, d->whole ? (double)n : v) != SWIM_OK)
        return bad(in, e, "'%s' is not a step the planner takes", e->value);
    if (!in->plan_line)
        in->plan_line = e;
    return SWIM_OK;
}

/* "T" or "T DURATION" (seconds): when a fault begins, and how long it
 * lasts (need_span: a duration must be given; else without one, for good). */
static swim_status fault_window(interp *in, const swim_ini_entry *e, double *at, double *span,
                                int need_span)
{
    char a[64], b[64], extra[2];
    int n = sscanf(e->value, "%63s %63s %1s", a, b, extra);
    double t, d = INFINITY;
    if ((n != 1 && n != 2) || (need_span && n != 2) || !swim_parse_double(a, &t) ||
        (n == 2 && !swim_parse_double(b, &d)) || !(t >= 0 && t <= 1e6) || !(d > 0))
        return bad(in, e, "'%s' is not 'T%s' (s, T in 0..1e6, DURATION > 0)", e->value,
                   need_span ? " DURATION" : " [DURATION]");
    *at = t;
    *span = d;
    return SWIM_OK;
}

/* ---- [disturbance]: the water that changes ------------------------------ */

/* n finite numbers from the value into v; 0 when it holds other than n. */
static int numbers(const char *value, double *v, int n)
{
    char copy[SWIM_INI_MAX_LINE + 1], *save = NULL;
    snprintf(copy, sizeof copy, "%s", value);
    int k = 0;
    for (char *tok = strtok_r(copy, " \t", &save); tok; tok = strtok_r(NULL, " \t", &save)) {
        if (k == n || !swim_parse_double(tok, &v[k]))
            return 0;
        k++;
    }
    return k == n;
}

static swim_status current_change_key(interp *in, const swim_ini_entry *e)
{
    double v[3];
    swim_water *w = &in->sc->sim.water;
    if (!numbers(e->value, v, 3) || !(v[0] >= 0 && v[0] <= 1e6) || fabs(v[1]) > 10 ||
        fabs(v[2]) > 10)
        return bad(in, e, "'%s' is not 'T VX VY' (s in 0..1e6, then m/s within +-10)", e->value);
    if (w->n_changes == SWIM_WATER_MAX_CHANGES)
        return bad(in, e, "more than %d changes", SWIM_WATER_MAX_CHANGES);
    if (swim_water_add_change(w, v[0], v[1], v[2]) != SWIM_OK)
        return bad(in, e, "T = %g s is not after the change before (at %g s): give them in "
                          "time order", v[0], w->change[w->n_changes - 1].t);
    return SWIM_OK;
}

static swim_status current_gradient_key(interp *in, const swim_ini_entry *e)
{
    double v[4];
    if (!numbers(e->value, v, 4) || fabs(v[0]) > 10 || fabs(v[1]) > 10 || fabs(v[2]) > 10 ||
        fabs(v[3]) > 10)
        return bad(in, e, "'%s' is not 'DUX_DX DUX_DY DUY_DX DUY_DY' (four numbers within "
                          "+-10 1/s)", e->value);
    memcpy(in->sc->sim.water.gradient, v, sizeof v);
    return SWIM_OK;
}

static swim_status current_turbulence_key(interp *in, const swim_ini_entry *e)
{
    double v[2];
    if (!numbers(e->value, v, 2) || !(v[0] >= 0 && v[0] <= 1) || !(v[1] > 0 && v[1] <= 1e4))
        return bad(in, e, "'%s' is not 'SIGMA TAU' (m/s in 0..1, then s in (0, 1e4])",
                   e->value);
    in->sc->sim.water.gust_sigma = v[0];
    in->sc->sim.water.gust_tau = v[1];
    return SWIM_OK;
}

static swim_status link_cut_at_key(interp *in, const swim_ini_entry *e)
{
    swim_faults *f = &in->sc->faults;
    return fault_window(in, e, &f->link_cut_at, &f->link_cut_for, 0);
}

static swim_status link_burst_at_key(interp *in, const swim_ini_entry *e)
{
    swim_faults *f = &in->sc->faults;
    return fault_window(in, e, &f->link_burst_at, &f->link_burst_for, 1);
}

static swim_status port_key(interp *in, const swim_ini_entry *e)
{
    return path_key(in, e, in->sc->link.port, sizeof in->sc->link.port);
}

/* udp://HOST:PORT, - or a path (the file's, as every path in it) */
static swim_status source_key(interp *in, const swim_ini_entry *e)
{
    char why[300], path[SWIM_PATH_MAX];
    const char *text = e->value;
    if (strncmp(text, "udp://", 6) != 0 && strcmp(text, "-") != 0) {
        if (swim_ini_path(e, e->value, path, sizeof path) != 0)
            return bad(in, e, "the path must be 1..%zu characters", sizeof path - 1);
        text = path;
    }
    if (!swim_tracker_source_parse(text, &in->sc->tracker, why, sizeof why))
        return bad(in, e, "%s", why);
    return SWIM_OK;
}

/* [plant]: robot keys into a robot of their own, remembered as set. */
static void *plant_target(interp *in, const swim_key *k)
{
    in->plant_set[k - swim_robot_keys.key] = 1;
    in->sc->plant_differs = 1;
    return &in->plant_delta;
}

/* ---- the sections ------------------------------------------------------ */

typedef struct {
    const char *name;
    swim_status (*set)(interp *, const swim_ini_entry *);
    const char *form, *fallback, *meaning; /* for the key reference */
} custom_key;

/* the gait without omega1, omega2 or cycles: for the reader and the reference */
#define GAIT_OMEGA 5
#define GAIT_CYCLES 20
#define STR_(x) #x
#define STR(x) STR_(x)

static const custom_key robot_custom[] = {
    {"preset", preset_key, "name", "paper", "the preset the other robot keys start from (paper)"}};
static const custom_key gait_custom[] = {
    {"omega1", gait_omega1, "real", STR(GAIT_OMEGA), "rad/s: the first half-lobe's frequency (0, 1000]"},
    {"omega2", gait_omega2, "real", STR(GAIT_OMEGA), "rad/s: the second half-lobe's frequency (0, 1000]"},
    {"cycles", gait_cycles, "int", STR(GAIT_CYCLES), "cycles of (omega1, omega2)"},
    {"segment", gait_segment, "W1 W2 N", "",
     "repeatable, instead of omega1/omega2/cycles: N cycles of (W1, W2) rad/s, in order"}};
static const custom_key controller_custom[] = {
    {"table", table_key, "path", "", "kind = table (and a firmware's identity): swim export's header"},
    {"firmware", firmware_key, "path", "", "kind = firmware: the Uno program (make firmware)"}};
static const custom_key waypoints_custom[] = {
    {"wp", waypoint_key, "X Y", "", "repeatable, in order: a waypoint, m"}};
static const custom_key plan_custom[] = {
    {"step", step_key, "WORD N", "",
     "repeatable, instead of waypoints: forward N (cycles), turn DEG, out_and_back N"}};
static const custom_key faults_custom[] = {
    {"link_cut_at", link_cut_at_key, "T [DURATION]", "",
     "kind = firmware: the link cut at T s for DURATION s (for good without one)"},
    {"link_burst_at", link_burst_at_key, "T DURATION", "",
     "kind = firmware: every byte of the link damaged from T s for DURATION s"}};
static const custom_key link_custom[] = {
    {"port", port_key, "path", "", "swim drive: the serial device (/dev/ttyACM0) or pseudo-terminal"}};
static const custom_key disturbance_custom[] = {
    {"current_change", current_change_key, "T VX VY", "",
     "repeatable, in time order: from T s on the uniform current is (VX, VY) m/s"},
    {"current_gradient", current_gradient_key, "DUX_DX DUX_DY DUY_DX DUY_DY", "0 0 0 0",
     "1/s: the current at (x, y) is the uniform one plus G (x, y)"},
    {"current_turbulence", current_turbulence_key, "SIGMA TAU", "",
     "an Ornstein-Uhlenbeck gust of SIGMA m/s per axis, correlation time TAU s"}};
static const custom_key tracker_custom[] = {
    {"source", source_key, "udp://127.0.0.1:PORT, a path or -", "",
     "swim drive: where the tracker's poses come from"}};

static const swim_run_kind run_kinds[] = {
    {"open", &swim_ctrl_open, "model"},   {"pid", &swim_ctrl_pid, "model"},
    {"mpc", &swim_ctrl_mpc, "model"},     {"table", &swim_ctrl_table, "model"},
    {"firmware", NULL, "board"},
};
const swim_names swim_run_kinds = SWIM_NAMES(run_kinds);

const void *swim_scenario_ctrl_settings(const swim_scenario *sc, const swim_controller_type *t)
{
    return swim_ctrl_settings_get(&sc->ctrl, t);
}

const swim_ctrl_mpc_settings *swim_scenario_mpc(const swim_scenario *sc)
{
    return swim_scenario_ctrl_settings(sc, &swim_ctrl_mpc);
}

static const swim_key scenario_controller_keys[] = {
    SWIM_KEY_N("kind", offsetof(swim_scenario, kind), &swim_run_kinds,
               "the controller (firmware: the board's program decides)"),
    SWIM_KEY_R("link_corruption", offsetof(swim_scenario, link_corruption), 1.0, 0, 0.5, 0,
               "kind = firmware: share of the host link's bytes damaged, each way (a test)"),
    SWIM_KEY_R("reference_hz", offsetof(swim_scenario, reference_hz), 1.0, 0.1, 50, 0,
               "kind = firmware: how often the host sends the reference, Hz"),
};
static const swim_key_table controller_kind = SWIM_KEY_TABLE(scenario_controller_keys);

/* A key table and the struct it fills: at offset in swim_scenario, or the
 * one target() gives. */
typedef struct {
    const swim_key_table *keys;
    size_t offset;
    void *(*target)(interp *, const swim_key *);
} binding;

#define SC(f) offsetof(swim_scenario, f)
#define CUSTOM(array) {array, sizeof array[0], sizeof array / sizeof array[0], 0}
typedef struct {
    const char *name;
    swim_names custom;      /* keys of custom_key, listed first */
    binding bind[3];
    int kinds;              /* the controller kinds' settings have keys here too */
} section_def;

static const section_def section_defs[] = {
    {"robot", CUSTOM(robot_custom), {{&swim_robot_keys, SC(robot), NULL}}, 0},
    {"servo", {0}, {{&swim_servo_keys, SC(servo), NULL}}, 0},
    {"gait", CUSTOM(gait_custom), {{0}}, 0},
    {"sim", {0}, {{&swim_sim_keys, SC(sim), NULL}}, 0},
    {"initial", {0}, {{&swim_pose_keys, SC(initial), NULL}}, 0},
    {"map", {0}, {{&swim_map_grid_keys, SC(map_grid), NULL}, {&swim_steady_keys, SC(steady), NULL}}, 0},
    {"controller", CUSTOM(controller_custom), {{&controller_kind, 0, NULL}}, 1},
    {"waypoints", CUSTOM(waypoints_custom), {{&swim_route_keys, SC(route), NULL}}, 0},
    {"plan", CUSTOM(plan_custom), {{&swim_plan_keys, SC(plan), NULL}}, 0},
    {"plant", {0}, {{&swim_robot_keys, 0, plant_target}}, 0},
    {"disturbance", CUSTOM(disturbance_custom),
     {{&swim_current_keys, SC(sim), NULL}, {&swim_sensor_keys, SC(sensor), NULL}}, 0},
    {"run", {0}, {{&swim_run_keys, SC(run), NULL}}, 0},
    {"estimator", {0}, {{0}}, 1},
    {"faults", CUSTOM(faults_custom), {{&swim_faults_keys, SC(faults), NULL}}, 0},
    {"link", CUSTOM(link_custom), {{&swim_link_keys, SC(link), NULL}}, 0},
    {"drive", {0}, {{&swim_drive_keys, SC(drive), NULL}}, 0},
    {"tracker", CUSTOM(tracker_custom),
     {{&swim_tracker_keys, SC(tracker), NULL}, {&swim_tank_tracker_keys, SC(tank_tracker), NULL}},
     0},
    {"tank", {0}, {{&swim_tank_keys, SC(tank), NULL}}, 0},
};
static const swim_names sections = SWIM_NAMES(section_defs);

/* A key of the controller kinds' settings in this section: set in every
 * kind that has it (each kind owns its settings). 0 when none has it. */
static int kinds_key(interp *in, const swim_ini_entry *e, swim_status *st)
{
    int found = 0;
    for (int k = 0; k < SWIM_CTRL_KINDS && *st == SWIM_OK; k++) {
        const swim_controller_type *t = swim_controller_types[k];
        for (int p = 0; p < t->n_parts && *st == SWIM_OK; p++) {
            const swim_settings_part *part = &t->parts[p];
            const swim_key *key = strcmp(part->section, e->section) == 0
                                      ? swim_key_find(part->keys, e->key)
                                      : NULL;
            if (key) {
                char *obj = (char *)swim_ctrl_settings_of(&in->sc->ctrl, t) + part->offset;
                *st = set_key(in, e, key, obj);
                found = 1;
            }
        }
    }
    return found;
}

/* The keys a section knows, for the message about one it does not. */
static void known_keys(const section_def *d, char *known, size_t size)
{
    known[0] = '\0';
    for (size_t i = 0; i < d->custom.count; i++)
        snprintf(known + strlen(known), size - strlen(known), "%s%s", i ? ", " : "",
                 swim_names_name(&d->custom, i));
    for (int b = 0; b < 3 && d->bind[b].keys; b++)
        swim_keys_list(d->bind[b].keys, known, size);
    for (int k = 0; d->kinds && k < SWIM_CTRL_KINDS; k++)
        for (int p = 0; p < swim_controller_types[k]->n_parts; p++)
            if (strcmp(swim_controller_types[k]->parts[p].section, d->name) == 0)
                swim_keys_list(swim_controller_types[k]->parts[p].keys, known, size);
}

static swim_status apply_entry(interp *in, const section_def *d, const swim_ini_entry *e)
{
    const custom_key *c = d->custom.count ? swim_names_find(&d->custom, e->key) : NULL;
    if (c)
        return c->set(in, e);
    for (int b = 0; b < 3 && d->bind[b].keys; b++) {
        const binding *bd = &d->bind[b];
        const swim_key *k = swim_key_find(bd->keys, e->key);
        if (k)
            return set_key(in, e, k, bd->target ? bd->target(in, k) : (char *)in->sc + bd->offset);
    }
    swim_status st = SWIM_OK;
    if (d->kinds && kinds_key(in, e, &st))
        return st;
    char known[800];
    known_keys(d, known, sizeof known);
    return bad(in, e, "unknown key (known: %s)", known);
}

/* ---- the key reference ------------------------------------------------- */

static void defaults(swim_scenario *sc, const char *file);

/* The unit a meaning ends with ("water current along x, m/s"), or "". */
static void unit_of(const char *key, const char *meaning, char *out, size_t size)
{
    const char *comma = meaning ? strrchr(meaning, ',') : NULL;
    size_t lead = meaning ? strcspn(meaning, ": ") : 0;
    size_t klen = strlen(key);
    out[0] = '\0';
    if (comma && comma[1] == ' ' && strlen(comma + 2) <= 10 && !strchr(comma + 2, ' '))
        snprintf(out, size, "%s", comma + 2);
    else if (meaning && lead > 0 && lead <= 8 && meaning[lead] == ':')
        snprintf(out, size, "%.*s", (int)lead, meaning); /* "s: how old ..." */
    else if (klen > 4 && strcmp(key + klen - 4, "_deg") == 0)
        snprintf(out, size, "deg");
}

/* One table key's entry, its default read from obj (NULL: "as [robot]"). */
static void doc_of(const char *section, const swim_key *k, const void *obj, swim_key_doc *d)
{
    memset(d, 0, sizeof *d);
    d->section = section;
    d->key = k->key;
    d->meaning = k->meaning ? k->meaning : "";
    unit_of(k->key, k->meaning, d->unit, sizeof d->unit);
    if (k->kind == SWIM_KEY_CHOICE) {
        swim_key_choices(k, d->type, sizeof d->type);
        const char *name = obj ? swim_key_get_name(k, obj) : NULL;
        snprintf(d->fallback, sizeof d->fallback, "%s", obj ? (name ? name : "") : "as [robot]");
        return;
    }
    snprintf(d->type, sizeof d->type, "%s", k->kind == SWIM_KEY_REAL ? "real" : "int");
    snprintf(d->range, sizeof d->range, k->kind == SWIM_KEY_REAL ? "%s%.10g, %.10g]" : "%s%.0f, %.0f]",
             k->min_open ? "(" : "[", k->min, k->max);
    char why[200];
    double v = obj ? swim_key_get(k, obj) : NAN;
    if (obj && !isfinite(v))
        snprintf(d->fallback, sizeof d->fallback, "none"); /* never, nowhere: unset */
    else if (obj && swim_key_check(k, v, why, sizeof why) != SWIM_OK)
        snprintf(d->fallback, sizeof d->fallback, "auto"); /* set from other keys when unset */
    else if (obj)
        snprintf(d->fallback, sizeof d->fallback, k->kind == SWIM_KEY_REAL ? "%.10g" : "%.0f", v);
    else
        snprintf(d->fallback, sizeof d->fallback, "as [robot]");
}

static int already(const swim_key_doc *d, int n, const char *section, const char *key)
{
    for (int i = 0; i < n; i++)
        if (strcmp(d[i].section, section) == 0 && strcmp(d[i].key, key) == 0)
            return 1;
    return 0;
}

int swim_scenario_key_docs(const char *section, swim_key_doc *out, int max)
{
    swim_scenario *sc = malloc(sizeof *sc);
    if (!sc)
        return -1;
    defaults(sc, "");
    swim_robot_preset("paper", &sc->robot); /* what [robot] starts from */
    int n = 0;
    for (size_t i = 0; i < sizeof section_defs / sizeof section_defs[0]; i++) {
        const section_def *d = &section_defs[i];
        if (section && strcmp(section, d->name) != 0)
            continue;
        for (size_t c = 0; c < d->custom.count && n < max; c++) {
            const custom_key *k = swim_names_at(&d->custom, c);
            swim_key_doc *o = &out[n++];
            memset(o, 0, sizeof *o);
            o->section = d->name;
            o->key = k->name;
            snprintf(o->type, sizeof o->type, "%s", k->form);
            snprintf(o->fallback, sizeof o->fallback, "%s", k->fallback);
            o->meaning = k->meaning;
        }
        for (int b = 0; b < 3 && d->bind[b].keys; b++) {
            const binding *bd = &d->bind[b];
            const void *obj = bd->target ? NULL : (const char *)sc + bd->offset;
            for (size_t k = 0; k < bd->keys->count && n < max; k++)
                if (!already(out, n, d->name, bd->keys->key[k].key))
                    doc_of(d->name, &bd->keys->key[k], obj, &out[n++]);
        }
        for (int t = 0; d->kinds && t < SWIM_CTRL_KINDS; t++) {
            const swim_controller_type *type = swim_controller_types[t];
            for (int p = 0; p < type->n_parts; p++) {
                const swim_settings_part *part = &type->parts[p];
                if (strcmp(part->section, d->name) != 0)
                    continue;
                const char *obj = (const char *)swim_ctrl_settings_of(&sc->ctrl, type) + part->offset;
                for (size_t k = 0; k < part->keys->count && n < max; k++)
                    if (!already(out, n, d->name, part->keys->key[k].key)) {
                        doc_of(d->name, &part->keys->key[k], obj, &out[n]);
                        out[n++].kind = type->name;
                    }
            }
        }
    }
    free(sc);
    return n;
}

int swim_scenario_section_known(const char *section)
{
    for (size_t i = 0; i < sizeof section_defs / sizeof section_defs[0]; i++)
        if (strcmp(section, section_defs[i].name) == 0)
            return 1;
    return 0;
}

int swim_scenario_key_repeatable(const char *section, const char *key)
{
    return (strcmp(section, "gait") == 0 && strcmp(key, "segment") == 0) ||
           (strcmp(section, "waypoints") == 0 && strcmp(key, "wp") == 0) ||
           (strcmp(section, "disturbance") == 0 && strcmp(key, "current_change") == 0) ||
           (strcmp(section, "plan") == 0 && strcmp(key, "step") == 0);
}

/* ---- checks across keys ------------------------------------------------ */

static const swim_ini_entry *last_entry(const swim_ini *ini, const char *section,
                                        const char *key)
{
    const swim_ini_entry *found = NULL;
    for (size_t i = 0; i < ini->count; i++)
        if (strcmp(ini->entry[i].section, section) == 0 && strcmp(ini->entry[i].key, key) == 0)
            found = &ini->entry[i];
    return found;
}

/* An error about [section] key at the line of e (the file if none). */
static swim_status refuse_at(interp *in, const swim_ini_entry *e, const char *section,
                             const char *key, const char *why)
{
    char where[SWIM_ORIGIN_MAX];
    if (e)
        swim_ini_where(e, where, sizeof where);
    else
        swim_ini_place(in->ini->file ? in->ini->file : "scenario", 0, where, sizeof where);
    swim_error_set(in->err, where, section, key, "%s", why);
    return SWIM_ERR_INVALID;
}

/* An error about [section] key at the line that gave it (the file if none). */
static swim_status refuse(interp *in, const char *section, const char *key, const char *why)
{
    return refuse_at(in, last_entry(in->ini, section, key), section, key, why);
}

/* An error about a constraint between keys: named at the key given last
 * (an override counts as after the file), the others with where they came
 * from (or "default"). keys: n pairs of section, key. */
static swim_status refuse_among(interp *in, const char *const (*keys)[2], int n, const char *why)
{
    const swim_ini_entry *at = NULL;
    int which = 0;
    for (int i = 0; i < n; i++) {
        const swim_ini_entry *e = last_entry(in->ini, keys[i][0], keys[i][1]);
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
        const swim_ini_entry *e = last_entry(in->ini, keys[i][0], keys[i][1]);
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
    return refuse_at(in, at, keys[which][0], keys[which][1], text);
}

typedef swim_status (*validator)(const void *obj, const char **bad_key, char *why, size_t size);

/* Each settings struct's _validate, called through one signature. */
#define VALIDATOR(name, type, fn)                                                      \
    static swim_status name(const void *obj, const char **bad_key, char *why, size_t size) \
    {                                                                                  \
        return fn((const type *)obj, bad_key, why, size);                              \
    }
VALIDATOR(robot_ok, swim_robot, swim_robot_validate)
VALIDATOR(servo_ok, swim_servo, swim_servo_validate)
VALIDATOR(sim_ok, swim_sim_settings, swim_sim_settings_validate)
VALIDATOR(steady_ok, swim_steady_settings, swim_steady_settings_validate)
VALIDATOR(route_ok, swim_route_settings, swim_route_settings_validate)
VALIDATOR(loop_ok, swim_loop_settings, swim_loop_settings_validate)
VALIDATOR(sensor_ok, swim_sensor_settings, swim_sensor_settings_validate)
VALIDATOR(faults_ok, swim_faults, swim_faults_validate)
VALIDATOR(link_ok, swim_link_settings, swim_link_settings_validate)
VALIDATOR(drive_ok, swim_drive_settings, swim_drive_settings_validate)
VALIDATOR(tracker_ok, swim_tracker_settings, swim_tracker_settings_validate)
VALIDATOR(tank_tracker_ok, swim_tank_tracker, swim_tank_tracker_validate)
VALIDATOR(tank_ok, swim_tank_settings, swim_tank_settings_validate)

static swim_status check(interp *in, const char *section, validator v, const void *obj)
{
    const char *key;
    char why[300];
    return v(obj, &key, why, sizeof why) == SWIM_OK ? SWIM_OK : refuse(in, section, key, why);
}

/* Every controller kind's settings, named at the section of their part. */
static swim_status check_kinds(interp *in)
{
    for (int k = 0; k < SWIM_CTRL_KINDS; k++) {
        const swim_controller_type *t = swim_controller_types[k];
        const char *section, *key;
        char why[300];
        if (t->settings_size &&
            swim_ctrl_settings_validate(t, swim_ctrl_settings_get(&in->sc->ctrl, t), &section,
                                        &key, why, sizeof why) != SWIM_OK)
            return refuse(in, section, key, why);
    }
    in->sc->controller = in->sc->kind->controller;
    return SWIM_OK;
}

static swim_status check_robot(interp *in, const char *section, swim_robot *r)
{
    /* The lift acts mid-flap (Sec. III): r_f follows L unless given. */
    if (!last_entry(in->ini, "robot", "flap_arm") &&
        !(strcmp(section, "plant") == 0 && last_entry(in->ini, "plant", "flap_arm")))
        r->flap_arm = 0.5 * r->flap_length;
    const char *key;
    char why[300];
    if (swim_robot_validate(r, &key, why, sizeof why) == SWIM_OK)
        return SWIM_OK;
    if (strcmp(key, "flap_open_deg") == 0 && r->flap_location + r->flap_open > M_PI / 2) {
        const char *const pair[2][2] = {{section, "flap_location_deg"}, {section, "flap_open_deg"}};
        return refuse_among(in, pair, 2, why);
    }
    return refuse(in, section, key, why);
}

static swim_status check_gait(interp *in)
{
    swim_scenario *sc = in->sc;
    char why[300];
    int seg;
    sc->gait.amplitude = sc->servo.amplitude;
    if (!in->gait_segments)
        swim_gait_add(&sc->gait, in->omega1, in->omega2, (int)in->cycles);
    if (swim_gait_validate(&sc->gait, sc->servo.max_rate, &seg, why, sizeof why) == SWIM_OK) {
        sc->sim.omega_ref = sc->gait.segment[0].omega1;
        return SWIM_OK;
    }
    /* a segment's line names itself; omega1 and omega2 are named with the
     * servo keys they are measured against, at whichever came last */
    if (in->gait_segments) {
        const swim_ini_entry *where = last_entry(in->ini, "gait", "segment");
        for (size_t i = 0, k = 0; i < in->ini->count; i++) {
            const swim_ini_entry *e = &in->ini->entry[i];
            if (strcmp(e->section, "gait") == 0 && strcmp(e->key, "segment") == 0 &&
                (int)k++ == seg)
                where = e;
        }
        return refuse_at(in, where, "gait", "segment", why);
    }
    const char *faster = in->omega2 > in->omega1 ? "omega2" : "omega1";
    const char *const keys[3][2] = {{"gait", faster}, {"servo", "max_rate"},
                                    {"servo", "amplitude_deg"}};
    return refuse_among(in, keys, 3, why);
}

static swim_status check_plant(interp *in)
{
    swim_scenario *sc = in->sc;
    sc->plant = sc->robot;
    for (size_t i = 0; i < swim_robot_keys.count; i++)
        if (in->plant_set[i]) {
            size_t off = swim_robot_keys.key[i].offset;
            *(double *)((char *)&sc->plant + off) = *(double *)((char *)&in->plant_delta + off);
        }
    if (!last_entry(in->ini, "plant", "flap_length"))
        return check(in, "plant", robot_ok, &sc->plant);
    return check_robot(in, "plant", &sc->plant);
}

static swim_status check_course(interp *in)
{
    swim_scenario *sc = in->sc;
    if (sc->n_waypoints > 0 && sc->plan.n > 0) {
        return refuse_at(in, in->plan_line, "plan", "step", "give [waypoints] or [plan], not both");
    }
    /* A waypoint on the start (or on the one before) makes a leg of no
     * length and no direction. */
    for (int i = 0; i < sc->n_waypoints; i++) {
        swim_point prev = i ? sc->waypoint[i - 1] : (swim_point){sc->initial.x, sc->initial.y};
        if (hypot(sc->waypoint[i].x - prev.x, sc->waypoint[i].y - prev.y) < 1e-9) {
            char why[100];
            snprintf(why, sizeof why, "waypoint %d is on the %s", i + 1,
                     i ? "waypoint before it" : "start point");
            return refuse_at(in, in->waypoint_line[i], "waypoints", "wp", why);
        }
    }
    return SWIM_OK;
}

static swim_status check_map(interp *in)
{
    swim_map_grid *g = &in->sc->map_grid;
    const char *key;
    char why[300];
    /* The map spans the servo's whole range unless told otherwise. */
    swim_map_grid_for_servo(g, &in->sc->servo);
    if (swim_map_grid_validate(g, &key, why, sizeof why) == SWIM_OK)
        return check(in, "map", steady_ok, &in->sc->steady);
    /* omega_min against the servo's limit: the key given is omega_min */
    if (strcmp(key, "omega_max") == 0 && !last_entry(in->ini, "map", "omega_max"))
        key = "omega_min";
    return refuse(in, "map", key, why);
}

/* The trajectory the scenario would write (about 160 bytes a row, a row
 * every sample_dt over the gait, or over max_time for a course) within
 * [sim] max_output_mb: a sample_dt of 1e-5 s over a long run is terabytes. */
static swim_status check_output_size(interp *in)
{
    const swim_scenario *sc = in->sc;
    double gait_s = 0, course_s = sc->n_waypoints > 0 || sc->plan.n > 0 ? sc->run.max_time : 0;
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
         course_s >= gait_s ? "max_time" : in->gait_segments ? "segment" : "cycles"}};
    return refuse_among(in, keys, 3, why);
}

static swim_status finish(interp *in)
{
    swim_scenario *sc = in->sc;
    swim_status st;
    sc->sim.water.seed = (unsigned long long)sc->sensor.seed; /* the gust's, with the sensor's */
    if ((st = check_robot(in, "robot", &sc->robot)) != SWIM_OK ||
        (st = check(in, "servo", servo_ok, &sc->servo)) != SWIM_OK ||
        (st = check_gait(in)) != SWIM_OK || (st = check_plant(in)) != SWIM_OK ||
        (st = check_course(in)) != SWIM_OK || (st = check_map(in)) != SWIM_OK ||
        (st = check(in, "sim", sim_ok, &sc->sim)) != SWIM_OK ||
        (st = check_kinds(in)) != SWIM_OK ||
        (st = check(in, "waypoints", route_ok, &sc->route)) != SWIM_OK ||
        (st = check(in, "run", loop_ok, &sc->run)) != SWIM_OK ||
        (st = check(in, "disturbance", sensor_ok, &sc->sensor)) != SWIM_OK ||
        (st = check(in, "faults", faults_ok, &sc->faults)) != SWIM_OK ||
        (st = check(in, "link", link_ok, &sc->link)) != SWIM_OK ||
        (st = check(in, "drive", drive_ok, &sc->drive)) != SWIM_OK ||
        (st = check(in, "tracker", tracker_ok, &sc->tracker)) != SWIM_OK ||
        (st = check(in, "tracker", tank_tracker_ok, &sc->tank_tracker)) != SWIM_OK ||
        (st = check(in, "tank", tank_ok, &sc->tank)) != SWIM_OK ||
        (st = check_output_size(in)) != SWIM_OK)
        return st;
    return SWIM_OK;
}

/* ---- reading ----------------------------------------------------------- */

static void defaults(swim_scenario *sc, const char *file)
{
    memset(sc, 0, sizeof *sc);
    snprintf(sc->path, sizeof sc->path, "%s", file);
    snprintf(sc->table_where, sizeof sc->table_where, "%s", file);
    snprintf(sc->firmware_where, sizeof sc->firmware_where, "%s", file);
    swim_servo_default(&sc->servo);
    swim_sim_settings_default(&sc->sim);
    swim_steady_settings_default(&sc->steady);
    swim_map_grid_default(&sc->map_grid);
    swim_ctrl_settings_default(&sc->ctrl);
    swim_plan_init(&sc->plan);
    swim_route_settings_default(&sc->route);
    swim_loop_settings_default(&sc->run);
    swim_sensor_settings_default(&sc->sensor);
    swim_faults_default(&sc->faults);
    swim_link_settings_default(&sc->link);
    swim_drive_settings_default(&sc->drive);
    swim_tracker_settings_default(&sc->tracker);
    swim_tank_tracker_default(&sc->tank_tracker);
    swim_tank_settings_default(&sc->tank);
    sc->reference_hz = 10;
    sc->kind = swim_names_find(&swim_run_kinds, "mpc");
    sc->controller = &swim_ctrl_mpc;
}

static swim_status apply_preset(interp *in)
{
    const swim_ini_entry *pe = last_entry(in->ini, "robot", "preset");
    const char *name = pe ? pe->value : "paper";
    if (swim_robot_preset(name, &in->sc->robot) != SWIM_OK)
        return bad(in, pe, "unknown preset '%s' (known: paper)", name);
    snprintf(in->sc->preset, sizeof in->sc->preset, "%s", name);
    return SWIM_OK;
}

/* Every (section, key) but the repeatable ones at most once: an open
 * addressing hash over the entries, so that a file of many keys is
 * checked in linear time. */
static swim_status check_duplicates(interp *in)
{
    const swim_ini *ini = in->ini;
    size_t cap = 64;
    while (cap < 2 * ini->count)
        cap *= 2;
    long *slot = malloc(sizeof(long) * cap);
    if (!slot) {
        swim_error_set(in->err, ini->file ? ini->file : "scenario", NULL, NULL, "out of memory");
        return SWIM_ERR_NOMEM;
    }
    for (size_t k = 0; k < cap; k++)
        slot[k] = -1;
    swim_status st = SWIM_OK;
    for (size_t i = 0; i < ini->count && st == SWIM_OK; i++) {
        const swim_ini_entry *e = &ini->entry[i];
        if (swim_scenario_key_repeatable(e->section, e->key))
            continue;
        uint64_t h = swim_fnv1a64(e->section, strlen(e->section) + 1);
        h = swim_fnv1a64_more(h, e->key, strlen(e->key));
        for (size_t k = (size_t)h & (cap - 1);; k = (k + 1) & (cap - 1)) {
            if (slot[k] < 0) {
                slot[k] = (long)i;
                break;
            }
            const swim_ini_entry *f = &ini->entry[slot[k]];
            if (strcmp(f->section, e->section) == 0 && strcmp(f->key, e->key) == 0) {
                char first[SWIM_ORIGIN_MAX];
                swim_ini_where(f, first, sizeof first);
                st = bad(in, e, "duplicate key (first given at %s)", first);
                break;
            }
        }
    }
    free(slot);
    return st;
}

/* The keys given, each once, for what a command does not use. */
static void note_given(swim_scenario *sc, const swim_ini_entry *e)
{
    char g[sizeof sc->given[0]];
    if (snprintf(g, sizeof g, "%s.%s", e->section, e->key) >= (int)sizeof g)
        return;
    for (int i = 0; i < sc->n_given; i++)
        if (strcmp(sc->given[i], g) == 0)
            return;
    if (sc->n_given < SWIM_SCENARIO_GIVEN)
        snprintf(sc->given[sc->n_given++], sizeof sc->given[0], "%s", g);
}

swim_status swim_scenario_from_ini(const swim_ini *ini, swim_scenario *sc, swim_error *err)
{
    defaults(sc, ini->file ? ini->file : "");
    static interp zero;
    interp in = zero;
    in.sc = sc;
    in.ini = ini;
    in.err = err;
    in.omega1 = in.omega2 = GAIT_OMEGA;
    in.cycles = GAIT_CYCLES;
    swim_status st;
    if ((st = check_duplicates(&in)) != SWIM_OK || (st = apply_preset(&in)) != SWIM_OK)
        return st;
    for (size_t i = 0; i < ini->count; i++) {
        const swim_ini_entry *e = &ini->entry[i];
        const section_def *def = swim_names_find(&sections, e->section);
        if (!def) {
            char known[200] = "";
            for (size_t k = 0; k < sections.count; k++)
                snprintf(known + strlen(known), sizeof known - strlen(known), "%s%s",
                         k ? ", " : "", swim_names_name(&sections, k));
            char where[SWIM_ORIGIN_MAX];
            swim_ini_where(e, where, sizeof where);
            swim_error_set(err, where, e->section, NULL, "unknown section (known: %s)", known);
            return SWIM_ERR_INVALID;
        }
        if ((st = apply_entry(&in, def, e)) != SWIM_OK)
            return st;
        note_given(sc, e);
    }
    return finish(&in);
}

int swim_scenario_given(const swim_scenario *sc, const char *section,
                        const swim_key_table *keys, const char *key, char *buf, size_t size)
{
    int n = 0;
    size_t len = strlen(section);
    buf[0] = '\0';
    for (int i = 0; i < sc->n_given; i++) {
        const char *g = sc->given[i];
        if (strncmp(g, section, len) != 0 || g[len] != '.' ||
            (keys && !swim_key_find(keys, g + len + 1)) || (key && strcmp(key, g + len + 1)))
            continue;
        size_t used = strlen(buf);
        snprintf(buf + used, size - used, "%s%s", n++ ? ", " : "", g + len + 1);
    }
    return n;
}

swim_status swim_scenario_load(const char *path, const char *const *overrides,
                               int n_overrides, swim_scenario *sc, swim_error *err)
{
    if (strlen(path) >= sizeof sc->path) {
        char where[SWIM_ORIGIN_MAX];
        swim_ini_place(path, 0, where, sizeof where);
        swim_error_set(err, where, NULL, NULL, "path too long (at most %zu characters)",
                       sizeof sc->path - 1);
        return SWIM_ERR_INVALID;
    }
    swim_ini ini;
    swim_ini_init(&ini);
    swim_status st = swim_ini_read_file(&ini, path, err);
    for (int i = 0; st == SWIM_OK && i < n_overrides; i++)
        st = swim_ini_override(&ini, overrides[i], swim_scenario_key_repeatable, err);
    if (st == SWIM_OK)
        st = swim_scenario_from_ini(&ini, sc, err);
    swim_ini_free(&ini);
    return st;
}
