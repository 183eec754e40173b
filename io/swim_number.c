/* Strict number parsing for user text. */
#include "swim_number.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>

int swim_parse_double(const char *s, double *out)
{
    char *end;
    while (*s == ' ' || *s == '\t')
        s++;
    if (*s == '\0')
        return 0;
    errno = 0;
    double v = strtod(s, &end);
    while (*end == ' ' || *end == '\t')
        end++;
    if (*end != '\0' || end == s || !isfinite(v) || errno == ERANGE)
        return 0;
    *out = v;
    return 1;
}

int swim_parse_int(const char *s, long min, long max, long *out)
{
    char *end;
    while (*s == ' ' || *s == '\t')
        s++;
    if (*s == '\0')
        return 0;
    errno = 0;
    long v = strtol(s, &end, 10);
    while (*end == ' ' || *end == '\t')
        end++;
    if (*end != '\0' || end == s || errno == ERANGE || v < min || v > max)
        return 0;
    *out = v;
    return 1;
}
