/* INI entries read with inih that remember file:line, and -s overrides. */
#include "swim_ini.h"

#include <ctype.h>
#include <errno.h>
#include <ini.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void swim_error_set(swim_error *e, const char *where, const char *section,
                    const char *key, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    swim_error_vset(e, where, section, key, fmt, ap);
    va_end(ap);
}

void swim_error_vset(swim_error *e, const char *where, const char *section,
                     const char *key, const char *fmt, va_list ap)
{
    char body[SWIM_ERR_MSG / 2];
    vsnprintf(body, sizeof body, fmt, ap);
    if (section && key)
        snprintf(e->msg, sizeof e->msg, "%s: [%s] %s: %s", where, section, key, body);
    else if (section)
        snprintf(e->msg, sizeof e->msg, "%s: [%s]: %s", where, section, body);
    else
        snprintf(e->msg, sizeof e->msg, "%s: %s", where, body);
}

const swim_ini_entry *swim_ini_last(const swim_ini *ini, const char *section, const char *key)
{
    const swim_ini_entry *found = NULL;
    for (size_t i = 0; i < ini->count; i++)
        if (strcmp(ini->entry[i].section, section) == 0 && strcmp(ini->entry[i].key, key) == 0)
            found = &ini->entry[i];
    return found;
}

void swim_error_text(swim_error *e, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(e->msg, sizeof e->msg, fmt, ap);
    va_end(ap);
}

int swim_ini_path(const swim_ini_entry *e, const char *value, char *out, size_t size)
{
    const char *file = e->file ? e->file : "";
    const char *slash = strrchr(file, '/');
    int dir = !e->from_override && value[0] != '/' && slash ? (int)(slash - file) : -1;
    int n = dir >= 0 ? snprintf(out, size, "%.*s/%s", dir, file, value)
                     : snprintf(out, size, "%s", value);
    return !*value || n < 0 || (size_t)n >= size ? -1 : 0;
}

void swim_ini_init(swim_ini *ini)
{
    memset(ini, 0, sizeof *ini);
}

static void entry_free(swim_ini_entry *e)
{
    free(e->section);
    free(e->key);
    free(e->value);
}

void swim_ini_free(swim_ini *ini)
{
    for (size_t i = 0; i < ini->count; i++)
        entry_free(&ini->entry[i]);
    free(ini->entry);
    free(ini->file);
    swim_ini_init(ini);
}

void swim_ini_place(const char *name, int line, char *buf, size_t size)
{
    char num[24] = "";
    if (line > 0)
        snprintf(num, sizeof num, ":%d", line);
    size_t n = strlen(name), room = size - strlen(num) - 1;
    if (n > room && room > 3) /* keep the name's end and the line */
        snprintf(buf, size, "...%s%s", name + n - (room - 3), num);
    else
        snprintf(buf, size, "%.*s%s", (int)(room < n ? room : n), name, num);
}

void swim_ini_where(const swim_ini_entry *e, char *buf, size_t size)
{
    if (e->from_override)
        snprintf(buf, size, "-s %.*s.%.*s", (int)(size / 2 - 4), e->section,
                 (int)(size / 2 - 4), e->key);
    else
        swim_ini_place(e->file ? e->file : "?", e->line, buf, size);
}

static char *dup_str(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d)
        memcpy(d, s, n);
    return d;
}

static swim_status append(swim_ini *ini, const char *section, const char *key,
                          const char *value, int line, int override)
{
    if (ini->count >= SWIM_INI_MAX_ENTRIES)
        return SWIM_ERR_INVALID;
    if (ini->count == ini->capacity) {
        size_t cap = ini->capacity ? 2 * ini->capacity : 32;
        swim_ini_entry *e = realloc(ini->entry, cap * sizeof *e);
        if (!e)
            return SWIM_ERR_NOMEM;
        ini->entry = e;
        ini->capacity = cap;
    }
    swim_ini_entry *e = &ini->entry[ini->count];
    e->section = dup_str(section);
    e->key = dup_str(key);
    e->value = dup_str(value);
    if (!e->section || !e->key || !e->value) {
        entry_free(e);
        return SWIM_ERR_NOMEM;
    }
    e->file = ini->file;
    e->line = line;
    e->from_override = override;
    ini->count++;
    return SWIM_OK;
}

