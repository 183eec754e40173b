/* Scenario files as a list of (section, key, value) entries that remember
 * where they came from, read with inih. Command-line overrides
 * (`-s section.key=value`) are merged into the same list, so every later
 * error can name its origin: "file:line" or "-s section.key". */
#ifndef SWIM_INI_H
#define SWIM_INI_H

#include <stdarg.h>
#include <stddef.h>
#include "swim_status.h"

#define SWIM_INI_MAX_LINE 512
#define SWIM_ERR_MSG 1536
#define SWIM_ORIGIN_MAX (SWIM_INI_MAX_LINE + 300)

typedef struct {
    char msg[SWIM_ERR_MSG];
} swim_error;

/* Writes "where: [section] key: message" (section/key may be NULL). */
void swim_error_set(swim_error *e, const char *where, const char *section,
                    const char *key, const char *fmt, ...)
    __attribute__((format(printf, 5, 6)));
void swim_error_vset(swim_error *e, const char *where, const char *section,
                     const char *key, const char *fmt, va_list ap)
    __attribute__((format(printf, 5, 0)));

typedef struct {
    char *section, *key, *value;
    char origin[SWIM_ORIGIN_MAX]; /* "file:line" or "-s section.key" */
    int from_override;
} swim_ini_entry;

typedef struct {
    swim_ini_entry *entry;
    size_t count, capacity;
    char file[256];         /* where the entries came from */
} swim_ini;

void swim_ini_init(swim_ini *ini);
void swim_ini_free(swim_ini *ini);

/* Reads a whole file. Malformed lines, overlong lines, a missing file:
 * SWIM_ERR_INVALID (SWIM_ERR_IO for an unreadable file) and err says where. */
swim_status swim_ini_read_file(swim_ini *ini, const char *path, swim_error *err);
/* The same for text in memory (tests, fuzzing); name is used in messages. */
swim_status swim_ini_read_string(swim_ini *ini, const char *name,
                                 const char *text, swim_error *err);

/* Applies "section.key=value". For a repeatable key the first override
 * replaces all entries of the file, later ones append. */
swim_status swim_ini_override(swim_ini *ini, const char *assignment,
                              int (*repeatable)(const char *section,
                                                const char *key),
                              swim_error *err);

#endif
