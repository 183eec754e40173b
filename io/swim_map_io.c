#include "swim_map_io.h"

#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "swim_outfile.h"
#include "swim_scenario.h"

#define FIRST_LINE "# swimctl cycle-averaged map, format 1"
#define CHECKSUM_PREFIX "# checksum fnv1a64 = "
#define COLUMNS "omega1,omega2,period,dtheta,dforward,dlateral,speed,offset," \
                "rocking,peak_rate,effort,residual,cycles,converged,h0,u0,v0,a0"
#define NCOLS 18 /* then SWIM_TR_NFIELDS per h0 node */
#define MAX_MAP_BYTES (256L << 20)

static uint64_t fnv1a64(const char *p, size_t n)
{
    uint64_t h = 14695981039346656037ULL;
    for (size_t i = 0; i < n; i++) {
        h ^= (unsigned char)p[i];
        h *= 1099511628211ULL;
    }
    return h;
}

static double user_value(const void *obj, const swim_param_desc *d)
{
    return *(const double *)((const char *)obj + d->offset) / d->to_si;
}

/* The column line: the fixed columns, then field_h<k> for every transient
 * field at every h0 node k. */
static void column_line(int h0_points, char *buf, size_t size)
{
    size_t n = (size_t)snprintf(buf, size, "%s", COLUMNS);
    for (int k = 0; k < h0_points && n < size; k++)
        for (int f = 0; f < SWIM_TR_NFIELDS && n < size; f++)
            n += (size_t)snprintf(buf + n, size - n, ",%s_h%d",
                                  swim_transient_names[f], k);
}

/* Every parameter a map depends on, as its header lines. */
static void write_params(FILE *f, const swim_map *m)
{
    fprintf(f, "%s\n", FIRST_LINE);
    for (size_t i = 0; i < swim_robot_param_count; i++)
        fprintf(f, "# robot.%s = %.17g\n", swim_robot_params[i].key,
                user_value(&m->robot, &swim_robot_params[i]));
    fprintf(f, "# servo.amplitude_deg = %.17g\n", m->amplitude * 180 / M_PI);
    fprintf(f, "# servo.max_rate = %.17g\n", m->max_rate);
    fprintf(f, "# map.omega_min = %.17g\n# map.omega_max = %.17g\n# map.points = %d\n",
            m->grid.omega_min, m->grid.omega_max, m->grid.points);
    fprintf(f, "# map.method = %s\n# map.residual = %.17g\n# map.rtol = %.17g\n"
               "# map.atol = %.17g\n# map.max_cycles = %d\n",
            swim_steady_method_name(m->steady.method), m->steady.residual,
            m->steady.sim.rtol, m->steady.sim.atol, m->steady.max_cycles);
    fprintf(f, "# map.h0_points = %d\n", m->grid.h0_points);
}

static void write_body(FILE *f, const swim_map *m)
{
    write_params(f, m);
    fprintf(f, "# map.h0_min = %.17g\n# map.h0_max = %.17g\n", m->h0_min, m->h0_max);
    char cols[8192];
    column_line(m->grid.h0_points, cols, sizeof cols);
    fprintf(f, "%s\n", cols);
    for (int k = 0; k < m->n * m->n; k++) {
        const swim_steady_cycle *c = &m->point[k];
        fprintf(f, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,"
                   "%.17g,%.17g,%.3g,%d,%d,%.17g,%.17g,%.17g,%.17g",
                c->omega1, c->omega2, c->period, c->dtheta, c->dforward,
                c->dlateral, c->speed, c->offset, c->rocking, c->peak_rate,
                c->effort, c->residual, c->cycles, c->converged, c->z[0],
                c->z[1], c->z[2], c->z[3]);
        int i = k / m->n, j = k % m->n;
        for (int h = 0; h < m->grid.h0_points; h++) {
            const double *t = swim_map_transient_at(m, i, j, h);
            for (int q = 0; q < SWIM_TR_NFIELDS; q++)
                fprintf(f, ",%.17g", t[q]);
        }
        fputc('\n', f);
    }
}

uint64_t swim_map_params_hash(const swim_robot *robot, double amplitude,
                              double max_rate, const swim_map_grid *grid,
                              const swim_steady_settings *steady)
{
    static swim_map zero;
    swim_map m = zero;
    m.robot = *robot;
    m.amplitude = amplitude;
    m.max_rate = max_rate;
    m.grid = *grid;
    m.steady = *steady;
    char *buf = NULL;
    size_t size = 0;
    FILE *mem = open_memstream(&buf, &size);
    if (!mem)
        return 0;
    write_params(mem, &m);
    fclose(mem);
    uint64_t h = buf ? fnv1a64(buf, size) : 0;
    free(buf);
    return h;
}

