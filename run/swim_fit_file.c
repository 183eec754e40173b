/* Reading FIT.ini and its experiments. The robot, servo and integrator
 * keys are a scenario's, read by the scenario reader together with each
 * experiment's entries, so that its gait is checked against FIT.ini's
 * servo and every error names the line that gave the value. */
#include "swim_fit_file.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "swim_names.h"
#include "swim_number.h"
#include "swim_pulses_io.h"
#include "swim_scenario.h"
#include "swim_track_io.h"

typedef struct {
    swim_fit_config *cfg;
    const swim_ini *ini;
    swim_error *err;
    swim_ini own;                   /* [robot], [servo], [sim] entries, borrowed */
    const swim_ini_entry *free_line;
    int offset_slot;                /* the time offset's free key, -1: none */
    int offset_each;                /* time_offset_each: one per experiment */
    int start_pose;                 /* start_pose: each experiment's start corrected */
    const swim_ini_entry *bound_line[SWIM_FIT_MAX_FREE];
    const swim_ini_entry *exp_line[SWIM_FIT_MAX_EXPERIMENTS];
    swim_scenario *sc;
} reader;

__attribute__((format(printf, 3, 4)))
static swim_status bad(reader *r, const swim_ini_entry *e, const char *fmt, ...)
{
    char where[SWIM_ORIGIN_MAX];
    if (e)
        swim_ini_where(e, where, sizeof where);
    else
        swim_ini_place(r->ini->file ? r->ini->file : "fit file", 0, where, sizeof where);
    va_list ap;
    va_start(ap, fmt);
    swim_error_vset(r->err, where, e ? e->section : "fit", e ? e->key : NULL, fmt, ap);
    va_end(ap);
    return SWIM_ERR_INVALID;
}

int swim_fit_key_repeatable(const char *section, const char *key)
{
    return strcmp(section, "fit") == 0 &&
           (strcmp(key, "experiment") == 0 || strcmp(key, "bound") == 0);
}

/* ---- [fit] ------------------------------------------------------------- */

static swim_status free_keys(reader *r, const swim_ini_entry *e)
{
    swim_fit_settings *set = &r->cfg->set;
    char copy[SWIM_INI_MAX_LINE + 1], *save = NULL;
    snprintf(copy, sizeof copy, "%s", e->value);
    set->n_free = 0;
    for (char *tok = strtok_r(copy, " \t", &save); tok; tok = strtok_r(NULL, " \t", &save)) {
        if (strcmp(tok, "time_offset") == 0 || strcmp(tok, "time_offset_each") == 0) {
            if (r->offset_slot >= 0)
                return bad(r, e, "time_offset and time_offset_each: name one (a clock for all "
                                 "experiments, or one for each)");
            if (set->n_free == SWIM_FIT_MAX_FREE)
                return bad(r, e, "more than %d keys", SWIM_FIT_MAX_FREE);
            r->offset_slot = set->n_free;
            r->offset_each = tok[11] != '\0';
            swim_fit_set_offset(set, set->n_free++, -1, -SWIM_FIT_OFFSET_BOUND,
                                SWIM_FIT_OFFSET_BOUND);
            continue;
        }
        if (strcmp(tok, "start_pose") == 0) {
            if (r->start_pose)
                return bad(r, e, "start_pose named twice");
            r->start_pose = 1;
            continue;
        }
        const swim_key *k = swim_key_find(&swim_robot_keys, tok);
        if (!k) /* servo_rate: another name for the servo's max_rate */
            k = swim_key_find(&swim_fit_extra_keys,
                              strcmp(tok, "servo_rate") == 0 ? "max_rate" : tok);
        if (!k || k->kind != SWIM_KEY_REAL) {
            char known[600] = "", extra[200] = "";
            swim_keys_list(&swim_robot_keys, known, sizeof known);
            swim_keys_list(&swim_fit_extra_keys, extra, sizeof extra);
            return bad(r, e, "'%s' is not a numeric robot key, one of %s, nor time_offset, "
                             "time_offset_each, start_pose (robot keys: %s)", tok, extra, known);
        }
        for (int j = 0; j < set->n_free; j++)
            if (set->key[j] == k)
                return bad(r, e, "%s named twice", tok);
        if (set->n_free == SWIM_FIT_MAX_FREE)
            return bad(r, e, "more than %d keys", SWIM_FIT_MAX_FREE);
        set->key[set->n_free] = k;
        set->lo[set->n_free] = k->min;
        set->hi[set->n_free] = k->max;
        set->n_free++;
    }
    if (set->n_free == 0 && !r->start_pose)
        return bad(r, e, "names no key");
    r->free_line = e;
    return SWIM_OK;
}

