/* Key tables: how the scenario keys of one settings struct map onto its
 * fields. Every settings struct (robot, servo, sim, map, mpc, ...) has a
 * table of these beside it; the scenario reader only looks keys up in
 * them, and the struct's _validate checks a filled struct against the same
 * table, so a range is written once.
 *
 *   REAL    a double, the user's value times to_si, in [min, max] (user units)
 *   INT     an int, a whole number in [min, max]
 *   LONG    a long, likewise
 *   CHOICE  a named value: an entry of a name table (SWIM_KEY_N: the
 *           field points at the entry; SWIM_KEY_E: the field is an enum,
 *           the entry's index), or one that parse() stores and name()
 *           reads back (SWIM_KEY_C; choices lists the names for messages);
 *           SWIM_KEY_B is the CHOICE of an int that is true or false
 *
 * Text is parsed elsewhere (format/swim_number.h, format/swim_section.h):
 * this module sees numbers and names. */
#ifndef SWIM_KEYS_H
#define SWIM_KEYS_H

#include <stddef.h>

#include "swim_names.h"
#include "swim_status.h"

typedef enum { SWIM_KEY_REAL = 0, SWIM_KEY_INT, SWIM_KEY_LONG, SWIM_KEY_CHOICE } swim_key_kind;

typedef struct {
    const char *key;
    swim_key_kind kind;
    size_t offset;
    double to_si;           /* REAL: SI value of one user unit */
    double min, max;        /* user units */
    int min_open;           /* 1: the minimum itself is not allowed */
    const char *unit;       /* REAL, INT, LONG: the user's unit ("s", "m/s", "deg"; "1" a
                             * pure number, "share" of 0..1, "count", "cycles") */
    const char *meaning;
    /* CHOICE: 1 when name is one of the choices (stored), else 0 (and why
     * may say more than "not one of"); name() is NULL for an unset field */
    int (*parse)(const char *name, void *field, char *why, size_t why_size);
    const char *(*name)(const void *field);
    const char *choices;    /* "rk8pd or dopri5" */
    const swim_names *names;    /* SWIM_KEY_N, SWIM_KEY_E: the table of the choices */
    int as_index;               /* SWIM_KEY_E: the field is an int (an enum), the index */
} swim_key;

/* Entries: offset is offsetof(struct, field); min_open 1 excludes min;
 * unit the user's (the value given times to_si is SI). */
#define SWIM_KEY_R(key, offset, to_si, min, max, min_open, unit, meaning)                \
    {key, SWIM_KEY_REAL, offset, to_si, min, max, min_open, unit, meaning, NULL, NULL, NULL,  \
     NULL, 0}
#define SWIM_KEY_I(key, offset, min, max, unit, meaning)                                 \
    {key, SWIM_KEY_INT, offset, 1.0, min, max, 0, unit, meaning, NULL, NULL, NULL, NULL, 0}
#define SWIM_KEY_L(key, offset, min, max, unit, meaning)                                 \
    {key, SWIM_KEY_LONG, offset, 1.0, min, max, 0, unit, meaning, NULL, NULL, NULL, NULL, 0}
#define SWIM_KEY_C(key, offset, parse, name, choices, meaning)                           \
    {key, SWIM_KEY_CHOICE, offset, 1.0, 0, 0, 0, NULL, meaning, parse, name, choices, NULL, 0}
#define SWIM_KEY_N(key, offset, names, meaning)                                          \
    {key, SWIM_KEY_CHOICE, offset, 1.0, 0, 0, 0, NULL, meaning, NULL, NULL, NULL, names, 0}
#define SWIM_KEY_E(key, offset, names, meaning)                                          \
    {key, SWIM_KEY_CHOICE, offset, 1.0, 0, 0, 0, NULL, meaning, NULL, NULL, NULL, names, 1}

#define SWIM_KEY_B(key, offset, meaning)                                                 \
    SWIM_KEY_C(key, offset, swim_key_bool_parse, swim_key_bool_name, "true or false", meaning)
int swim_key_bool_parse(const char *name, void *field, char *why, size_t why_size);
const char *swim_key_bool_name(const void *field);

/* A key table: the keys of one struct. */
typedef struct {
    const swim_key *key;
    size_t count;
} swim_key_table;

#define SWIM_KEY_TABLE(array) {array, sizeof array / sizeof array[0]}

const swim_key *swim_key_find(const swim_key_table *t, const char *key);

/* Checks a number (user units) against the key's range and, for INT and
 * LONG, that it is whole; on failure writes why (without the key). */
swim_status swim_key_check(const swim_key *k, double user_value, char *why, size_t why_size);

/* Checks and stores a number (REAL, INT, LONG) into the struct at obj. */
swim_status swim_key_set(const swim_key *k, void *obj, double user_value, char *why,
                         size_t why_size);

/* Parses and stores a name (CHOICE). */
swim_status swim_key_set_name(const swim_key *k, void *obj, const char *name, char *why,
                              size_t why_size);

/* A numeric field in user units; NAN for a CHOICE. */
double swim_key_get(const swim_key *k, const void *obj);

/* A CHOICE field's name (NULL when unset); its choices as "a, b or c". */
const char *swim_key_get_name(const swim_key *k, const void *obj);
void swim_key_choices(const swim_key *k, char *buf, size_t size);

/* Every field of a filled struct against its table; on failure *bad_key
 * names the key. */
swim_status swim_keys_validate(const swim_key_table *t, const void *obj, const char **bad_key,
                               char *why, size_t why_size);

/* "a, b, c" into buf (appended after what buf holds). */
void swim_keys_list(const swim_key_table *t, char *buf, size_t size);

#endif
