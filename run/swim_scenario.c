/* Scenario files: each entry handed to the part that knows its key (the
 * parts and sections are swim_scenario_parts.c's), the presets first; the
 * checks across parts are swim_scenario_checks.c's, the key reference
 * swim_key_docs.c's. */
#include "swim_scenario.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "swim_checked.h"
#include "swim_names.h"
#include "swim_scenario_parts.h"

const void *swim_scenario_ctrl_settings(const swim_scenario *sc, const swim_controller_type *t)
{
    return swim_ctrl_settings_get(&sc->ctrl, t);
}

const swim_ctrl_mpc_settings *swim_scenario_mpc(const swim_scenario *sc)
{
    return swim_scenario_ctrl_settings(sc, &swim_ctrl_mpc);
}

const swim_robot *swim_scenario_map_robot(const swim_scenario *sc)
{
    int oracle = sc->controller == &swim_ctrl_mpc && swim_scenario_mpc(sc)->estimator.truth;
    return oracle ? &sc->plant : &sc->robot;
}

int swim_scenario_section_known(const char *section)
{
    for (size_t i = 0; i < swim_scenario_n_sections; i++)
        if (strcmp(section, swim_scenario_sections[i].name) == 0)
            return 1;
    return 0;
}

int swim_scenario_key_repeatable(const char *section, const char *key)
{
    const swim_key *k;
    const swim_custom_key *c;
    if (swim_formation_section(section))
        section = swim_formation_part.section;
    for (size_t i = 0; i < swim_scenario_n_parts; i++) {
        const swim_section_part *p = swim_scenario_parts[i].part;
        if (strcmp(p->section, section) == 0 && swim_section_find(p, key, &k, &c))
            return c && c->repeatable;
    }
    return 0;
}

/* ---- reading ----------------------------------------------------------------- */

static swim_status bad_at(swim_error *err, const swim_ini_entry *e, const char *why)
{
    char where[SWIM_ORIGIN_MAX];
    swim_ini_where(e, where, sizeof where);
    swim_error_set(err, where, e->section, e->key, "%s", why);
    return SWIM_ERR_INVALID;
}

/* A key of the controller kinds' settings in this section: set in every
 * kind that has it (each kind owns its settings). 0 when none has it. */
static int kinds_key(swim_scenario *sc, const swim_ini_entry *e, swim_error *err,
                     swim_status *st)
{
    int found = 0;
    for (int k = 0; k < SWIM_CTRL_KINDS && *st == SWIM_OK; k++) {
        const swim_controller_type *t = swim_controller_types[k];
        for (int p = 0; p < t->n_parts && *st == SWIM_OK; p++) {
            const swim_settings_part *part = &t->parts[p];
            if (strcmp(part->part->section, e->section) != 0)
                continue;
            char *obj = (char *)swim_ctrl_settings_of(&sc->ctrl, t) + part->offset;
            int r = swim_section_apply(part->part, obj, e, err);
            if (r < 0)
                *st = SWIM_ERR_INVALID;
            found |= r != 0;
        }
    }
    return found;
}

/* The keys a section knows, for the message about one it does not. */
static void known_keys(const swim_scenario_section *s, char *known, size_t size)
{
    known[0] = '\0';
    for (size_t i = 0; i < swim_scenario_n_parts; i++)
        if (strcmp(swim_scenario_parts[i].part->section, s->name) == 0)
            swim_section_list(swim_scenario_parts[i].part, known, size);
    for (int k = 0; s->kinds && k < SWIM_CTRL_KINDS; k++)
        for (int p = 0; p < swim_controller_types[k]->n_parts; p++)
            if (strcmp(swim_controller_types[k]->parts[p].part->section, s->name) == 0)
                swim_section_list(swim_controller_types[k]->parts[p].part, known, size);
}