static swim_status bound_key(reader *r, const swim_ini_entry *e)
{
    swim_fit_settings *set = &r->cfg->set;
    char key[64], a[64], b[64], extra[2];
    double lo, hi;
    if (sscanf(e->value, "%63s %63s %63s %1s", key, a, b, extra) != 3 ||
        !swim_parse_double(a, &lo) || !swim_parse_double(b, &hi))
        return bad(r, e, "'%s' is not 'KEY LO HI' (a robot key and two finite numbers)",
                   e->value);
    /* time_offset bounds every experiment's offset when each has one */
    int all_offsets = r->offset_each && strcmp(key, "time_offset") == 0, found = 0;
    if (!(lo < hi))
        return bad(r, e, "LO %g is not below HI %g", lo, hi);
    for (int j = 0; j < set->n_free; j++) {
        if (all_offsets ? set->key[j] || set->kind[j] != SWIM_FIT_PARAM_TIME
                        : strcmp(swim_fit_name(set, j), key) != 0)
            continue;
        const swim_key *k = set->key[j];
        if (r->bound_line[j]) {
            char first[SWIM_ORIGIN_MAX];
            swim_ini_where(r->bound_line[j], first, sizeof first);
            return bad(r, e, "a bound for %s is given twice (first at %s)", swim_fit_name(set, j),
                       first);
        }
        double min = k ? k->min : -SWIM_FIT_OFFSET_MAX, max = k ? k->max : SWIM_FIT_OFFSET_MAX;
        if (lo < min || hi > max)
            return bad(r, e, "(%g, %g) reaches outside the range of %s, %g..%g", lo, hi, key,
                       min, max);
        set->lo[j] = lo;
        set->hi[j] = hi;
        r->bound_line[j] = e;
        r->cfg->bound_given[j] = 1;
        found = 1;
    }
    if (!found)
        return bad(r, e, "%s is not a free key (give it in [fit] free)", key);
    return SWIM_OK;
}

static swim_status experiment_key(reader *r, const swim_ini_entry *e)
{
    swim_fit_config *cfg = r->cfg;
    char a[SWIM_FIT_PATH], b[SWIM_FIT_PATH], extra[2];
    if (strlen(e->value) >= sizeof a ||
        sscanf(e->value, "%1023s %1023s %1s", a, b, extra) != 2)
        return bad(r, e, "'%s' is not 'SCENARIO.ini DATA.csv' (two paths without blanks)",
                   e->value);
    if (cfg->n_exp == SWIM_FIT_MAX_EXPERIMENTS)
        return bad(r, e, "more than %d experiments", SWIM_FIT_MAX_EXPERIMENTS);
    int i = cfg->n_exp;
    if (swim_ini_path(e, a, cfg->scenario[i], sizeof cfg->scenario[i]) != 0 ||
        swim_ini_path(e, b, cfg->data[i], sizeof cfg->data[i]) != 0)
        return bad(r, e, "a path is longer than %d characters", SWIM_FIT_PATH - 1);
    r->exp_line[i] = e;
    cfg->n_exp++;
    return SWIM_OK;
}

