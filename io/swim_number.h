/* Numbers in text, strictly: the whole string (blanks around it aside) a
 * decimal number (no hex, inf or nan) and finite; a number too small for a
 * double is its rounded value (1e-310, 1e-400 = 0), one too large refused. Every reader of user text (scenarios, maps, tables, shards,
 * options) parses with these. */
#ifndef SWIM_NUMBER_H
#define SWIM_NUMBER_H

#include <stdint.h>

int swim_parse_double(const char *s, double *out);
int swim_parse_int(const char *s, long min, long max, long *out);
/* Exactly 16 hexadecimal digits at s (a checksum a file carries; what
 * follows is the caller's to check); 1 and *out, or 0. */
int swim_parse_hex64(const char *s, uint64_t *out);

#endif