swim_status swim_map_write(const char *path, const swim_map *map, swim_error *err)
{
    char *buf = NULL;
    size_t size = 0;
    FILE *mem = open_memstream(&buf, &size);
    if (!mem) {
        swim_error_set(err, path, NULL, NULL, "out of memory");
        return SWIM_ERR_NOMEM;
    }
    write_body(mem, map);
    if (fclose(mem) != 0 || !buf) {
        free(buf);
        swim_error_set(err, path, NULL, NULL, "out of memory");
        return SWIM_ERR_NOMEM;
    }
    swim_outfile of;
    swim_status st = swim_outfile_open(&of, path, err);
    if (st == SWIM_OK) {
        fwrite(buf, 1, size, of.f);
        fprintf(of.f, "%s%016" PRIx64 "\n", CHECKSUM_PREFIX, fnv1a64(buf, size));
        st = swim_outfile_commit(&of, err);
    }
    free(buf);
    return st;
}

/* ---- loading ------------------------------------------------------------ */

typedef struct {
    const char *name;
    swim_error *err;
    char where[SWIM_ORIGIN_MAX];
} reader;

__attribute__((format(printf, 3, 4)))
static swim_status fail_at(reader *r, int line, const char *fmt, ...)
{
    if (line > 0)
        snprintf(r->where, sizeof r->where, "%s:%d", r->name, line);
    else
        snprintf(r->where, sizeof r->where, "%s", r->name);
    va_list ap;
    va_start(ap, fmt);
    swim_error_vset(r->err, r->where, NULL, NULL, fmt, ap);
    va_end(ap);
    return SWIM_ERR_INVALID;
}

/* Header values: "# section.key = value" lines, by name. */
typedef struct {
    char key[64];
    char value[128];
    int line;
} header_kv;

static const header_kv *header_find(const header_kv *h, int n, const char *key)
{
    for (int i = 0; i < n; i++)
        if (strcmp(h[i].key, key) == 0)
            return &h[i];
    return NULL;
}

static swim_status header_number(reader *r, const header_kv *h, int nh,
                                 const char *key, double *v)
{
    const header_kv *kv = header_find(h, nh, key);
    if (!kv)
        return fail_at(r, 0, "not a complete map: the header has no %s", key);
    if (!swim_parse_double(kv->value, v))
        return fail_at(r, kv->line, "%s is not a number ('%s')", key, kv->value);
    return SWIM_OK;
}

/* A parameter of the map against the one the caller will use. */
static swim_status same_param(reader *r, const header_kv *h, int nh,
                              const char *key, double want)
{
    double got;
    swim_status st = header_number(r, h, nh, key, &got);
    if (st != SWIM_OK)
        return st;
    if (fabs(got - want) > 1e-12 * fmax(fabs(got), fabs(want))) {
        char a[200], b[64];
        snprintf(a, sizeof a, "%s = %.10g", key, got);
        snprintf(b, sizeof b, "%.10g", want);
        const header_kv *kv = header_find(h, nh, key);
        return fail_at(r, kv->line,
                       "the map was made with %s but the scenario has %s: "
                       "identify a map for these parameters", a, b);
    }
    return SWIM_OK;
}

static swim_status check_params(reader *r, const header_kv *h, int nh,
                                const swim_robot *robot, const swim_servo *servo)
{
    char key[96];
    swim_status st;
    for (size_t i = 0; robot && i < swim_robot_param_count; i++) {
        snprintf(key, sizeof key, "robot.%s", swim_robot_params[i].key);
        if ((st = same_param(r, h, nh, key, user_value(robot, &swim_robot_params[i]))) != SWIM_OK)
            return st;
    }
    if (servo) {
        if ((st = same_param(r, h, nh, "servo.amplitude_deg",
                             servo->amplitude * 180 / M_PI)) != SWIM_OK ||
            (st = same_param(r, h, nh, "servo.max_rate", servo->max_rate)) != SWIM_OK)
            return st;
    }
    return SWIM_OK;
}