/* Every [fit] entry but the bounds (read once the free keys are known). */
static swim_status fit_entry(reader *r, const swim_ini_entry *e, const swim_ini_entry **seen)
{
    if (!swim_fit_key_repeatable(e->section, e->key)) {
        /* a numeric key's slot is its row in the table, free's the last */
        const swim_key *k = swim_key_find(&swim_fit_keys, e->key);
        size_t slot = k ? (size_t)(k - swim_fit_keys.key) : swim_fit_keys.count;
        if (!k && strcmp(e->key, "free") != 0) {
            char known[400] = "free, bound, experiment, ", hint[100];
            swim_keys_list(&swim_fit_keys, known, sizeof known);
            swim_did_you_mean(e->key, known, hint, sizeof hint);
            return bad(r, e, "unknown key%s (known: %s)", hint, known);
        }
        if (seen[slot]) {
            char first[SWIM_ORIGIN_MAX];
            swim_ini_where(seen[slot], first, sizeof first);
            return bad(r, e, "duplicate key (first given at %s)", first);
        }
        seen[slot] = e;
        return k ? swim_section_set_key(e, k, &r->cfg->set, r->err) : free_keys(r, e);
    }
    return strcmp(e->key, "experiment") == 0 ? experiment_key(r, e) : SWIM_OK;
}

/* time_offset_each: the free key named so becomes one offset per
 * experiment, once they are all counted. */
static swim_status one_offset_each(reader *r)
{
    swim_fit_settings *set = &r->cfg->set;
    int n_exp = r->cfg->n_exp, slot = r->offset_slot;
    if (n_exp == 0)
        return SWIM_OK; /* read_all says there is none */
    if (set->n_free - 1 + n_exp > SWIM_FIT_MAX_FREE)
        return bad(r, r->free_line, "time_offset_each for %d experiments makes more than %d free "
                                    "keys", n_exp, SWIM_FIT_MAX_FREE);
    for (int j = set->n_free - 1; j > slot; j--) { /* make room after the slot */
        set->key[j + n_exp - 1] = set->key[j];
        set->offset_of[j + n_exp - 1] = set->offset_of[j];
        memcpy(set->offset_name[j + n_exp - 1], set->offset_name[j], sizeof set->offset_name[j]);
        set->lo[j + n_exp - 1] = set->lo[j];
        set->hi[j + n_exp - 1] = set->hi[j];
    }
    for (int e = 0; e < n_exp; e++)
        swim_fit_set_offset(set, slot + e, e, -SWIM_FIT_OFFSET_BOUND, SWIM_FIT_OFFSET_BOUND);
    set->n_free += n_exp - 1;
    return SWIM_OK;
}

/* ---- the file ---------------------------------------------------------- */

static swim_status sort_entries(reader *r)
{
    const swim_ini *ini = r->ini;
    r->own.entry = malloc(sizeof *r->own.entry * (ini->count ? ini->count : 1));
    if (!r->own.entry)
        return bad(r, NULL, "out of memory");
    r->own.file = ini->file;
    /* robot, servo and sim are the scenario reader's; fit is the fit's own */
    static const struct {
        const char *name;
        int fit;
    } fit_sections[] = {{"robot", 0}, {"servo", 0}, {"sim", 0}, {"fit", 1}};
    static const swim_names known = SWIM_NAMES(fit_sections);
    const swim_ini_entry *seen[16] = {0};
    for (size_t i = 0; i < ini->count; i++) {
        const swim_ini_entry *e = &ini->entry[i];
        swim_status st = SWIM_OK;
        long which = swim_names_index(&known, e->section);
        if (which >= 0 && !fit_sections[which].fit)
            r->own.entry[r->own.count++] = *e;
        else if (which >= 0)
            st = fit_entry(r, e, seen);
        else {
            char where[SWIM_ORIGIN_MAX];
            swim_ini_where(e, where, sizeof where);
            swim_error_set(r->err, where, e->section, NULL,
                           "unknown section (known: robot, servo, sim, fit; the gait, start "
                           "pose and current are each experiment's)");
            st = SWIM_ERR_INVALID;
        }
        if (st != SWIM_OK)
            return st;
    }
    if (r->offset_each) {
        swim_status st = one_offset_each(r);
        if (st != SWIM_OK)
            return st;
    }
    if (r->start_pose) { /* three a experiment: x, y and heading, after the others */
        swim_fit_settings *set = &r->cfg->set;
        if (set->n_free + 3 * r->cfg->n_exp > SWIM_FIT_MAX_FREE)
            return bad(r, r->free_line, "start_pose for %d experiments makes more than %d free "
                                        "keys", r->cfg->n_exp, SWIM_FIT_MAX_FREE);
        for (int x = 0; x < r->cfg->n_exp; x++)
            for (int kind = SWIM_FIT_PARAM_START_X; kind <= SWIM_FIT_PARAM_START_HEADING; kind++)
                swim_fit_set_start(set, set->n_free++, x, kind);
    }
    for (size_t i = 0; i < ini->count; i++)
        if (strcmp(ini->entry[i].section, "fit") == 0 && strcmp(ini->entry[i].key, "bound") == 0) {
            swim_status st = bound_key(r, &ini->entry[i]);
            if (st != SWIM_OK)
                return st;
        }
    return SWIM_OK;
}

