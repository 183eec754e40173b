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
#define SWIM_INI_MAX_ENTRIES 100000 /* more is no scenario: refused as it is read */
#define SWIM_ERR_MSG 1536
/* "file:line" with the file name cut from the left to fit, or
 * "-s section.key" */
#define SWIM_ORIGIN_MAX 320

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
/* A message that names no file:line (a folder, a run's end). */
void swim_error_text(swim_error *e, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

typedef struct {
    char *section, *key, *value;
    const char *file;       /* the swim_ini's file name */
    int line;               /* in it; 0 for an override */
    int from_override;
} swim_ini_entry;

typedef struct {
    swim_ini_entry *entry;
    size_t count, capacity;
    char *file;             /* where the entries came from ("-": standard input) */
} swim_ini;

/* The last entry of section.key (the one that counts), NULL when none. */
const swim_ini_entry *swim_ini_last(const swim_ini *ini, const char *section, const char *key);

/* Where an entry came from, for messages: "file:line" or "-s section.key". */
void swim_ini_where(const swim_ini_entry *e, char *buf, size_t size);
/* "name:line" (line 0: "name"), the name cut from the left to fit. */
void swim_ini_place(const char *name, int line, char *buf, size_t size);

/* A path the entry gives (value: all of it or one of its words): relative
 * to the folder of the file that gives it, as it stands when absolute or
 * given by -s (relative to where the command runs). 0 on success; -1 when
 * empty or longer than size - 1. */
int swim_ini_path(const swim_ini_entry *e, const char *value, char *out, size_t size);

void swim_ini_init(swim_ini *ini);
void swim_ini_free(swim_ini *ini);

/* Reads a whole file ("-": standard input). Malformed lines, overlong
 * lines, too many entries, a missing file: SWIM_ERR_INVALID (SWIM_ERR_IO
 * for an unreadable file) and err says where. */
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