/* Fills the map's parameters from the header (every robot key is there). */
static swim_status read_params(reader *r, const header_kv *h, int nh, swim_map *m)
{
    char key[96];
    swim_status st;
    double v;
    for (size_t i = 0; i < swim_robot_param_count; i++) {
        const swim_param_desc *d = &swim_robot_params[i];
        snprintf(key, sizeof key, "robot.%s", d->key);
        if ((st = header_number(r, h, nh, key, &v)) != SWIM_OK)
            return st;
        *(double *)((char *)&m->robot + d->offset) = v * d->to_si;
    }
    const char *bad_key;
    char why[300];
    if (swim_robot_validate(&m->robot, &bad_key, why, sizeof why) != SWIM_OK) {
        snprintf(key, sizeof key, "robot.%s", bad_key);
        return fail_at(r, header_find(h, nh, key)->line, "%s: %s", key, why);
    }
    double amp, lo, hi, pts, h0p;
    if ((st = header_number(r, h, nh, "map.h0_points", &h0p)) != SWIM_OK ||
        (st = header_number(r, h, nh, "map.h0_min", &m->h0_min)) != SWIM_OK ||
        (st = header_number(r, h, nh, "map.h0_max", &m->h0_max)) != SWIM_OK ||
        (st = header_number(r, h, nh, "servo.amplitude_deg", &amp)) != SWIM_OK ||
        (st = header_number(r, h, nh, "servo.max_rate", &m->max_rate)) != SWIM_OK ||
        (st = header_number(r, h, nh, "map.omega_min", &lo)) != SWIM_OK ||
        (st = header_number(r, h, nh, "map.omega_max", &hi)) != SWIM_OK ||
        (st = header_number(r, h, nh, "map.points", &pts)) != SWIM_OK ||
        (st = header_number(r, h, nh, "map.residual", &m->steady.residual)) != SWIM_OK)
        return st;
    if (!(amp > 0 && amp < 180 && m->max_rate > 0 && lo > 0 && hi > lo &&
          pts >= 4 && pts <= 1000 && pts == floor(pts) && h0p >= 4 &&
          h0p <= SWIM_MAP_MAX_H0 && h0p == floor(h0p) && m->h0_max > m->h0_min))
        return fail_at(r, 0, "the header's servo or grid parameters are out of range");
    m->amplitude = amp * M_PI / 180;
    m->grid.omega_min = lo;
    m->grid.omega_max = hi;
    m->grid.points = (int)pts;
    m->grid.h0_points = (int)h0p;
    return SWIM_OK;
}

static swim_status parse_row(reader *r, int line, char *text, swim_steady_cycle *c,
                             double *transient, int n_transient)
{
    double v[NCOLS];
    char *p = text;
    int total = NCOLS + n_transient;
    for (int k = 0; k < total; k++) {
        char *comma = strchr(p, ',');
        if ((k < total - 1) != (comma != NULL))
            return fail_at(r, line, "a row needs %d values", total);
        if (comma)
            *comma = '\0';
        double x;
        if (!swim_parse_double(p, &x))
            return fail_at(r, line, "'%s' is not a finite number", p);
        if (k < NCOLS)
            v[k] = x;
        else
            transient[k - NCOLS] = x;
        p = comma ? comma + 1 : p;
    }
    c->omega1 = v[0];
    c->omega2 = v[1];
    c->period = v[2];
    c->dtheta = v[3];
    c->dforward = v[4];
    c->dlateral = v[5];
    c->speed = v[6];
    c->offset = v[7];
    c->rocking = v[8];
    c->peak_rate = v[9];
    c->effort = v[10];
    c->residual = v[11];
    c->cycles = (int)v[12];
    c->converged = v[13] == 1.0;
    for (int k = 0; k < 4; k++)
        c->z[k] = v[14 + k];
    if (v[13] != 0.0 && v[13] != 1.0)
        return fail_at(r, line, "converged must be 0 or 1");
    if (!c->converged)
        return fail_at(r, line, "the point omega1 = %g, omega2 = %g did not converge: "
                       "identify the map again (more [map] max_cycles)",
                       v[0], v[1]);
    return SWIM_OK;
}