static void default_free(swim_fit_settings *set)
{
    static const char *const keys[] = {"lift_coeff", "drag_coeff", "inertia_total"};
    set->n_free = 3;
    for (int j = 0; j < 3; j++) {
        set->key[j] = swim_key_find(&swim_robot_keys, keys[j]);
        set->lo[j] = set->key[j]->min;
        set->hi[j] = set->key[j]->max;
    }
}

/* What an experiment's sections may hold: its gait, start pose and
 * current; a section that belongs to FIT.ini is named whole (no key). */
static const struct {
    const char *name;
    int whole;              /* refused as a section */
    const char *why;        /* NULL: allowed */
} experiment_sections[] = {
    {"gait", 0, NULL},
    {"initial", 0, NULL},
    {"disturbance", 0, "only current_x and current_y have a meaning in an experiment (the "
                       "tracker's noise is [fit] position_sigma, heading_sigma_deg)"},
    {"robot", 1, "the robot is the fit file's: an experiment gives only [gait], [initial] and "
                 "[disturbance] current_x, current_y"},
    {"servo", 1, "the robot is the fit file's: an experiment gives only [gait], [initial] and "
                 "[disturbance] current_x, current_y"},
    {"plant", 1, "the robot is the fit file's: an experiment gives only [gait], [initial] and "
                 "[disturbance] current_x, current_y"},
    {"sim", 1, "the integrator is the fit file's [sim]"},
    {"record", 0, NULL},
};
static const swim_names experiment_section_names = SWIM_NAMES(experiment_sections);

/* An experiment's scenario says what was swum: its gait, start pose and
 * current. Anything else belongs to FIT.ini or has no meaning here. */
static swim_status check_experiment_entries(reader *r, const swim_ini *x)
{
    for (size_t i = 0; i < x->count; i++) {
        const swim_ini_entry *e = &x->entry[i];
        long k = swim_names_index(&experiment_section_names, e->section);
        if (k >= 0 && !experiment_sections[k].why)
            continue;
        if (k >= 0 && !experiment_sections[k].whole &&
            (strcmp(e->key, "current_x") == 0 || strcmp(e->key, "current_y") == 0))
            continue;
        int whole = k >= 0 && experiment_sections[k].whole;
        const char *why = k >= 0 ? experiment_sections[k].why
                                 : "has no meaning in an experiment (it gives [gait], [initial] "
                                   "and [disturbance] current_x, current_y)";
        char where[SWIM_ORIGIN_MAX];
        swim_ini_where(e, where, sizeof where);
        swim_error_set(r->err, where, e->section, whole ? NULL : e->key, "%s", why);
        return SWIM_ERR_INVALID;
    }
    return SWIM_OK;
}

/* [record]: what the board told the servo (swim drive, swim run with a
 * board), read here: the scenario reader has no such section. */
