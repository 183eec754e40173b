/* Checked files: checksums, parameter headers and the line-by-line reader. */
#include "swim_checked.h"

#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "swim_outfile.h"
#include "swim_number.h"

#define CHECKSUM_PREFIX "# checksum fnv1a64 = "
#define MAX_FILE_BYTES (256L << 20)

uint64_t swim_fnv1a64_more(uint64_t h, const char *p, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        h ^= (unsigned char)p[i];
        h *= 1099511628211ULL;
    }
    return h;
}

uint64_t swim_fnv1a64(const char *p, size_t n)
{
    return swim_fnv1a64_more(SWIM_FNV1A64_INIT, p, n);
}

swim_status swim_error_at(swim_error *err, const char *name, int line, const char *fmt, ...)
{
    char where[SWIM_ORIGIN_MAX];
    if (line > 0)
        snprintf(where, sizeof where, "%s:%d", name, line);
    else
        snprintf(where, sizeof where, "%s", name);
    va_list ap;
    va_start(ap, fmt);
    swim_error_vset(err, where, NULL, NULL, fmt, ap);
    va_end(ap);
    return SWIM_ERR_INVALID;
}

void swim_checked_write_to(FILE *f, const char *text, size_t size)
{
    fwrite(text, 1, size, f);
    fprintf(f, "%s%016" PRIx64 "\n", CHECKSUM_PREFIX, swim_fnv1a64(text, size));
}

swim_status swim_checked_write(const char *path, const char *text, size_t size,
                               swim_error *err)
{
    swim_outfile of;
    swim_status st = swim_outfile_open(&of, path, err);
    if (st != SWIM_OK)
        return st;
    swim_checked_write_to(of.f, text, size);
    return swim_outfile_commit(&of, err);
}

swim_status swim_checked_verify(const char *name, const char *text, size_t size,
                                size_t *body, swim_error *err)
{
    if (size == 0 || text[size - 1] != '\n') {
        swim_error_set(err, name, NULL, NULL,
                       "truncated: the file does not end with a checksum line");
        return SWIM_ERR_INVALID;
    }
    size_t last = size - 1;
    while (last > 0 && text[last - 1] != '\n')
        last--;
    size_t plen = strlen(CHECKSUM_PREFIX);
    if (size - last < plen || strncmp(text + last, CHECKSUM_PREFIX, plen) != 0) {
        swim_error_set(err, name, NULL, NULL,
                       "truncated or not a swimctl file: no checksum line at the end");
        return SWIM_ERR_INVALID;
    }
    char want[32];
    snprintf(want, sizeof want, "%016" PRIx64, swim_fnv1a64(text, last));
    if (size - last - plen - 1 != 16 || strncmp(text + last + plen, want, 16) != 0) {
        swim_error_set(err, name, NULL, NULL,
                       "checksum mismatch: the file was edited or damaged (make it again)");
        return SWIM_ERR_INVALID;
    }
    if (memchr(text, '\0', last)) {
        swim_error_set(err, name, NULL, NULL, "NUL byte in the file");
        return SWIM_ERR_INVALID;
    }
    *body = last;
    return SWIM_OK;
}

swim_status swim_read_file(const char *path, char **text, size_t *size, swim_error *err)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        swim_error_set(err, path, NULL, NULL, "cannot open: %s", strerror(errno));
        return SWIM_ERR_IO;
    }
    char *buf = NULL;
    size_t n = 0, cap = 0;
    swim_status st = SWIM_OK;
    for (;;) {
        if (n + 1 >= cap) {
            cap = cap ? 2 * cap : 1 << 16;
            char *nb = cap <= (size_t)MAX_FILE_BYTES ? realloc(buf, cap) : NULL;
            if (!nb) {
                swim_error_set(err, path, NULL, NULL, "too large");
                st = SWIM_ERR_INVALID;
                break;
            }
            buf = nb;
        }
        size_t got = fread(buf + n, 1, cap - n - 1, f);
        n += got;
        if (got == 0)
            break;
    }
    if (st == SWIM_OK && ferror(f)) {
        swim_error_set(err, path, NULL, NULL, "read error");
        st = SWIM_ERR_IO;
    }
    fclose(f);
    if (st != SWIM_OK) {
        free(buf);
        return st;
    }
    buf[n] = '\0';
    *text = buf;
    *size = n;
    return SWIM_OK;
}

char *swim_next_line(char **cursor)
{
    char *line = *cursor;
    if (*line == '\0')
        return NULL;
    char *nl = strchr(line, '\n');
    if (nl) {
        *nl = '\0';
        *cursor = nl + 1;
    } else {
        *cursor = line + strlen(line);
    }
    return line;
}

