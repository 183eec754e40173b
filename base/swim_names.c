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
        char names[400];
        swim_names_list(t, names, sizeof names);
        snprintf(why, size, "'%s' is not %s", name, names);
    }
    return e;
}