/* inih does not pass line numbers to the handler (Debian builds it without
 * INI_HANDLER_LINENO), so the reader counts lines itself: inih calls the
 * handler for a line before it asks for the next one. The reader also
 * rejects overlong lines, which inih would silently split. */
typedef struct {
    const char *name;
    FILE *file;             /* or text: */
    const char *text;
    int line;
    int too_long;
    int has_nul;
    swim_ini *ini;
    swim_error *err;
    swim_status status;
    int err_line;           /* line of the handler's error */
} reader_state;

static char *read_line(char *buf, int size, void *stream)
{
    reader_state *r = stream;
    if (r->status != SWIM_OK || r->too_long)
        return NULL;
    size_t n = 0;
    int c = 0;
    if (r->file) {
        while (n + 1 < (size_t)size && (c = fgetc(r->file)) != EOF) {
            if (c == '\0')
                r->has_nul = 1;
            buf[n++] = (char)c;
            if (c == '\n')
                break;
        }
        if (n == 0)
            return NULL;
        if (buf[n - 1] != '\n' && n + 1 >= (size_t)size) {
            int next = fgetc(r->file);
            if (next != EOF)
                r->too_long = 1;
        }
    } else {
        if (*r->text == '\0')
            return NULL;
        while (n + 1 < (size_t)size && *r->text) {
            buf[n++] = *r->text;
            if (*r->text++ == '\n')
                break;
        }
        if (buf[n - 1] != '\n' && n + 1 >= (size_t)size && *r->text)
            r->too_long = 1;
    }
    buf[n] = '\0';
    r->line++;
    if (r->too_long || r->has_nul)
        return NULL;
    /* Leading blanks would make inih treat the line as a continuation of the
     * previous value; a scenario has no multi-line values. */
    size_t skip = 0;
    while (buf[skip] == ' ' || buf[skip] == '\t')
        skip++;
    if (skip)
        memmove(buf, buf + skip, n - skip + 1);
    /* inih drops what follows a section header on its line: the keys meant
     * there would take their defaults, so it is refused */
    if (buf[0] == '[') {
        const char *close = strchr(buf, ']');
        const char *rest = close ? close + 1 : "";
        while (*rest == ' ' || *rest == '\t' || *rest == '\r' || *rest == '\n')
            rest++;
        if (close && *rest && *rest != ';' && *rest != '#') {
            char where[SWIM_ORIGIN_MAX];
            swim_ini_place(r->name, r->line, where, sizeof where);
            int len = (int)strcspn(rest, "\r\n");
            swim_error_set(r->err, where, NULL, NULL,
                           "text after the section header ('%.*s'): give each key on a line "
                           "of its own", len > 40 ? 40 : len, rest);
            r->status = SWIM_ERR_INVALID;
            r->err_line = r->line;
            return NULL;
        }
    }
    return buf;
}

static int on_entry(void *user, const char *section, const char *key,
                    const char *value)
{
    reader_state *r = user;
    char where[SWIM_ORIGIN_MAX];
    swim_ini_place(r->name, r->line, where, sizeof where);
    if (*section == '\0') {
        swim_error_set(r->err, where, NULL, NULL,
                       "key '%s' before any [section]", key);
        r->status = SWIM_ERR_INVALID;
        r->err_line = r->line;
        return 0;
    }
    r->status = append(r->ini, section, key, value, r->line, 0);
    if (r->status == SWIM_ERR_NOMEM)
        swim_error_set(r->err, where, NULL, NULL, "out of memory");
    else if (r->status != SWIM_OK)
        swim_error_set(r->err, where, NULL, NULL, "more than %d entries: this is no scenario",
                       SWIM_INI_MAX_ENTRIES);
    return r->status == SWIM_OK;
}

