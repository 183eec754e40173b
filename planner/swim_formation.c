/* [fleet] and [formation NAME]: the keys, the checks across them, and a
 * formation's slots placed in the tank. */
#include "swim_formation.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "swim_assign.h"
#include "swim_number.h"

void swim_fleet_settings_default(swim_fleet_settings *f)
{
    memset(f, 0, sizeof *f);
    f->pursuit_time = 8;
    f->settle_time = 30;
    f->field_memory = 60;
    f->field_spacing = 0.25;
}

#define FLEET(f) offsetof(swim_fleet_settings, f)
static const swim_key fleet_keys[] = {
    SWIM_KEY_R("separation", FLEET(separation), 1.0, 0, 100, 0, "m",
               "the least distance between two robots' centres the fleet keeps (0: three "
               "[robot] radius)"),
    SWIM_KEY_B("stop_on_contact", FLEET(stop_on_contact),
               "end the run at the first contact (centres closer than two radii)"),
    SWIM_KEY_R("speed", FLEET(speed), 1.0, 0, 10, 0, "m/s",
               "the formation's speed over ground along its waypoints (0: half the robot's "
               "top speed)"),
    SWIM_KEY_R("pursuit_time", FLEET(pursuit_time), 1.0, 0.5, 1e4, 0, "s",
               "a robot off its slot closes the gap over about this time"),
    SWIM_KEY_R("settle_time", FLEET(settle_time), 1.0, 0, 1e5, 0, "s",
               "after a change of formation, the longest the fleet is in transition (not "
               "counted in the formation error)"),
    SWIM_KEY_R("field_memory", FLEET(field_memory), 1.0, 1, 1e6, 0, "s",
               "the robots' current estimates of the last this long make the fleet's field"),
    SWIM_KEY_R("field_spacing", FLEET(field_spacing), 1.0, 0.01, 1e3, 0, "m",
               "between the points of current_field.csv's grid"),
};
static const swim_key_table fleet_key_table = SWIM_KEY_TABLE(fleet_keys);

static swim_status robot_key(void *obj, const swim_ini_entry *e, char *why, size_t size)
{
    swim_fleet_settings *f = obj;
    double v[3];
    if (swim_parse_doubles(e->value, ' ', v, 3) != 3) {
        snprintf(why, size, "'%s' is not 'x y theta_deg' (three finite numbers: m, m, deg)",
                 e->value);
        return SWIM_ERR_INVALID;
    }
    if (fabs(v[0]) > 1e5 || fabs(v[1]) > 1e5 || fabs(v[2]) > 3600) {
        snprintf(why, size, "'%s' is farther than 1e5 m or turned more than 3600 deg", e->value);
        return SWIM_ERR_INVALID;
    }
    if (f->n >= SWIM_FLEET_MAX) {
        snprintf(why, size, "more than %d robots", SWIM_FLEET_MAX);
        return SWIM_ERR_INVALID;
    }
    f->x[f->n] = v[0];
    f->y[f->n] = v[1];
    f->line[f->n] = e->line;
    f->heading[f->n++] = v[2] * M_PI / 180;
    return SWIM_OK;
}

/* plant = INDEX KEY VALUE: its key is checked when the robot's plant is
 * made (the [plant] keys are the model's). */
static swim_status plant_key(void *obj, const swim_ini_entry *e, char *why, size_t size)
{
    swim_fleet_settings *f = obj;
    char idx[32], key[64], value[96], extra[8];
    int n = sscanf(e->value, "%31s %63s %95s %7s", idx, key, value, extra);
    long robot;
    char *end;
    if (n != 3) {
        snprintf(why, size, "'%s' is not 'index key value' (a robot from 1, a [plant] key, "
                 "its value)", e->value);
        return SWIM_ERR_INVALID;
    }
    robot = strtol(idx, &end, 10);
    if (*end || robot < 1 || robot > SWIM_FLEET_MAX) {
        snprintf(why, size, "'%s' is not a robot's index (1 to %d)", idx, SWIM_FLEET_MAX);
        return SWIM_ERR_INVALID;
    }
    if (strlen(key) >= sizeof f->plant[0].key || strlen(value) >= sizeof f->plant[0].value) {
        snprintf(why, size, "'%s': the key or its value is too long", e->value);
        return SWIM_ERR_INVALID;
    }
    if (f->n_plant >= SWIM_FLEET_PLANT_MAX) {
        snprintf(why, size, "more than %d plant keys", SWIM_FLEET_PLANT_MAX);
        return SWIM_ERR_INVALID;
    }
    swim_fleet_plant_key *p = &f->plant[f->n_plant++];
    p->robot = (int)robot - 1;
    snprintf(p->key, sizeof p->key, "%.47s", key); /* lengths checked above */
    snprintf(p->value, sizeof p->value, "%.63s", value);
    swim_ini_where(e, p->where, sizeof p->where);
    return SWIM_OK;
}