static const char *const record_numbers[] = {"duration", "max_width_us", "cycles", "switched",
                                             "lost", "pulses_late", "tracker_latency",
                                             "clock_rate"};

/* A path given relative to the folder of the file that names it. */
static void beside(const char *file, const char *path, char *out, size_t size)
{
    const char *slash = strrchr(file, '/');
    if (path[0] == '/' || !slash)
        snprintf(out, size, "%s", path);
    else
        snprintf(out, size, "%.*s/%s", (int)(slash - file), file, path);
}

static swim_status inexact_list(reader *r, const swim_ini_entry *e, int i)
{
    swim_fit_experiment *ex = &r->cfg->exp[i];
    char copy[SWIM_INI_MAX_LINE + 1], *save = NULL;
    snprintf(copy, sizeof copy, "%s", e->value);
    long *list = malloc(sizeof *list * (strlen(copy) / 2 + 1));
    if (!list)
        return bad(r, e, "out of memory");
    r->cfg->own_inexact[i] = list;
    for (char *tok = strtok_r(copy, " \t", &save); tok; tok = strtok_r(NULL, " \t", &save)) {
        long v;
        if (!swim_parse_int(tok, 1, 1000000000, &v))
            return bad(r, e, "'%s' is not a cycle's number (1, 2, ...)", tok);
        list[ex->n_inexact++] = v;
    }
    ex->inexact = list;
    return SWIM_OK;
}

static swim_status record_entry(reader *r, const swim_ini_entry *e, int i, double *num)
{
    swim_fit_config *cfg = r->cfg;
    if (strcmp(e->key, "pulses") == 0) {
        char path[SWIM_FIT_PATH];
        beside(cfg->scenario[i], e->value, path, sizeof path);
        memcpy(cfg->pulses[i], path, sizeof path);
        return SWIM_OK;
    }
    if (strcmp(e->key, "inexact") == 0)
        return inexact_list(r, e, i);
    for (size_t k = 0; k < sizeof record_numbers / sizeof *record_numbers; k++)
        if (strcmp(e->key, record_numbers[k]) == 0) {
            if (!swim_parse_double(e->value, &num[k]) || num[k] < 0)
                return bad(r, e, "'%s' is not a number >= 0", e->value);
            return SWIM_OK;
        }
    static const char known[] = "pulses, inexact, duration, max_width_us, cycles, switched, "
                                "lost, pulses_late, tracker_latency, clock_rate";
    char hint[100];
    swim_did_you_mean(e->key, known, hint, sizeof hint);
    return bad(r, e, "unknown key%s (known: %s)", hint, known);
}

/* The experiment's [record] entries out of x (the rest stays for the
 * scenario reader), its pulses read. */
static swim_status take_record(reader *r, swim_ini *x, int i)
{
    swim_fit_experiment *ex = &r->cfg->exp[i];
    double num[8] = {0, 0, 0, 0, 0, 0, NAN, 1};
    size_t kept = 0;
    swim_status st = SWIM_OK;
    const swim_ini_entry *first = NULL;
    for (size_t k = 0; k < x->count && st == SWIM_OK; k++) {
        if (strcmp(x->entry[k].section, "record") != 0) {
            x->entry[kept++] = x->entry[k];
            continue;
        }
        first = first ? first : &x->entry[k];
        st = record_entry(r, &x->entry[k], i, num);
    }
    x->count = kept; /* the entries' strings are the ini's own, freed with it */
    if (st != SWIM_OK || !first)
        return st;
    if (!r->cfg->pulses[i][0])
        return bad(r, first, "a [record] names its pulses (pulses = servo.csv)");
    if (!(num[0] > 0) || !(num[1] > 0))
        return bad(r, first, "a [record] gives its duration and max_width_us");
    long n;
    st = swim_pulses_read(r->cfg->pulses[i], &r->cfg->own_pulse[i], &n, r->err);
    if (st == SWIM_ERR_IO) {
        char why[SWIM_ERR_MSG];
        snprintf(why, sizeof why, "%s", r->err->msg);
        st = bad(r, first, "%s", why);
    }
    if (st != SWIM_OK)
        return st;
    ex->pulse = r->cfg->own_pulse[i];
    ex->n_pulse = n;
    ex->duration = num[0];
    ex->max_width = num[1] * 1e-6;
    ex->switched = (long)num[3];
    ex->latency = num[6];
    return SWIM_OK;
}