swim_status swim_map_parse(const char *name, const char *text, size_t size,
                           const swim_robot *robot, const swim_servo *servo,
                           swim_map *map, swim_error *err)
{
    reader r = {name, err, {0}};
    memset(map, 0, sizeof *map);
    if (size == 0 || text[size - 1] != '\n')
        return fail_at(&r, 0, "truncated: the file does not end with a checksum line");
    /* the last line is the checksum of everything before it */
    size_t last = size - 1;
    while (last > 0 && text[last - 1] != '\n')
        last--;
    size_t plen = strlen(CHECKSUM_PREFIX);
    if (size - last < plen || strncmp(text + last, CHECKSUM_PREFIX, plen) != 0)
        return fail_at(&r, 0, "truncated or not a swimctl map: no checksum line at "
                       "the end");
    char want[32];
    snprintf(want, sizeof want, "%016" PRIx64, fnv1a64(text, last));
    if (size - last - plen - 1 != 16 || strncmp(text + last + plen, want, 16) != 0)
        return fail_at(&r, 0, "checksum mismatch: the map was edited or damaged "
                       "(identify it again)");
    if (memchr(text, '\0', last))
        return fail_at(&r, 0, "NUL byte in the file");

    char *copy = malloc(last + 1);
    header_kv *h = calloc(64, sizeof *h);
    if (!copy || !h) {
        free(copy);
        free(h);
        return fail_at(&r, 0, "out of memory");
    }
    memcpy(copy, text, last);
    copy[last] = '\0';
    swim_status st = SWIM_OK;
    int nh = 0, line = 0, rows = 0, columns_seen = 0;
    char cols[8192];
    char *save = NULL;
    for (char *ln = strtok_r(copy, "\n", &save); ln && st == SWIM_OK;
         ln = strtok_r(NULL, "\n", &save)) {
        line++;
        if (line == 1) {
            if (strcmp(ln, FIRST_LINE) != 0)
                st = fail_at(&r, 1, "not a swimctl map (first line '%.40s')", ln);
            continue;
        }
        if (!columns_seen && ln[0] == '#') {
            char k[64], v[128];
            if (nh == 64 || sscanf(ln, "# %63s = %127s", k, v) != 2)
                st = fail_at(&r, line, "malformed header line");
            else {
                snprintf(h[nh].key, sizeof h[nh].key, "%s", k);
                snprintf(h[nh].value, sizeof h[nh].value, "%s", v);
                h[nh++].line = line;
            }
            continue;
        }
        if (!columns_seen) {
            columns_seen = 1;
            if ((st = read_params(&r, h, nh, map)) != SWIM_OK ||
                (st = check_params(&r, h, nh, robot, servo)) != SWIM_OK)
                continue;
            column_line(map->grid.h0_points, cols, sizeof cols);
            if (strcmp(ln, cols) != 0) {
                st = fail_at(&r, line, "expected the column line '%.60s...'", cols);
                continue;
            }
            swim_map tmp = *map;
            if (swim_map_alloc(map, &tmp.grid) != SWIM_OK) {
                st = fail_at(&r, line, "out of memory");
                continue;
            }
            map->robot = tmp.robot;
            map->amplitude = tmp.amplitude;
            map->max_rate = tmp.max_rate;
            map->steady = tmp.steady;
            map->h0_min = tmp.h0_min;
            map->h0_max = tmp.h0_max;
            continue;
        }
        int n = map->n;
        if (rows >= n * n) {
            st = fail_at(&r, line, "more than points^2 = %d rows", n * n);
            break;
        }
        swim_steady_cycle *c = &map->point[rows];
        double *tr = swim_map_transient_at(map, rows / n, rows % n, 0);
        if ((st = parse_row(&r, line, ln, c, tr,
                            map->grid.h0_points * SWIM_TR_NFIELDS)) != SWIM_OK)
            break;
        double w1 = swim_map_node(&map->grid, rows / n), w2 = swim_map_node(&map->grid, rows % n);
        if (fabs(c->omega1 - w1) > 1e-9 * w1 || fabs(c->omega2 - w2) > 1e-9 * w2)
            st = fail_at(&r, line, "the row is not at the grid node it should be");
        rows++;
    }
    if (st == SWIM_OK && (!columns_seen || rows != map->n * map->n))
        st = fail_at(&r, line, "not a complete map: %s",
                     columns_seen ? "rows missing" : "no column line");
    if (st == SWIM_OK && (st = swim_map_prepare(map)) != SWIM_OK)
        st = fail_at(&r, 0, "cannot build the interpolant");
    free(copy);
    free(h);
    if (st != SWIM_OK && map->point)
        swim_map_free(map);
    return st;
}

swim_status swim_map_load(const char *path, const swim_robot *robot,
                          const swim_servo *servo, swim_map *map, swim_error *err)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        swim_error_set(err, path, NULL, NULL, "cannot open: %s", strerror(errno));
        return SWIM_ERR_IO;
    }
    char *buf = NULL;
    size_t size = 0, cap = 0;
    swim_status st = SWIM_OK;
    for (;;) {
        if (size == cap) {
            cap = cap ? 2 * cap : 1 << 16;
            char *nb = cap <= (size_t)MAX_MAP_BYTES ? realloc(buf, cap) : NULL;
            if (!nb) {
                swim_error_set(err, path, NULL, NULL, "too large for a map");
                st = SWIM_ERR_INVALID;
                break;
            }
            buf = nb;
        }
        size_t got = fread(buf + size, 1, cap - size, f);
        size += got;
        if (got == 0)
            break;
    }
    if (st == SWIM_OK && ferror(f)) {
        swim_error_set(err, path, NULL, NULL, "read error");
        st = SWIM_ERR_IO;
    }
    fclose(f);
    if (st == SWIM_OK)
        st = swim_map_parse(path, buf ? buf : "", size, robot, servo, map, err);
    free(buf);
    return st;
}
