/* Numbers in text, strictly: the whole string (blanks around it aside) a
 * decimal number (no hex, inf or nan) and finite; a number too small for a
 * double is its rounded value (1e-310, 1e-400 = 0), one too large refused. Every reader of user text (scenarios, maps, tables, shards,
 * options) parses with these. */
#ifndef SWIM_NUMBER_H
#define SWIM_NUMBER_H

#include <stddef.h>
#include <stdint.h>

int swim_parse_double(const char *s, double *out);
int swim_parse_int(const char *s, long min, long max, long *out);
/* Up to max numbers separated by sep (',') or by blanks (sep ' '), each by
 * swim_parse_double's rule; their count, or -1 when a field is not one or
 * there are more than max. */
int swim_parse_doubles(const char *s, char sep, double *out, int max);
/* Two whole numbers in min..max separated by sep ("3/8"); 1 and *a, *b. */
int swim_parse_int_pair(const char *s, char sep, long min, long max, long *a, long *b);
/* v in the fewest significant digits (%g, 1 to 17) that read back as the
 * same double: 0.044, not 0.043999999999999997. Returns buf. */
const char *swim_format_double(double v, char *buf, size_t size);

/* Exactly 16 hexadecimal digits at s (a checksum a file carries; what
 * follows is the caller's to check); 1 and *out, or 0. */
int swim_parse_hex64(const char *s, uint64_t *out);

#endif