/* port = INDEX PATH: the path as a [link] port is (relative to the file) */
static swim_status port_key(void *obj, const swim_ini_entry *e, char *why, size_t size)
{
    swim_fleet_settings *f = obj;
    char idx[32], extra[8];
    char path[SWIM_FLEET_PORT_MAX + 8];
    int n = sscanf(e->value, "%31s %167s %7s", idx, path, extra);
    char *end;
    long robot = n >= 1 ? strtol(idx, &end, 10) : 0;
    if (n != 2 || *end || robot < 1 || robot > SWIM_FLEET_MAX) {
        snprintf(why, size, "'%s' is not 'index path' (a robot from 1 to %d, its serial port)",
                 e->value, SWIM_FLEET_MAX);
        return SWIM_ERR_INVALID;
    }
    char full[SWIM_FLEET_PORT_MAX];
    if (swim_ini_path(e, path, full, sizeof full) != 0) {
        snprintf(why, size, "the path must be 1..%d characters", SWIM_FLEET_PORT_MAX - 1);
        return SWIM_ERR_INVALID;
    }
    if (f->port[robot - 1][0]) {
        snprintf(why, size, "robot %ld's port is given twice", robot);
        return SWIM_ERR_INVALID;
    }
    snprintf(f->port[robot - 1], SWIM_FLEET_PORT_MAX, "%s", full);
    f->port_line[robot - 1] = e->line;
    return SWIM_OK;
}

static const swim_custom_key fleet_custom[] = {
    {"port", port_key, "INDEX PATH", "", "",
     "repeatable, swim drive and swim tank: robot INDEX (from 1)'s serial port", 1},
    {"robot", robot_key, "X Y THETA_DEG", "m, deg", "",
     "repeatable: a robot of the fleet, at its start pose", 1},
    {"plant", plant_key, "INDEX KEY VALUE", "", "",
     "repeatable: robot INDEX (from 1)'s plant has [plant] KEY = VALUE", 1},
};

SWIM_SECTION_DEFAULTS(fleet, swim_fleet_settings_default)
const swim_section_part swim_fleet_part = {"fleet", &fleet_key_table,
                                           SWIM_CUSTOM_KEYS(fleet_custom), fleet_defaults, NULL};

int swim_formation_section(const char *section)
{
    return strncmp(section, "formation ", 10) == 0;
}

const swim_formation *swim_formation_find(const swim_fleet_settings *f, const char *name)
{
    for (int i = 0; i < f->n_formations; i++)
        if (strcmp(f->formation[i].name, name) == 0)
            return &f->formation[i];
    return NULL;
}

static swim_status slot_key(void *obj, const swim_ini_entry *e, char *why, size_t size)
{
    swim_fleet_settings *f = obj;
    const char *name = e->section + 10;
    while (*name == ' ')
        name++;
    size_t len = strlen(name);
    while (len && name[len - 1] == ' ')
        len--;
    if (!swim_route_is_name(name, len)) {
        snprintf(why, size, "'%.*s' is not a formation's name (a letter, then letters, digits, "
                 "_ and -; under %d)", (int)(len < 60 ? len : 60), name, SWIM_NAME_MAX);
        return SWIM_ERR_INVALID;
    }
    double v[2];
    if (swim_parse_doubles(e->value, ' ', v, 2) != 2 || fabs(v[0]) > 1e4 || fabs(v[1]) > 1e4) {
        snprintf(why, size, "'%s' is not 'dx dy' (two finite numbers, m, within 1e4)", e->value);
        return SWIM_ERR_INVALID;
    }
    swim_formation *fm = NULL;
    for (int i = 0; i < f->n_formations && !fm; i++)
        if (strlen(f->formation[i].name) == len && strncmp(f->formation[i].name, name, len) == 0)
            fm = &f->formation[i];
    if (!fm) {
        if (f->n_formations >= SWIM_FORMATIONS_MAX) {
            snprintf(why, size, "more than %d formations", SWIM_FORMATIONS_MAX);
            return SWIM_ERR_INVALID;
        }
        fm = &f->formation[f->n_formations++];
        snprintf(fm->name, sizeof fm->name, "%.*s", (int)len, name);
        fm->n = 0;
        fm->line = e->line;
    }
    if (fm->n >= SWIM_FLEET_MAX) {
        snprintf(why, size, "more than %d slots", SWIM_FLEET_MAX);
        return SWIM_ERR_INVALID;
    }
    fm->slot[fm->n++] = (swim_point){v[0], v[1]};
    return SWIM_OK;
}

