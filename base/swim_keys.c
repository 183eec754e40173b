/* Key tables: lookup, range checks and typed stores for settings structs. */
#include "swim_keys.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

const swim_key *swim_key_find(const swim_key_table *t, const char *key)
{
    for (size_t i = 0; i < t->count; i++)
        if (strcmp(t->key[i].key, key) == 0)
            return &t->key[i];
    return NULL;
}

swim_status swim_key_check(const swim_key *k, double v, char *why, size_t size)
{
    if (!isfinite(v)) {
        snprintf(why, size, "must be a finite number");
        return SWIM_ERR_INVALID;
    }
    int low = k->min_open ? !(v > k->min) : !(v >= k->min);
    if (low || v > k->max) {
        /* the unit after the range, when the number has one */
        int unit = k->unit && *k->unit && strcmp(k->unit, "1") && strcmp(k->unit, "share") &&
                   strcmp(k->unit, "count");
        snprintf(why, size, "%g is out of range: need %s%g and <= %g%s%s (%s)", v,
                 k->min_open ? "> " : ">= ", k->min, k->max, unit ? " " : "",
                 unit ? k->unit : "", k->meaning);
        return SWIM_ERR_INVALID;
    }
    if ((k->kind == SWIM_KEY_INT || k->kind == SWIM_KEY_LONG) && v != floor(v)) {
        snprintf(why, size, "%g is not a whole number (%s)", v, k->meaning);
        return SWIM_ERR_INVALID;
    }
    return SWIM_OK;
}

swim_status swim_key_set(const swim_key *k, void *obj, double v, char *why, size_t size)
{
    if (k->kind == SWIM_KEY_CHOICE) {
        char choices[400];
        swim_key_choices(k, choices, sizeof choices);
        snprintf(why, size, "is one of %s, not a number", choices);
        return SWIM_ERR_INVALID;
    }
    swim_status st = swim_key_check(k, v, why, size);
    if (st != SWIM_OK)
        return st;
    char *field = (char *)obj + k->offset;
    if (k->kind == SWIM_KEY_REAL)
        *(double *)field = v * k->to_si;
    else if (k->kind == SWIM_KEY_INT)
        *(int *)field = (int)v;
    else
        *(long *)field = (long)v;
    return SWIM_OK;
}

/* A named CHOICE: the entry, or its index, into the field. */
static int set_named(const swim_key *k, void *field, const char *name, char *why, size_t size)
{
    const void *e = swim_names_parse(k->names, name, why, size);
    if (!e)
        return 0;
    if (k->as_index) {
        int i = (int)swim_names_index_of(k->names, e);
        memcpy(field, &i, sizeof i);
    } else {
        memcpy(field, &e, sizeof e);
    }
    return 1;
}

swim_status swim_key_set_name(const swim_key *k, void *obj, const char *name, char *why,
                              size_t size)
{
    why[0] = '\0';
    void *field = (char *)obj + k->offset;
    int ok = k->kind == SWIM_KEY_CHOICE &&
             (k->names ? set_named(k, field, name, why, size) : k->parse(name, field, why, size));
    if (!ok) {
        if (!why[0]) {
            char choices[400];
            swim_key_choices(k, choices, sizeof choices);
            snprintf(why, size, "'%s' is not %s", name, choices);
        }
        return SWIM_ERR_INVALID;
    }
    return SWIM_OK;
}

const char *swim_key_get_name(const swim_key *k, const void *obj)
{
    const void *field = (const char *)obj + k->offset;
    if (k->kind != SWIM_KEY_CHOICE)
        return NULL;
    if (!k->names)
        return k->name(field);
    if (k->as_index) {
        int i;
        memcpy(&i, field, sizeof i);
        return i >= 0 && (size_t)i < k->names->count ? swim_names_name(k->names, (size_t)i) : NULL;
    }
    const void *e;
    memcpy(&e, field, sizeof e);
    long i = swim_names_index_of(k->names, e);
    return i < 0 ? NULL : swim_names_name(k->names, (size_t)i);
}

void swim_key_choices(const swim_key *k, char *buf, size_t size)
{
    if (k->names)
        swim_names_list(k->names, buf, size);
    else
        snprintf(buf, size, "%s", k->choices ? k->choices : "");
}

double swim_key_get(const swim_key *k, const void *obj)
{
    const char *field = (const char *)obj + k->offset;
    switch (k->kind) {
    case SWIM_KEY_REAL: return *(const double *)field / k->to_si;
    case SWIM_KEY_INT: return *(const int *)field;
    case SWIM_KEY_LONG: return (double)*(const long *)field;
    case SWIM_KEY_CHOICE: break;
    }
    return NAN;
}

swim_status swim_keys_validate(const swim_key_table *t, const void *obj, const char **bad_key,
                               char *why, size_t size)
{
    for (size_t i = 0; i < t->count; i++) {
        const swim_key *k = &t->key[i];
        swim_status st = SWIM_OK;
        if (k->kind == SWIM_KEY_CHOICE) {
            if (!swim_key_get_name(k, obj)) {
                char choices[400];
                swim_key_choices(k, choices, sizeof choices);
                snprintf(why, size, "is not set to one of %s", choices);
                st = SWIM_ERR_INVALID;
            }
        } else {
            st = swim_key_check(k, swim_key_get(k, obj), why, size);
        }
        if (st != SWIM_OK) {
            *bad_key = k->key;
            return st;
        }
    }
    return SWIM_OK;
}

void swim_keys_list(const swim_key_table *t, char *buf, size_t size)
{
    size_t n = strlen(buf);
    for (size_t i = 0; i < t->count && n < size; i++)
        n += (size_t)snprintf(buf + n, size - n, "%s%s", n ? ", " : "", t->key[i].key);
}

int swim_key_bool_parse(const char *name, void *field, char *why, size_t why_size)
{
    (void)why;
    (void)why_size;
    int v = strcmp(name, "true") == 0 ? 1 : strcmp(name, "false") == 0 ? 0 : -1;
    if (v >= 0)
        *(int *)field = v;
    return v >= 0;
}

const char *swim_key_bool_name(const void *field)
{
    int v = *(const int *)field;
    return v == 1 ? "true" : v == 0 ? "false" : NULL;
}
