/* Reading a tracker's CSV: columns by name, cells strictly parsed, the
 * instants checked. */
#include "swim_track_io.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "swim_checked.h"
#include "swim_number.h"

enum { COL_T, COL_X, COL_Y, COL_THETA, COL_PHI, NCOL };
static const char *const col_name[NCOL] = {"t", "x", "y", "theta", "phi"};

/* Splits line at commas in place, each cell without its blanks; the
 * number of cells (at most max; more: max + 1). */
static int split(char *line, char **cell, int max)
{
    int n = 0;
    for (char *p = line;; p++) {
        char *end = strchr(p, ',');
        if (end)
            *end = '\0';
        while (*p == ' ' || *p == '\t')
            p++;
        char *q = p + strlen(p);
        while (q > p && (q[-1] == ' ' || q[-1] == '\t' || q[-1] == '\r'))
            *--q = '\0';
        if (n == max)
            return max + 1;
        cell[n++] = p;
        if (!end)
            return n;
        p = end;
    }
}

/* The header: which cell holds which column (-1: absent). */
static swim_status read_header(const char *name, int line, char *text, int *where, int *n_cells,
                               swim_error *err)
{
    char *cell[NCOL + 1];
    int n = split(text, cell, NCOL);
    if (n > NCOL)
        return swim_error_at(err, name, line, "more than %d columns (known: t, x, y, theta, phi)", NCOL);
    for (int c = 0; c < NCOL; c++)
        where[c] = -1;
    for (int i = 0; i < n; i++) {
        int c = 0;
        while (c < NCOL && strcmp(cell[i], col_name[c]) != 0)
            c++;
        if (c == NCOL)
            return swim_error_at(err, name, line, "unknown column '%.40s' (known: t, x, y, theta, phi)",
                                 cell[i]);
        if (where[c] >= 0)
            return swim_error_at(err, name, line, "column '%s' given twice", col_name[c]);
        where[c] = i;
    }
    for (int c = COL_T; c <= COL_Y; c++)
        if (where[c] < 0)
            return swim_error_at(err, name, line,
                                 "no column '%s' (the header names t, x, y and optionally theta, phi)",
                                 col_name[c]);
    *n_cells = n;
    return SWIM_OK;
}

/* One cell: missing (0, *has = 0) or a finite number. */
static swim_status read_cell(const char *name, int line, const char *cell, const char *col,
                             double *v, unsigned char *has, swim_error *err)
{
    *has = 0;
    *v = 0;
    if (!*cell)
        return SWIM_OK;
    if (!swim_parse_double(cell, v))
        return swim_error_at(err, name, line, "%s: '%.40s' is not a finite decimal number", col,
                             cell);
    *has = 1;
    return SWIM_OK;
}

static swim_status read_row(const char *name, int line, char *text, const int *where,
                            int n_cells, double t_end, const char *end_what,
                            const swim_track_point *prev, swim_track_point *pt, swim_error *err)
{
    char *cell[NCOL + 1];
    int n = split(text, cell, n_cells);
    if (n != n_cells)
        return swim_error_at(err, name, line, "%s cells where the header has %d",
                             n > n_cells ? "more" : "fewer", n_cells);
    unsigned char has_t;
    swim_status st = read_cell(name, line, cell[where[COL_T]], "t", &pt->t, &has_t, err);
    if (st == SWIM_OK)
        st = read_cell(name, line, cell[where[COL_X]], "x", &pt->x, &pt->has_x, err);
    if (st == SWIM_OK)
        st = read_cell(name, line, cell[where[COL_Y]], "y", &pt->y, &pt->has_y, err);
    pt->has_theta = 0;
    pt->theta = 0;
    if (st == SWIM_OK && where[COL_THETA] >= 0)
        st = read_cell(name, line, cell[where[COL_THETA]], "theta", &pt->theta, &pt->has_theta,
                       err);
    pt->has_phi = 0;
    pt->phi = 0;
    if (st == SWIM_OK && where[COL_PHI] >= 0)
        st = read_cell(name, line, cell[where[COL_PHI]], "phi", &pt->phi, &pt->has_phi, err);
    if (st != SWIM_OK)
        return st;
    if (!has_t)
        return swim_error_at(err, name, line, "t is missing (every row needs its time)");
    if (pt->t < -SWIM_TRACK_REST_MAX) /* before 0: the robot at rest at its start pose */
        return swim_error_at(err, name, line, "t = %g s is more than %g s before the start of "
                             "the gait (the robot at rest)", pt->t, SWIM_TRACK_REST_MAX);
    if (prev && !(pt->t > prev->t))
        return swim_error_at(err, name, line, "t = %.9g s does not increase (the row before: %.9g s)",
                             pt->t, prev->t);
    if (pt->t > t_end + swim_track_end_slack(t_end))
        return swim_error_at(err, name, line, "t = %.9g s is after the end of the gait (%.9g s, %s)",
                             pt->t, t_end, end_what);
    return SWIM_OK;
}

static swim_status grow(swim_track *out, long *cap)
{
    long want = *cap ? 2 * *cap : 1024;
    swim_track_point *p = realloc(out->point, sizeof *p * (size_t)want);
    if (!p)
        return SWIM_ERR_NOMEM;
    out->point = p;
    *cap = want;
    return SWIM_OK;
}

swim_status swim_track_parse(const char *name, const char *text, size_t size, double t_end,
                             const char *end_what, swim_track *out, swim_error *err)
{
    memset(out, 0, sizeof *out);
    char *copy;
    swim_status st0 = swim_text_copy(name, text, size, &copy, err);
    if (st0 != SWIM_OK)
        return st0;
    /* a spreadsheet's byte order mark is no part of the first name */
    char *cursor = strncmp(copy, "\xEF\xBB\xBF", 3) == 0 ? copy + 3 : copy, *ln;
    int line = 0, have_header = 0, where[NCOL], n_cells = 0;
    long cap = 0;
    swim_status st = SWIM_OK;
    while (st == SWIM_OK && (ln = swim_next_line(&cursor))) {
        line++;
        if (ln[strspn(ln, " \t\r")] == '\0' || ln[0] == '#')
            continue;
        if (!have_header) {
            st = read_header(name, line, ln, where, &n_cells, err);
            have_header = 1;
            continue;
        }
        if (out->n == SWIM_TRACK_MAX_SAMPLES) {
            st = swim_error_at(err, name, line, "more than %d samples", SWIM_TRACK_MAX_SAMPLES);
            break;
        }
        if (out->n == cap && grow(out, &cap) != SWIM_OK) {
            st = swim_error_at(err, name, line, "out of memory");
            break;
        }
        st = read_row(name, line, ln, where, n_cells, t_end, end_what,
                      out->n ? &out->point[out->n - 1] : NULL, &out->point[out->n], err);
        if (st == SWIM_OK)
            out->n_phi += out->point[out->n++].has_phi;
    }
    free(copy);
    if (st == SWIM_OK && !have_header)
        st = swim_error_at(err, name, line, "no header line (t,x,y and optionally theta, phi)");
    else if (st == SWIM_OK && out->n == 0)
        st = swim_error_at(err, name, line, "no samples after the header");
    if (st != SWIM_OK)
        swim_track_free(out);
    return st;
}

swim_status swim_track_read(const char *path, double t_end, const char *end_what,
                            swim_track *out, swim_error *err)
{
    char *text;
    size_t size;
    memset(out, 0, sizeof *out);
    swim_status st = swim_read_file(path, &text, &size, err);
    if (st != SWIM_OK)
        return st;
    st = swim_track_parse(path, text, size, t_end, end_what, out, err);
    free(text);
    return st;
}