/* FIT.ini's robot, servo and integrator entries with the experiment's,
 * through the scenario reader. */
static swim_status load_experiment(reader *r, int i)
{
    swim_fit_config *cfg = r->cfg;
    swim_ini x;
    swim_ini_init(&x);
    swim_status st = swim_ini_read_file(&x, cfg->scenario[i], r->err);
    if (st == SWIM_ERR_IO) {
        char why[SWIM_ERR_MSG];
        snprintf(why, sizeof why, "%s", r->err->msg);
        st = bad(r, r->exp_line[i], "%s", why);
    }
    if (st == SWIM_OK)
        st = check_experiment_entries(r, &x);
    cfg->exp[i].latency = NAN;
    if (st == SWIM_OK)
        st = take_record(r, &x, i);
    swim_ini merged = {0};
    if (st == SWIM_OK) {
        merged.entry = malloc(sizeof *merged.entry * (r->own.count + x.count + 1));
        if (!merged.entry)
            st = bad(r, r->exp_line[i], "out of memory");
    }
    if (st == SWIM_OK) {
        memcpy(merged.entry, r->own.entry, sizeof *merged.entry * r->own.count);
        memcpy(merged.entry + r->own.count, x.entry, sizeof *x.entry * x.count);
        merged.count = r->own.count + x.count;
        merged.file = x.file;
        st = swim_scenario_from_ini(&merged, r->sc, r->err);
    }
    if (st == SWIM_OK && !r->sc->gait_given)
        st = bad(r, r->exp_line[i], "%s has no [gait]: an experiment says what the servo did",
                 cfg->scenario[i]);
    if (st == SWIM_OK) {
        swim_fit_experiment *ex = &cfg->exp[i];
        ex->name = cfg->scenario[i];
        ex->gait = r->sc->gait;
        ex->start = r->sc->initial;
        ex->current_x = r->sc->sim.current_x;
        ex->current_y = r->sc->sim.current_y;
        st = swim_track_read(cfg->data[i], swim_fit_experiment_duration(ex), cfg->scenario[i],
                             &ex->track, r->err);
        if (st == SWIM_ERR_IO) {
            char why[SWIM_ERR_MSG];
            snprintf(why, sizeof why, "%s", r->err->msg);
            st = bad(r, r->exp_line[i], "%s", why);
        }
        double v = st == SWIM_OK ? swim_track_typical_speed(&ex->track) : NAN;
        if (v > SWIM_TRACK_SPEED_LIMIT)
            st = bad(r, r->exp_line[i],
                     "%s: the robot would swim %.3g m/s (over a second, in the median): are the "
                     "positions in mm or cm? DATA.csv holds metres",
                     cfg->data[i], v);
        double w = st == SWIM_OK ? swim_track_typical_turn_rate(&ex->track) : NAN;
        if (w > SWIM_TRACK_TURN_RATE_LIMIT)
            st = bad(r, r->exp_line[i],
                     "%s: theta would turn %.3g rad/s (over 0.1 s, in the median): is it in "
                     "degrees? DATA.csv holds radians", cfg->data[i], w);
    }
    free(merged.entry);
    swim_ini_free(&x);
    return st;
}

