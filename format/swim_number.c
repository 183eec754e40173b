/* Strict number parsing for user text. */
#include "swim_number.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The end of a decimal number at s ([+-] digits [. digits] [e [+-] digits],
 * with a digit before or after the point), or NULL: no hex, inf or nan,
 * one rule for every reader. */
static const char *decimal_end(const char *s, int integer)
{
    const char *p = s;
    if (*p == '+' || *p == '-')
        p++;
    int digits = 0;
    while (isdigit((unsigned char)*p))
        p++, digits++;
    if (!integer && *p == '.') {
        p++;
        while (isdigit((unsigned char)*p))
            p++, digits++;
    }
    if (!digits)
        return NULL;
    if (!integer && (*p == 'e' || *p == 'E')) {
        const char *q = p + 1;
        if (*q == '+' || *q == '-')
            q++;
        if (!isdigit((unsigned char)*q))
            return NULL;
        while (isdigit((unsigned char)*q))
            q++;
        p = q;
    }
    return p;
}

/* s without the blanks around it; 0 if nothing but blanks or if the
 * number does not end where the blanks begin. */
static int whole(const char **s, int integer)
{
    while (**s == ' ' || **s == '\t')
        (*s)++;
    const char *end = decimal_end(*s, integer);
    if (!end)
        return 0;
    while (*end == ' ' || *end == '\t')
        end++;
    return *end == '\0';
}

int swim_parse_double(const char *s, double *out)
{
    if (!whole(&s, 0))
        return 0;
    errno = 0;
    double v = strtod(s, NULL);
    /* an underflow is a small number, a fine value; an overflow is not one */
    if (!isfinite(v))
        return 0;
    *out = v;
    return 1;
}

int swim_parse_int(const char *s, long min, long max, long *out)
{
    if (!whole(&s, 1))
        return 0;
    errno = 0;
    long v = strtol(s, NULL, 10);
    if (errno == ERANGE || v < min || v > max)
        return 0;
    *out = v;
    return 1;
}

int swim_parse_hex64(const char *s, uint64_t *out)
{
    uint64_t v = 0;
    for (int i = 0; i < 16; i++) {
        int c = (unsigned char)s[i], d = isdigit(c) ? c - '0'
                                          : c >= 'a' && c <= 'f' ? c - 'a' + 10
                                          : c >= 'A' && c <= 'F' ? c - 'A' + 10
                                                                   : -1;
        if (d < 0)
            return 0;
        v = v << 4 | (uint64_t)d;
    }
    *out = v;
    return 1;
}

/* The field of s from p to the next sep (or blank run), copied to buf;
 * the position after it, or NULL at the end. */
static const char *field(const char *p, char sep, char *buf, size_t size, int *overlong)
{
    size_t n = 0;
    if (sep == ' ')
        while (*p == ' ' || *p == '\t')
            p++;
    while (*p && !(sep == ' ' ? *p == ' ' || *p == '\t' : *p == sep)) {
        if (n + 1 < size)
            buf[n++] = *p;
        else
            *overlong = 1;
        p++;
    }
    buf[n] = '\0';
    if (sep == ' ')
        while (*p == ' ' || *p == '\t')
            p++;
    return *p ? (sep == ' ' ? p : p + 1) : NULL;
}

int swim_parse_doubles(const char *s, char sep, double *out, int max)
{
    char buf[128];
    int n = 0, overlong = 0;
    for (const char *p = s; p;) {
        p = field(p, sep, buf, sizeof buf, &overlong);
        if (sep == ' ' && !buf[0] && !p && n > 0)
            break; /* trailing blanks */
        if (n == max || overlong || !swim_parse_double(buf, &out[n]))
            return -1;
        n++;
    }
    return n;
}

int swim_parse_int_pair(const char *s, char sep, long min, long max, long *a, long *b)
{
    const char *at = strchr(s, sep);
    char first[32];
    if (!at || (size_t)(at - s) >= sizeof first)
        return 0;
    memcpy(first, s, (size_t)(at - s));
    first[at - s] = '\0';
    return swim_parse_int(first, min, max, a) && swim_parse_int(at + 1, min, max, b);
}

const char *swim_format_double(double v, char *buf, size_t size)
{
    int p = 1;
    for (; p < 17; p++) {
        snprintf(buf, size, "%.*g", p, v);
        if (!isfinite(v) || strtod(buf, NULL) == v)
            break;
    }
    /* a whole part of up to 15 digits written out: 1000, not 1e+03 */
    double a = fabs(v);
    if (isfinite(v) && a >= 1 && a < 1e15) {
        int whole = (int)floor(log10(a)) + 1;
        if (whole > p)
            p = whole;
    }
    snprintf(buf, size, "%.*g", p, v);
    return buf;
}
