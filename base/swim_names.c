/* Name tables: lookup, listing and parsing of named entries. */
#include "swim_names.h"

#include <stdio.h>
#include <string.h>

const void *swim_names_at(const swim_names *t, size_t i)
{
    const char *slot = (const char *)t->entries + i * t->stride;
    return t->pointers ? *(const void *const *)(const void *)slot : (const void *)slot;
}

const char *swim_names_name(const swim_names *t, size_t i)
{
    return *(const char *const *)swim_names_at(t, i);
}

long swim_names_index(const swim_names *t, const char *name)
{
    for (size_t i = 0; i < t->count; i++)
        if (strcmp(swim_names_name(t, i), name) == 0)
            return (long)i;
    return -1;
}

const void *swim_names_find(const swim_names *t, const char *name)
{
    long i = swim_names_index(t, name);
    return i < 0 ? NULL : swim_names_at(t, (size_t)i);
}

long swim_names_index_of(const swim_names *t, const void *entry)
{
    for (size_t i = 0; entry && i < t->count; i++)
        if (swim_names_at(t, i) == entry)
            return (long)i;
    return -1;
}

void swim_names_list(const swim_names *t, char *buf, size_t size)
{
    size_t k = 0;
    buf[0] = '\0';
    for (size_t i = 0; i < t->count && k < size; i++)
        k += (size_t)snprintf(buf + k, size - k, "%s%s",
                              i == 0 ? "" : i + 1 == t->count ? " or " : ", ",
                              swim_names_name(t, i));
}

const void *swim_names_parse(const swim_names *t, const char *name, char *why, size_t size)
{
    const void *e = swim_names_find(t, name);
    if (!e) {
        char names[400], hint[100];
        swim_names_list(t, names, sizeof names);
        swim_did_you_mean(name, names, hint, sizeof hint);
        snprintf(why, size, "'%s' is not %s%s", name, names, hint);
    }
    return e;
}

/* The optimal string alignment distance of a and b (of at most 63 bytes). */
static int edit_distance(const char *a, const char *b)
{
    enum { MAXW = 64 };
    size_t n = strlen(a), m = strlen(b);
    if (n >= MAXW || m >= MAXW)
        return MAXW;
    int d[MAXW][MAXW];
    for (size_t i = 0; i <= n; i++)
        d[i][0] = (int)i;
    for (size_t j = 0; j <= m; j++)
        d[0][j] = (int)j;
    for (size_t i = 1; i <= n; i++)
        for (size_t j = 1; j <= m; j++) {
            int cost = a[i - 1] != b[j - 1];
            int v = d[i - 1][j] + 1;
            if (d[i][j - 1] + 1 < v)
                v = d[i][j - 1] + 1;
            if (d[i - 1][j - 1] + cost < v)
                v = d[i - 1][j - 1] + cost;
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] &&
                d[i - 2][j - 2] + 1 < v)
                v = d[i - 2][j - 2] + 1;
            d[i][j] = v;
        }
    return d[n][m];
}

int swim_nearest_word(const char *word, const char *list, char *out, size_t size)
{
    if (size)
        out[0] = '\0';
    size_t len = strlen(word);
    int limit = (int)(len / 3);
    limit = limit < 1 ? 1 : limit > 3 ? 3 : limit;
    int best = limit + 1;
    const char *p = list;
    while (*p) {
        size_t skip = strspn(p, ", ");
        p += skip;
        size_t w = strcspn(p, ", ");
        if (!w)
            break;
        char cand[64];
        if (w < sizeof cand && !(w == 2 && strncmp(p, "or", 2) == 0)) {
            memcpy(cand, p, w);
            cand[w] = '\0';
            int dist = edit_distance(word, cand);
            if (dist > 0 && dist < best && (size_t)snprintf(out, size, "%s", cand) < size)
                best = dist;
        }
        p += w;
    }
    if (best > limit && size)
        out[0] = '\0';
    return best <= limit;
}

void swim_did_you_mean(const char *word, const char *list, char *out, size_t size)
{
    char near[64];
    if (swim_nearest_word(word, list, near, sizeof near))
        snprintf(out, size, " (did you mean %s?)", near);
    else if (size)
        out[0] = '\0';
}