/* The start robot and integrator, once the experiments have been read. */
static swim_status take_robot(reader *r)
{
    swim_fit_config *cfg = r->cfg;
    cfg->robot = r->sc->robot;
    cfg->servo = r->sc->servo;
    swim_fit_settings *set = &cfg->set;
    double rtol = set->sim.rtol, atol = set->sim.atol;
    set->sim = r->sc->sim;
    set->sim.current_x = set->sim.current_y = 0; /* each experiment's own */
    set->extras.max_rate = cfg->servo.max_rate;
    if (swim_fit_frees_current(set)) { /* from the first experiment's, the same water */
        set->extras.current_x = cfg->exp[0].current_x;
        set->extras.current_y = cfg->exp[0].current_y;
    }
    /* finite differences need a tighter integrator than a swim does */
    if (!swim_ini_last(&r->own, "sim", "rtol"))
        set->sim.rtol = rtol;
    if (!swim_ini_last(&r->own, "sim", "atol"))
        set->sim.atol = atol;
    for (int j = 0; j < set->n_free; j++) {
        double v = swim_fit_start_value(set, &cfg->robot, j);
        const char *name = swim_fit_name(set, j);
        if (!(v > set->lo[j] && v < set->hi[j]))
            return bad(r, r->bound_line[j] ? r->bound_line[j] : r->free_line,
                       "the start value %g of %s is not inside its bound (%g, %g): give %s %s "
                       "inside it, or a [fit] bound = %s LO HI around it",
                       v, name, set->lo[j], set->hi[j], set->key[j] ? "[robot]" : "[fit]",
                       set->key[j] ? name : "time_offset", set->key[j] ? name : "time_offset");
    }
    return SWIM_OK;
}

static swim_status read_all(reader *r)
{
    swim_fit_config *cfg = r->cfg;
    swim_status st = sort_entries(r);
    if (st != SWIM_OK)
        return st;
    if (cfg->set.n_free == 0)
        default_free(&cfg->set);
    const char *bad_key;
    char why[300];
    if (swim_fit_settings_validate(&cfg->set, &bad_key, why, sizeof why) != SWIM_OK)
        return bad(r, NULL, "%s: %s", bad_key, why);
    if (cfg->n_exp == 0)
        return bad(r, NULL, "no experiment: give at least one 'experiment = SCENARIO.ini DATA.csv'");
    if (!(r->sc = malloc(sizeof *r->sc)))
        return bad(r, NULL, "out of memory");
    for (int i = 0; i < cfg->n_exp && st == SWIM_OK; i++)
        st = load_experiment(r, i);
    return st == SWIM_OK ? take_robot(r) : st;
}

swim_status swim_fit_config_load(const char *path, const char *const *overrides, int n_overrides,
                                 swim_fit_config *cfg, swim_error *err)
{
    memset(cfg, 0, sizeof *cfg);
    swim_fit_settings_default(&cfg->set);
    if (strlen(path) >= sizeof cfg->path) {
        char where[SWIM_ORIGIN_MAX];
        swim_ini_place(path, 0, where, sizeof where);
        swim_error_set(err, where, NULL, NULL, "path too long (at most %zu characters)",
                       sizeof cfg->path - 1);
        return SWIM_ERR_INVALID;
    }
    snprintf(cfg->path, sizeof cfg->path, "%s", path);
    swim_ini ini;
    swim_ini_init(&ini);
    swim_status st = swim_ini_read_file(&ini, path, err);
    for (int i = 0; st == SWIM_OK && i < n_overrides; i++)
        st = swim_ini_override(&ini, overrides[i], swim_fit_key_repeatable, err);
    reader r = {.cfg = cfg, .ini = &ini, .err = err, .offset_slot = -1};
    if (st == SWIM_OK)
        st = read_all(&r);
    free(r.own.entry);
    free(r.sc);
    swim_ini_free(&ini);
    if (st != SWIM_OK)
        swim_fit_config_free(cfg);
    return st;
}

void swim_fit_config_free(swim_fit_config *cfg)
{
    for (int i = 0; i < SWIM_FIT_MAX_EXPERIMENTS; i++) {
        swim_track_free(&cfg->exp[i].track);
        free(cfg->own_pulse[i]);
        free(cfg->own_inexact[i]);
        cfg->own_pulse[i] = NULL;
        cfg->own_inexact[i] = NULL;
    }
}
