/* Tables of named things, found by name: the one helper behind every name a
 * scenario key, an option or a file may give (integrators, controller
 * kinds, plants, steady solvers, plan steps, table types, FIT.ini
 * sections). An entry is a struct whose first member is its name (const
 * char *); a table is an array of such structs, or a NULL-terminated array
 * of pointers to them (the kinds, each defined in a file of its own). */
#ifndef SWIM_NAMES_H
#define SWIM_NAMES_H

#include <stddef.h>

typedef struct {
    const void *entries;
    size_t stride;          /* bytes from one element of the array to the next */
    size_t count;
    int pointers;           /* 1: the array holds pointers to the entries */
} swim_names;

/* An array of entries; a NULL-terminated array of pointers to entries. */
#define SWIM_NAMES(array) {array, sizeof array[0], sizeof array / sizeof array[0], 0}
#define SWIM_NAMES_OF_POINTERS(array)                                                    \
    {array, sizeof array[0], sizeof array / sizeof array[0] - 1, 1}

/* Entry i (0 <= i < count), and its name. */
const void *swim_names_at(const swim_names *t, size_t i);
const char *swim_names_name(const swim_names *t, size_t i);
/* The entry called name, or NULL; its index, or -1. */
const void *swim_names_find(const swim_names *t, const char *name);
long swim_names_index(const swim_names *t, const char *name);
/* The index of an entry of the table (by address), or -1. */
long swim_names_index_of(const swim_names *t, const void *entry);
/* The names as "a, b or c". */
void swim_names_list(const swim_names *t, char *buf, size_t size);
/* The entry called name; NULL with why = "'name' is not a, b or c", and
 * "(did you mean b?)" when name is near one of them. */
const void *swim_names_parse(const swim_names *t, const char *name, char *why, size_t size);

/* Of the words in list (separated by commas, spaces or "or"), the one a
 * typo of word would most likely have been: the nearest by edit distance
 * (an insertion, a deletion, a substitution or two neighbours swapped
 * counting one), when within a third of its length, at least 1 and at
 * most 3. Copied to out; 0 (out empty) when none is that near. */
int swim_nearest_word(const char *word, const char *list, char *out, size_t size);
/* " (did you mean W?)" for that word, or "" when there is none. */
void swim_did_you_mean(const char *word, const char *list, char *out, size_t size);

#endif
