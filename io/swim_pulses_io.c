/* Reading servo.csv: three named columns, every cell strictly a number. */
#include "swim_pulses_io.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "swim_checked.h"
#include "swim_number.h"

static const char header[] = "t,width_us,phi";

/* One row into p; the one before it (NULL for the first) for the order. */
static swim_status read_row(const char *name, int line, char *ln, const swim_servo_pulse *prev,
                            swim_servo_pulse *p, swim_error *err)
{
    double v[3];
    char *cell = ln;
    for (int c = 0; c < 3; c++) {
        char *end = strchr(cell, ',');
        if ((c < 2) != (end != NULL))
            return swim_error_at(err, name, line, "%s cells where the header has 3",
                                 c < 2 ? "fewer" : "more");
        if (end)
            *end = '\0';
        size_t len = strlen(cell);
        while (len && (cell[len - 1] == '\r' || cell[len - 1] == ' '))
            cell[--len] = '\0';
        if (!swim_parse_double(cell, &v[c]))
            return swim_error_at(err, name, line, "'%.40s' is not a finite decimal number", cell);
        cell = end ? end + 1 : NULL;
    }
    *p = (swim_servo_pulse){v[0], v[1] * 1e-6, v[2]};
    if (p->t < 0 || (prev && !(p->t > prev->t)))
        return swim_error_at(err, name, line, "t = %.9g s does not increase from 0", p->t);
    if (!(v[1] > 0 && v[1] < 100000))
        return swim_error_at(err, name, line, "width_us = %g is not a servo's pulse", v[1]);
    if (!(fabs(p->command) < M_PI))
        return swim_error_at(err, name, line, "phi = %g rad is beyond half a turn", p->command);
    return SWIM_OK;
}

swim_status swim_pulses_parse(const char *name, const char *text, size_t size,
                              swim_servo_pulse **out, long *n, swim_error *err)
{
    *out = NULL;
    *n = 0;
    char *copy;
    swim_status st0 = swim_text_copy(name, text, size, &copy, err);
    if (st0 != SWIM_OK)
        return st0;
    char *cursor = copy, *ln;
    int line = 0, have_header = 0;
    long cap = 0;
    swim_status st = SWIM_OK;
    while (st == SWIM_OK && (ln = swim_next_line(&cursor))) {
        line++;
        if (ln[strspn(ln, " \t\r")] == '\0' || ln[0] == '#')
            continue;
        if (!have_header) {
            ln[strcspn(ln, "\r")] = '\0';
            if (strcmp(ln, header) != 0)
                st = swim_error_at(err, name, line, "the header is '%.40s', not '%s'", ln, header);
            have_header = 1;
            continue;
        }
        if (*n == SWIM_PULSES_MAX || (*n == cap && cap > SWIM_PULSES_MAX / 2)) {
            st = swim_error_at(err, name, line, "more than %d pulses", SWIM_PULSES_MAX);
            break;
        }
        if (*n == cap) {
            long want = cap ? 2 * cap : 4096;
            swim_servo_pulse *p = realloc(*out, sizeof *p * (size_t)want);
            if (!p) {
                st = swim_error_at(err, name, line, "out of memory");
                break;
            }
            *out = p;
            cap = want;
        }
        st = read_row(name, line, ln, *n ? &(*out)[*n - 1] : NULL, &(*out)[*n], err);
        if (st == SWIM_OK)
            (*n)++;
    }
    free(copy);
    if (st == SWIM_OK && *n == 0 && have_header)
        st = swim_error_at(err, name, line, "no pulses after the header");
    else if (st == SWIM_OK && *n == 0)
        st = swim_error_at(err, name, line, "no header line (%s)", header);
    if (st != SWIM_OK) {
        free(*out);
        *out = NULL;
        *n = 0;
    }
    return st;
}

swim_status swim_pulses_read(const char *path, swim_servo_pulse **out, long *n, swim_error *err)
{
    char *text;
    size_t size;
    *out = NULL;
    *n = 0;
    swim_status st = swim_read_file(path, &text, &size, err);
    if (st != SWIM_OK)
        return st;
    st = swim_pulses_parse(path, text, size, out, n, err);
    free(text);
    return st;
}
