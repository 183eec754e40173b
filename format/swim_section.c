/* A part's keys of a section: finding, applying, listing and documenting. */
#include "swim_section.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "swim_number.h"

int swim_section_find(const swim_section_part *p, const char *key, const swim_key **table_key,
                      const swim_custom_key **custom)
{
    *table_key = NULL;
    *custom = NULL;
    for (size_t i = 0; i < p->n_custom; i++)
        if (strcmp(p->custom[i].key, key) == 0) {
            *custom = &p->custom[i];
            return 1;
        }
    if (p->keys && (*table_key = swim_key_find(p->keys, key)))
        return 1;
    return 0;
}

swim_status swim_section_set_key(const swim_ini_entry *e, const swim_key *k, void *obj,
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

int swim_section_apply(const swim_section_part *p, void *obj, const swim_ini_entry *e,
                       swim_error *err)
{
    const swim_key *k;
    const swim_custom_key *c;
    if (strcmp(p->section, e->section) != 0 || !swim_section_find(p, e->key, &k, &c))
        return 0;
    if (k)
        return swim_section_set_key(e, k, obj, err) == SWIM_OK ? 1 : -1;
    char why[400] = "";
    if (c->parse(obj, e, why, sizeof why) == SWIM_OK)
        return 1;
    char where[SWIM_ORIGIN_MAX];
    swim_ini_where(e, where, sizeof where);
    swim_error_set(err, where, e->section, e->key, "%s", why);
    return -1;
}

swim_status swim_section_validate(const swim_section_part *p, const void *obj,
                                  const char **bad_key, char *why, size_t why_size)
{
    if (p->validate)
        return p->validate(obj, bad_key, why, why_size);
    return p->keys ? swim_keys_validate(p->keys, obj, bad_key, why, why_size) : SWIM_OK;
}

void swim_section_list(const swim_section_part *p, char *buf, size_t size)
{
    for (size_t i = 0; i < p->n_custom; i++) {
        size_t used = strlen(buf);
        snprintf(buf + used, size - used, "%s%s", used ? ", " : "", p->custom[i].key);
    }
    if (p->keys)
        swim_keys_list(p->keys, buf, size);
}

void swim_section_doc_key(const char *section, const swim_key *k, const void *obj,
                          swim_key_doc *d)
{
    memset(d, 0, sizeof *d);
    d->section = section;
    d->key = k->key;
    d->meaning = k->meaning ? k->meaning : "";
    snprintf(d->unit, sizeof d->unit, "%s", k->unit ? k->unit : "");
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

void swim_section_doc_custom(const char *section, const swim_custom_key *k, swim_key_doc *d)
{
    memset(d, 0, sizeof *d);
    d->section = section;
    d->key = k->key;
    snprintf(d->type, sizeof d->type, "%s", k->form);
    snprintf(d->unit, sizeof d->unit, "%s", k->unit ? k->unit : "");
    snprintf(d->fallback, sizeof d->fallback, "%s", k->fallback ? k->fallback : "");
    d->meaning = k->meaning ? k->meaning : "";
}