swim_status swim_checked_open(swim_checked_reader *r, const char *name, const char *text,
                              size_t size, const char *first_line, const char *what,
                              int checked, swim_error *err)
{
    memset(r, 0, sizeof *r);
    r->name = name;
    size_t body = size;
    swim_status st = checked ? swim_checked_verify(name, text, size, &body, err) : SWIM_OK;
    if (st != SWIM_OK)
        return st;
    if (!checked && memchr(text, '\0', size))
        return swim_error_at(err, name, 0, "NUL byte in the file");
    if (!(r->copy = malloc(body + 1)))
        return swim_error_at(err, name, 0, "out of memory");
    memcpy(r->copy, text, body);
    r->copy[body] = '\0';
    r->cursor = r->copy;
    char *ln;
    while ((ln = swim_next_line(&r->cursor))) {
        r->line++;
        if (r->line == 1) {
            if (strcmp(ln, first_line) != 0)
                st = swim_error_at(err, name, 1, "not a swimctl %s (first line '%.40s')",
                                   what, ln);
        } else if (*ln == '\0') {
            continue;
        } else if (ln[0] == '#') {
            swim_header_kv *kv = &r->header[r->n_header];
            const swim_header_kv *first;
            if (r->n_header == SWIM_HEADER_MAX || !swim_header_parse(ln, kv))
                st = swim_error_at(err, name, r->line, "malformed header line");
            else if ((first = swim_header_find(r->header, r->n_header, kv->key)))
                st = swim_error_at(err, name, r->line, "%s given twice (first at line %d)",
                                   kv->key, first->line);
            else
                r->header[r->n_header++].line = r->line;
        } else {
            r->columns = ln;
            r->columns_line = r->line;
            return SWIM_OK;
        }
        if (st != SWIM_OK) {
            swim_checked_close(r);
            return st;
        }
    }
    swim_checked_close(r);
    return swim_error_at(err, name, r->line, "not a complete file: no column line");
}

char *swim_checked_row(swim_checked_reader *r, int *line)
{
    char *ln;
    while ((ln = swim_next_line(&r->cursor))) {
        r->line++;
        if (*ln != '\0') {
            *line = r->line;
            return ln;
        }
    }
    return NULL;
}

void swim_checked_close(swim_checked_reader *r)
{
    free(r->copy);
    r->copy = NULL;
}

int swim_header_parse(const char *line, swim_header_kv *kv)
{
    /* "# key = value": the key one word, the value the rest of the line
     * (a path may hold blanks), neither cut short */
    if (strncmp(line, "# ", 2) != 0)
        return 0;
    const char *k = line + 2, *ke = k;
    while (*ke && *ke != ' ' && *ke != '=')
        ke++;
    const char *eq = ke;
    while (*eq == ' ')
        eq++;
    if (ke == k || *eq != '=' || (size_t)(ke - k) >= sizeof kv->key)
        return 0;
    const char *v = eq + 1;
    while (*v == ' ')
        v++;
    size_t n = strlen(v);
    while (n && (v[n - 1] == ' ' || v[n - 1] == '\r'))
        n--;
    if (n == 0 || n >= sizeof kv->value)
        return 0;
    memcpy(kv->key, k, (size_t)(ke - k));
    kv->key[ke - k] = '\0';
    memcpy(kv->value, v, n);
    kv->value[n] = '\0';
    return 1;
}

const swim_header_kv *swim_header_find(const swim_header_kv *kv, int n, const char *key)
{
    for (int i = 0; i < n; i++)
        if (strcmp(kv[i].key, key) == 0)
            return &kv[i];
    return NULL;
}

swim_status swim_header_number(const char *name, const swim_header_kv *kv, int n,
                               const char *key, double *v, swim_error *err)
{
    const swim_header_kv *h = swim_header_find(kv, n, key);
    if (!h) {
        swim_error_set(err, name, NULL, NULL, "not a complete file: the header has no %s", key);
        return SWIM_ERR_INVALID;
    }
    if (!swim_parse_double(h->value, v)) {
        char where[SWIM_ORIGIN_MAX];
        snprintf(where, sizeof where, "%s:%d", name, h->line);
        swim_error_set(err, where, NULL, NULL, "%s is not a number ('%s')", key, h->value);
        return SWIM_ERR_INVALID;
    }
    return SWIM_OK;
}


swim_status swim_text_copy(const char *name, const char *text, size_t size, char **copy,
                           swim_error *err)
{
    *copy = NULL;
    if (memchr(text, '\0', size))
        return swim_error_at(err, name, 0, "NUL byte in the file");
    if (!(*copy = malloc(size + 1)))
        return swim_error_at(err, name, 0, "out of memory");
    memcpy(*copy, text, size);
    (*copy)[size] = '\0';
    return SWIM_OK;
}
