/* A part's keys of one INI section: each part (the model, the planner, a
 * controller, the board, the drive, ...) exports its sections beside the
 * settings struct they fill, so that adding a key touches only its part:
 *
 *   keys      its key table (numbers and names: swim_keys.h), checked and
 *             stored by one rule;
 *   custom    its keys of other forms ("X Y", "T VX VY", a path, a URL),
 *             each read by the part's own callback, with what the key
 *             reference says of them;
 *   defaults  the struct's defaults, and validate its checks once filled.
 *
 * A reader (run/'s scenario, the fit's file) hands each entry of a
 * section to the parts it has for it, in turn: the first that knows the
 * key takes it. Several parts may share a section ([controller],
 * [disturbance], [tracker]), each with its own struct. */
#ifndef SWIM_SECTION_H
#define SWIM_SECTION_H

#include "swim_ini.h"
#include "swim_keys.h"

typedef struct {
    const char *key;
    /* e's value into obj (the part's struct): SWIM_OK, or SWIM_ERR_INVALID
     * and why (without the file:line, section or key: the reader's) */
    swim_status (*parse)(void *obj, const swim_ini_entry *e, char *why, size_t why_size);
    const char *form;       /* its form for the reference: "X Y", "path", "T [DURATION]" */
    const char *unit;       /* its numbers' unit, "" when it has none */
    const char *fallback;   /* its default as text, "" when none */
    const char *meaning;
    int repeatable;         /* may be given more than once */
} swim_custom_key;

typedef struct {
    const char *section;                /* "robot", without brackets */
    const swim_key_table *keys;         /* may be NULL */
    const swim_custom_key *custom;      /* may be NULL */
    size_t n_custom;
    void (*defaults)(void *obj);        /* may be NULL: the reader's struct has them */
    swim_status (*validate)(const void *obj, const char **bad_key, char *why,
                            size_t why_size);   /* NULL: its key table's ranges */
} swim_section_part;

#define SWIM_CUSTOM_KEYS(array) array, sizeof array / sizeof array[0]

/* A part's callbacks from its struct's own functions: name##_defaults
 * calls fn(struct), name##_ok fn(struct, bad_key, why, size). */
#define SWIM_SECTION_DEFAULTS(name, fn)                                                       \
    static void name##_defaults(void *obj)                                                    \
    {                                                                                         \
        fn(obj);                                                                              \
    }
#define SWIM_SECTION_VALIDATE(name, fn)                                                       \
    static swim_status name##_ok(const void *obj, const char **bad_key, char *why,            \
                                 size_t size)                                                 \
    {                                                                                         \
        return fn(obj, bad_key, why, size);                                                   \
    }

/* The part's checks of a filled struct: its validate, or its key table's
 * ranges when it has none (SWIM_OK, or SWIM_ERR_INVALID with bad_key and
 * why). */
swim_status swim_section_validate(const swim_section_part *p, const void *obj,
                                  const char **bad_key, char *why, size_t why_size);

/* The key of the part called key: its table's (*table_key) or a custom one
 * (*custom); 0 when the part has none of that name. */
int swim_section_find(const swim_section_part *p, const char *key, const swim_key **table_key,
                      const swim_custom_key **custom);

/* e into the part's struct at obj. 0: not the part's key; 1: taken; -1:
 * refused (err names e's file:line, section and key). */
int swim_section_apply(const swim_section_part *p, void *obj, const swim_ini_entry *e,
                       swim_error *err);

/* One entry's value into the struct at obj as its table key says (every
 * reader of INI files with key tables); err names file:line. */
swim_status swim_section_set_key(const swim_ini_entry *e, const swim_key *k, void *obj,
                                 swim_error *err);

/* The part's keys, custom first, appended to buf as "a, b, c". */
void swim_section_list(const swim_section_part *p, char *buf, size_t size);

/* One key of the reference (swim help keys, docs/scenario-keys.md, the
 * man page): made from the key tables themselves, so it cannot drift. */
typedef struct {
    const char *section, *key;
    char type[160];         /* real, int, "a, b or c", or a form such as "X Y" */
    char unit[16];          /* the key's unit, or "" (a name, a path) */
    char range[64];         /* "[0, 10]", "(0, 1]", or "" */
    char fallback[96];      /* the default, "" when none, "as [robot]" for [plant] */
    const char *meaning;
    const char *kind;       /* the controller kind whose key it is, or NULL */
} swim_key_doc;

/* A table key's entry, its default read from obj (NULL: fallback is
 * "as [robot]"). */
void swim_section_doc_key(const char *section, const swim_key *k, const void *obj,
                          swim_key_doc *d);
void swim_section_doc_custom(const char *section, const swim_custom_key *k, swim_key_doc *d);

#endif