static swim_status parse(swim_ini *ini, reader_state *r)
{
    free(ini->file);
    ini->file = dup_str(r->name);
    if (!ini->file) {
        swim_error_set(r->err, "scenario", NULL, NULL, "out of memory");
        return SWIM_ERR_NOMEM;
    }
    int bad_line = ini_parse_stream(read_line, r, on_entry, r);
    char where[SWIM_ORIGIN_MAX];
    swim_ini_place(r->name, r->line, where, sizeof where);
    /* inih goes on after a malformed line: report whichever came first */
    if (bad_line != 0 && (r->status == SWIM_OK || bad_line < r->err_line)) {
        swim_ini_place(r->name, bad_line, where, sizeof where);
        swim_error_set(r->err, where, NULL, NULL,
                       "malformed line (expected [section] or key = value)");
        return SWIM_ERR_INVALID;
    }
    if (r->status != SWIM_OK)
        return r->status;
    if (r->too_long) {
        swim_error_set(r->err, where, NULL, NULL,
                       "line longer than %d characters", SWIM_INI_MAX_LINE - 2);
        return SWIM_ERR_INVALID;
    }
    if (r->has_nul) {
        swim_error_set(r->err, where, NULL, NULL, "NUL byte in the file");
        return SWIM_ERR_INVALID;
    }
    return SWIM_OK;
}

swim_status swim_ini_read_file(swim_ini *ini, const char *path, swim_error *err)
{
    int from_stdin = strcmp(path, "-") == 0;
    FILE *f = from_stdin ? stdin : fopen(path, "rb");
    char where[SWIM_ORIGIN_MAX];
    swim_ini_place(path, 0, where, sizeof where);
    if (!f) {
        swim_error_set(err, where, NULL, NULL, "cannot open: %s", strerror(errno));
        return SWIM_ERR_IO;
    }
    reader_state r = {path, f, NULL, 0, 0, 0, ini, err, SWIM_OK, 0};
    swim_status st = parse(ini, &r);
    if (st == SWIM_OK && ferror(f)) {
        swim_error_set(err, where, NULL, NULL, "read error");
        st = SWIM_ERR_IO;
    }
    if (!from_stdin)
        fclose(f);
    return st;
}

swim_status swim_ini_read_string(swim_ini *ini, const char *name,
                                 const char *text, swim_error *err)
{
    reader_state r = {name, NULL, text, 0, 0, 0, ini, err, SWIM_OK, 0};
    return parse(ini, &r);
}

static void trim(char *s)
{
    size_t n = strlen(s);
    while (n && isspace((unsigned char)s[n - 1]))
        s[--n] = '\0';
    size_t k = 0;
    while (s[k] && isspace((unsigned char)s[k]))
        k++;
    memmove(s, s + k, n - k + 1);
}

swim_status swim_ini_override(swim_ini *ini, const char *assignment,
                              int (*repeatable)(const char *, const char *),
                              swim_error *err)
{
    char buf[SWIM_INI_MAX_LINE];
    if (strlen(assignment) >= sizeof buf) {
        swim_error_set(err, "-s", NULL, NULL, "override too long");
        return SWIM_ERR_INVALID;
    }
    strcpy(buf, assignment);
    char *eq = strchr(buf, '=');
    char *dot = strchr(buf, '.');
    if (!eq || !dot || dot > eq) {
        swim_error_set(err, "-s", NULL, NULL,
                       "'%s' is not of the form section.key=value", assignment);
        return SWIM_ERR_INVALID;
    }
    *eq = '\0';
    *dot = '\0';
    char *section = buf, *key = dot + 1, *value = eq + 1;
    trim(section);
    trim(key);
    trim(value);
    if (!*section || !*key) {
        swim_error_set(err, "-s", NULL, NULL,
                       "'%s' is not of the form section.key=value", assignment);
        return SWIM_ERR_INVALID;
    }
    /* A repeatable key: the overrides replace every entry of the file.
     * Otherwise the override replaces the value where it stands. */
    int rep = repeatable && repeatable(section, key);
    size_t w = 0;
    for (size_t i = 0; i < ini->count; i++) {
        swim_ini_entry *e = &ini->entry[i];
        int same = strcmp(e->section, section) == 0 && strcmp(e->key, key) == 0;
        if (same && (!rep || !e->from_override)) {
            entry_free(e);
            continue;
        }
        ini->entry[w++] = *e;
    }
    ini->count = w;
    swim_status st = append(ini, section, key, value, 0, 1);
    if (st == SWIM_ERR_NOMEM)
        swim_error_set(err, "-s", NULL, NULL, "out of memory");
    else if (st != SWIM_OK)
        swim_error_set(err, "-s", NULL, NULL, "more than %d entries", SWIM_INI_MAX_ENTRIES);
    return st;
}