/* An entry to the first part that knows its key, or the kinds'. */
static swim_status apply_entry(swim_scenario *sc, const swim_scenario_section *s,
                               const swim_ini_entry *e, swim_error *err)
{
    for (size_t i = 0; i < swim_scenario_n_parts; i++) {
        const swim_bound_part *b = &swim_scenario_parts[i];
        int r = swim_section_apply(b->part, swim_scenario_part_obj(sc, b), e, err);
        if (r)
            return r > 0 ? SWIM_OK : SWIM_ERR_INVALID;
    }
    swim_status st = SWIM_OK;
    if (s->kinds && kinds_key(sc, e, err, &st))
        return st;
    char known[800], why[1000], hint[100];
    known_keys(s, known, sizeof known);
    swim_did_you_mean(e->key, known, hint, sizeof hint);
    snprintf(why, sizeof why, "unknown key%s (known: %s)", hint, known);
    return bad_at(err, e, why);
}

/* [robot] preset, before any robot key: the keys given are over it. */
static swim_status apply_preset(swim_scenario *sc, const swim_ini *ini, swim_error *err)
{
    const swim_ini_entry *pe = swim_ini_last(ini, "robot", "preset");
    const char *name = pe ? pe->value : "paper";
    if (swim_robot_preset(name, &sc->robot) != SWIM_OK) {
        char why[100];
        snprintf(why, sizeof why, "unknown preset '%s' (known: paper)", name);
        return bad_at(err, pe, why);
    }
    snprintf(sc->preset, sizeof sc->preset, "%s", name);
    return SWIM_OK;
}

/* Every (section, key) but the repeatable ones at most once: an open
 * addressing hash over the entries, so that a file of many keys is
 * checked in linear time. */
static swim_status check_duplicates(const swim_ini *ini, swim_error *err)
{
    size_t cap = 64;
    while (cap < 2 * ini->count)
        cap *= 2;
    long *slot = malloc(sizeof(long) * cap);
    if (!slot) {
        swim_error_set(err, ini->file ? ini->file : "scenario", NULL, NULL, "out of memory");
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
                char first[SWIM_ORIGIN_MAX], why[SWIM_ORIGIN_MAX + 40];
                swim_ini_where(f, first, sizeof first);
                snprintf(why, sizeof why, "duplicate key (first given at %s)", first);
                st = bad_at(err, e, why);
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

static const swim_scenario_section *section_of(const char *name)
{
    if (swim_formation_section(name))
        name = swim_formation_part.section;
    for (size_t i = 0; i < swim_scenario_n_sections; i++)
        if (strcmp(name, swim_scenario_sections[i].name) == 0)
            return &swim_scenario_sections[i];
    return NULL;
}

swim_status swim_scenario_from_ini(const swim_ini *ini, swim_scenario *sc, swim_error *err)
{
    swim_scenario_defaults(sc, ini->file ? ini->file : "");
    swim_status st;
    if ((st = check_duplicates(ini, err)) != SWIM_OK || (st = apply_preset(sc, ini, err)) != SWIM_OK)
        return st;
    for (size_t i = 0; i < ini->count; i++) {
        const swim_ini_entry *e = &ini->entry[i];
        const swim_scenario_section *s = section_of(e->section);
        if (!s) {
            char known[200] = "", where[SWIM_ORIGIN_MAX];
            for (size_t k = 0; k < swim_scenario_n_sections; k++)
                snprintf(known + strlen(known), sizeof known - strlen(known), "%s%s",
                         k ? ", " : "", swim_scenario_sections[k].name);
            char hint[100];
            swim_ini_where(e, where, sizeof where);
            swim_did_you_mean(e->section, known, hint, sizeof hint);
            swim_error_set(err, where, e->section, NULL, "unknown section%s (known: %s)", hint,
                           known);
            return SWIM_ERR_INVALID;
        }
        if (swim_formation_section(e->section)) { /* its section names the formation */
            char why[300];
            if (swim_formation_entry(&sc->fleet, e, why, sizeof why) != SWIM_OK)
                return bad_at(err, e, why);
        } else if ((st = apply_entry(sc, s, e, err)) != SWIM_OK) {
            return st;
        }
        note_given(sc, e);
    }
    return swim_scenario_check(sc, ini, err);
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