static const swim_custom_key formation_custom[] = {
    {"slot", slot_key, "DX DY", "m", "",
     "repeatable: a slot of the formation, DX to the right of its heading and DY along it, "
     "from its reference point (one a robot)", 1},
};
const swim_section_part swim_formation_part = {"formation NAME", NULL,
                                               SWIM_CUSTOM_KEYS(formation_custom), NULL, NULL};

swim_status swim_formation_entry(swim_fleet_settings *f, const swim_ini_entry *e, char *why,
                                 size_t size)
{
    if (strcmp(e->key, "slot") != 0) {
        snprintf(why, size, "unknown key (known: slot)");
        return SWIM_ERR_INVALID;
    }
    return slot_key(f, e, why, size);
}

swim_status swim_formation_assign(const swim_point *from, const swim_point *slot, int n,
                                  int *to)
{
    double *cost = calloc((size_t)n * (size_t)n, sizeof *cost);
    if (!cost)
        return SWIM_ERR_NOMEM;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            double dx = slot[j].x - from[i].x, dy = slot[j].y - from[i].y;
            cost[(long)i * n + j] = dx * dx + dy * dy;
        }
    swim_status st = swim_assign(cost, n, to);
    free(cost);
    return st;
}

swim_point swim_formation_place(swim_point ref, double heading, swim_point slot)
{
    double c = cos(heading), s = sin(heading);
    /* right of the heading (cos, sin), along it (-sin, cos) */
    return (swim_point){ref.x + slot.x * c - slot.y * s, ref.y + slot.x * s + slot.y * c};
}

static swim_status at_place(swim_fleet_place *at, const char *section, const char *key,
                            int line)
{
    snprintf(at->section, sizeof at->section, "%s", section);
    at->key = key;
    at->line = line;
    return SWIM_ERR_INVALID;
}

swim_status swim_fleet_check(const swim_fleet_settings *f, const swim_waypoints *w,
                             double separation, swim_fleet_place *at, char *why, size_t size)
{
    at_place(at, "fleet", "robot", 0);
    if (f->n < 1) {
        snprintf(why, size, "a fleet has robots: robot = X Y THETA_DEG, one line a robot");
        return SWIM_ERR_INVALID;
    }
    for (int i = 0; i < f->n_plant; i++)
        if (f->plant[i].robot >= f->n) {
            snprintf(why, size, "names robot %d of %d", f->plant[i].robot + 1, f->n);
            /* plant's line is in its where */
            return at_place(at, "fleet", "plant", -1 - i);
        }
    if (w->n < 1) {
        snprintf(why, size, "a fleet's waypoints are its formation's path: wp = X Y NAME, the "
                 "first with a formation");
        return at_place(at, "waypoints", "wp", 0);
    }
    for (int k = 0; k < w->n; k++) {
        const char *name = w->formation[k];
        if (k == 0 && !name[0]) {
            snprintf(why, size, "the first waypoint names the fleet's formation (wp = X Y NAME)");
            return at_place(at, "waypoints", "wp", w->line[k]);
        }
        if (!name[0])
            continue;
        const swim_formation *fm = swim_formation_find(f, name);
        if (!fm) {
            char known[300] = "";
            for (int i = 0; i < f->n_formations; i++)
                snprintf(known + strlen(known), sizeof known - strlen(known), "%s%s",
                         i ? ", " : "", f->formation[i].name);
            snprintf(why, size, "no [formation %s] (known: %s)", name, known[0] ? known : "none");
            return at_place(at, "waypoints", "wp", w->line[k]);
        }
        char section[SWIM_NAME_MAX + 16];
        snprintf(section, sizeof section, "formation %s", name);
        if (fm->n != f->n) {
            snprintf(why, size, "%d slots for %d robots", fm->n, f->n);
            return at_place(at, section, "slot", fm->line);
        }
        for (int a = 0; a < fm->n; a++)
            for (int b = a + 1; b < fm->n; b++) {
                double d = hypot(fm->slot[a].x - fm->slot[b].x, fm->slot[a].y - fm->slot[b].y);
                if (d < separation) {
                    snprintf(why, size, "slots %d and %d are %.3g m apart, under the "
                             "separation %.3g m", a + 1, b + 1, d, separation);
                    return at_place(at, section, "slot", fm->line);
                }
            }
    }
    for (int a = 0; a < f->n; a++)
        for (int b = a + 1; b < f->n; b++) {
            double d = hypot(f->x[a] - f->x[b], f->y[a] - f->y[b]);
            if (d < separation) {
                snprintf(why, size, "robots %d and %d start %.3g m apart, under the separation "
                         "%.3g m", a + 1, b + 1, d, separation);
                return at_place(at, "fleet", "robot", f->line[b]);
            }
        }
    return SWIM_OK;
}
