/* Map files: written with every parameter and a checksum, loaded strictly. */
#include "swim_map_io.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "swim_checked.h"
#include "swim_params_file.h"
#include "swim_number.h"
#include "swim_version.h"

#define FIRST_LINE "# swimctl cycle-averaged map, format 1"
#define COLUMNS "omega1,omega2,period,dtheta,dforward,dlateral,speed,offset," \
                "rocking,peak_rate,effort,residual,cycles,converged,h0,u0,v0,a0"
#define NCOLS 18 /* then SWIM_TR_NFIELDS per h0 node */

/* The column line: the fixed columns, then field_h<k> for every transient
 * field at every h0 node k. */
static void column_line(int h0_points, char *buf, size_t size)
{
    size_t n = (size_t)snprintf(buf, size, "%s", COLUMNS);
    for (int k = 0; k < h0_points && n < size; k++)
        for (int f = 0; f < SWIM_TR_NFIELDS && n < size; f++)
            n += (size_t)snprintf(buf + n, size - n, ",%s_h%d", swim_transient_names[f], k);
}

/* Every parameter a map depends on, as its header lines. */
static void write_params(FILE *f, const swim_map *m)
{
    fprintf(f, "%s\n", FIRST_LINE);
    swim_params_write(f, &m->robot, m->amplitude, m->max_rate);
    fprintf(f, "# map.omega_min = %.17g\n# map.omega_max = %.17g\n# map.points = %d\n",
            m->grid.omega_min, m->grid.omega_max, m->grid.points);
    fprintf(f, "# map.method = %s\n# map.residual = %.17g\n# map.rtol = %.17g\n"
               "# map.atol = %.17g\n# map.max_cycles = %d\n",
            swim_steady_method_name(m->steady.method), m->steady.residual,
            m->steady.sim.rtol, m->steady.sim.atol, m->steady.max_cycles);
    fprintf(f, "# map.h0_points = %d\n", m->grid.h0_points);
    fprintf(f, "# map.integrator = %s\n", swim_ode_type_name(m->steady.sim.integrator));
}

static void write_body(FILE *f, const swim_map *m)
{
    write_params(f, m);
    fprintf(f, "# map.h0_min = %.17g\n# map.h0_max = %.17g\n", m->h0_min, m->h0_max);
    fprintf(f, "# swimctl.version = %s\n", swim_version());
    char cols[8192];
    column_line(m->grid.h0_points, cols, sizeof cols);
    fprintf(f, "%s\n", cols);
    for (int k = 0; k < m->n * m->n; k++) {
        const swim_steady_cycle *c = &m->point[k];
        fprintf(f, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,"
                   "%.17g,%.17g,%.3g,%d,%d,%.17g,%.17g,%.17g,%.17g",
                c->omega1, c->omega2, c->period, c->dtheta, c->dforward, c->dlateral,
                c->speed, c->offset, c->rocking, c->peak_rate, c->effort, c->residual,
                c->cycles, c->converged, c->z[0], c->z[1], c->z[2], c->z[3]);
        int i = k / m->n, j = k % m->n;
        for (int h = 0; h < m->grid.h0_points; h++) {
            const double *t = swim_map_transient_at(m, i, j, h);
            for (int q = 0; q < SWIM_TR_NFIELDS; q++)
                fprintf(f, ",%.17g", t[q]);
        }
        fputc('\n', f);
    }
}

/* Runs a writer into memory; NULL on failure. */
static char *to_memory(void (*writer)(FILE *, const swim_map *), const swim_map *m,
                       size_t *size)
{
    char *buf = NULL;
    FILE *mem = open_memstream(&buf, size);
    if (!mem)
        return NULL;
    writer(mem, m);
    if (fclose(mem) != 0) {
        free(buf);
        return NULL;
    }
    return buf;
}

uint64_t swim_map_params_hash(const swim_robot *robot, double amplitude, double max_rate,
                              const swim_map_grid *grid, const swim_steady_settings *steady)
{
    static swim_map zero;
    swim_map m = zero;
    m.robot = *robot;
    m.amplitude = amplitude;
    m.max_rate = max_rate;
    m.grid = *grid;
    m.steady = *steady;
    size_t size;
    char *buf = to_memory(write_params, &m, &size);
    uint64_t h = buf ? swim_fnv1a64(buf, size) : 0;
    free(buf);
    return h;
}

uint64_t swim_map_checksum(const swim_map *map)
{
    size_t size;
    char *buf = to_memory(write_body, map, &size);
    uint64_t h = buf ? swim_fnv1a64(buf, size) : 0;
    free(buf);
    return h;
}

swim_status swim_map_write_to(swim_outfile *of, const swim_map *map, swim_error *err)
{
    size_t size;
    char *buf = to_memory(write_body, map, &size);
    if (!buf) {
        swim_error_set(err, of->path, NULL, NULL, "out of memory");
        return SWIM_ERR_NOMEM;
    }
    swim_checked_write_to(of->f, buf, size);
    free(buf);
    return SWIM_OK;
}

swim_status swim_map_write(const char *path, const swim_map *map, swim_error *err)
{
    swim_outfile of;
    swim_status st = swim_outfile_open(&of, path, err);
    if (st == SWIM_OK && (st = swim_map_write_to(&of, map, err)) != SWIM_OK)
        swim_outfile_abort(&of);
    return st == SWIM_OK ? swim_outfile_commit(&of, err) : st;
}

/* ---- loading ------------------------------------------------------------ */

typedef struct {
    const char *name;
    swim_error *err;
} reader;

#define fail_at(r, line, ...) swim_error_at((r)->err, (r)->name, line, __VA_ARGS__)

/* Fills the map's parameters from the header (every robot key is there). */
static swim_status read_params(reader *r, const swim_header_kv *h, int nh, swim_map *m)
{
    char key[96];
    swim_status st;
    double v;
    for (size_t i = 0; i < swim_robot_keys.count; i++) {
        const swim_key *d = &swim_robot_keys.key[i];
        snprintf(key, sizeof key, "robot.%s", d->key);
        if ((st = swim_header_number(r->name, h, nh, key, &v, r->err)) != SWIM_OK)
            return st;
        *(double *)((char *)&m->robot + d->offset) = v * d->to_si;
    }
    const char *bad_key;
    char why[300];
    if (swim_robot_validate(&m->robot, &bad_key, why, sizeof why) != SWIM_OK) {
        snprintf(key, sizeof key, "robot.%s", bad_key);
        return fail_at(r, swim_header_find(h, nh, key)->line, "%s: %s", key, why);
    }
    double amp, lo, hi, pts, h0p;
    const char *keys[] = {"map.h0_points", "map.h0_min", "map.h0_max", "servo.amplitude_deg",
                          "servo.max_rate", "map.omega_min", "map.omega_max", "map.points",
                          "map.residual"};
    double *dst[] = {&h0p, &m->h0_min, &m->h0_max, &amp, &m->max_rate, &lo, &hi, &pts,
                     &m->steady.residual};
    for (int k = 0; k < 9; k++)
        if ((st = swim_header_number(r->name, h, nh, keys[k], dst[k], r->err)) != SWIM_OK)
            return st;
    if (!(amp > 0 && amp < 180 && m->max_rate > 0 && lo > 0 && hi > lo && pts >= 4 &&
          pts <= 1000 && pts == floor(pts) && h0p >= 4 && h0p <= SWIM_MAP_MAX_H0 &&
          h0p == floor(h0p) && m->h0_max > m->h0_min && m->steady.residual > 0))
        return fail_at(r, 0, "the header's servo or grid parameters are out of range");
    if (hi > m->max_rate / (amp * M_PI / 180) * (1 + 1e-9))
        return fail_at(r, swim_header_find(h, nh, "map.omega_max")->line,
                       "map.omega_max %g is above the servo's limit max_rate / A = %g rad/s", hi,
                       m->max_rate / (amp * M_PI / 180));
    double max_cycles;
    if ((st = swim_header_number(r->name, h, nh, "map.max_cycles", &max_cycles, r->err)) != SWIM_OK)
        return st;
    if (!(max_cycles >= 1 && max_cycles <= 1e6 && max_cycles == floor(max_cycles)))
        return fail_at(r, swim_header_find(h, nh, "map.max_cycles")->line,
                       "map.max_cycles is not a whole number in 1..1000000");
    m->steady.max_cycles = (int)max_cycles;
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
            return fail_at(r, line, "'%s' is not a finite decimal number", p);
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
                       "identify the map again (more [map] max_cycles)", v[0], v[1]);
    if (v[12] != floor(v[12]) || v[12] < 1 || v[12] > 1e6)
        return fail_at(r, line, "cycles must be a whole number >= 1");
    return SWIM_OK;
}

/* What a steady cycle of this gait is, whoever wrote the file: the period
 * and the servo's figures follow from the gait, the speed from the
 * displacement, the residual is within the map's tolerance, and the rest
 * is within what any swimmer does (headings within half a turn, speeds
 * below 10 m/s). A forged file with its checksum made right stops here. */
static swim_status check_point(reader *r, int line, const swim_map *m, const swim_steady_cycle *c,
                               const double *tr, int n_transient)
{
    const double rel = 1e-9, w1 = c->omega1, w2 = c->omega2;
    double period = M_PI / w1 + M_PI / w2, dist = hypot(c->dforward, c->dlateral);
    double effort = swim_gait_cycle_effort(m->amplitude, w1, w2);
    if (!(fabs(c->period - period) <= rel * period))
        return fail_at(r, line, "period %g is not pi/omega1 + pi/omega2 = %.17g", c->period, period);
    if (!(fabs(c->peak_rate - m->amplitude * fmax(w1, w2)) <= rel * c->peak_rate))
        return fail_at(r, line, "peak_rate %g is not A max(omega1, omega2)", c->peak_rate);
    if (!(fabs(c->effort - effort) <= 1e-6 * effort))
        return fail_at(r, line, "effort %g is not the gait's %g", c->effort, effort);
    if (!(c->residual >= 0 && c->residual <= m->steady.residual * 1.01))
        return fail_at(r, line, "residual %g is above the map's tolerance %g: not converged",
                       c->residual, m->steady.residual);
    if (c->cycles > m->steady.max_cycles)
        return fail_at(r, line, "%d cycles, more than map.max_cycles %d", c->cycles,
                       m->steady.max_cycles);
    if (!(c->speed >= 0 && c->speed < 10 && fabs(c->speed * c->period - dist) <= 1e-6 * dist + 1e-15))
        return fail_at(r, line, "speed %g is not |displacement| / period (or not a swimmer's)",
                       c->speed);
    if (!(fabs(c->dtheta) <= M_PI && fabs(c->offset) <= M_PI && c->rocking >= 0 &&
          c->rocking <= M_PI))
        return fail_at(r, line, "a heading figure is beyond half a turn");
    for (int k = 0; k < 4; k++)
        if (!(fabs(c->z[k]) <= 1e3))
            return fail_at(r, line, "the steady state z%d = %g is not a swimmer's", k, c->z[k]);
    for (int k = 0; k < n_transient; k++) {
        int f = k % SWIM_TR_NFIELDS;
        double bound = f == SWIM_TR_DFORWARD || f == SWIM_TR_DLATERAL ? 10 * period
                       : f == SWIM_TR_HEND                           ? 1e3
                                                                      : 2 * M_PI;
        if (!(fabs(tr[k]) <= bound))
            return fail_at(r, line, "transient %s = %g is not a swimmer's",
                           swim_transient_names[f], tr[k]);
    }
    return SWIM_OK;
}

/* The header's parameters, checked against the caller's, and the storage
 * for the rows. */
static swim_status read_header(reader *r, const swim_checked_reader *cr, const swim_robot *robot,
                               const swim_servo *servo, swim_map *map)
{
    swim_status st;
    if ((st = read_params(r, cr->header, cr->n_header, map)) != SWIM_OK ||
        (st = swim_params_check(r->name, "map", cr->header, cr->n_header, robot, servo,
                                r->err)) != SWIM_OK)
        return st;
    char cols[8192];
    column_line(map->grid.h0_points, cols, sizeof cols);
    if (strcmp(cr->columns, cols) != 0)
        return fail_at(r, cr->columns_line, "expected the column line '%.60s...'", cols);
    swim_map tmp = *map;
    if (swim_map_alloc(map, &tmp.grid) != SWIM_OK)
        return fail_at(r, cr->columns_line, "out of memory");
    map->robot = tmp.robot;
    map->amplitude = tmp.amplitude;
    map->max_rate = tmp.max_rate;
    map->steady = tmp.steady;
    map->h0_min = tmp.h0_min;
    map->h0_max = tmp.h0_max;
    return SWIM_OK;
}

swim_status swim_map_parse(const char *name, const char *text, size_t size,
                           const swim_robot *robot, const swim_servo *servo, swim_map *map,
                           swim_error *err)
{
    reader r = {name, err};
    memset(map, 0, sizeof *map);
    swim_checked_reader cr;
    swim_status st = swim_checked_open(&cr, name, text, size, FIRST_LINE, "map", 1, err);
    if (st != SWIM_OK)
        return st;
    st = read_header(&r, &cr, robot, servo, map);
    int rows = 0, line = cr.columns_line;
    for (char *ln; st == SWIM_OK && (ln = swim_checked_row(&cr, &line));) {
        int n = map->n;
        if (rows >= n * n) {
            st = fail_at(&r, line, "more than points^2 = %d rows", n * n);
            break;
        }
        swim_steady_cycle *c = &map->point[rows];
        double *tr = swim_map_transient_at(map, rows / n, rows % n, 0);
        int nt = map->grid.h0_points * SWIM_TR_NFIELDS;
        if ((st = parse_row(&r, line, ln, c, tr, nt)) != SWIM_OK ||
            (st = check_point(&r, line, map, c, tr, nt)) != SWIM_OK)
            break;
        double w1 = swim_map_node(&map->grid, rows / n), w2 = swim_map_node(&map->grid, rows % n);
        if (fabs(c->omega1 - w1) > 1e-9 * w1 || fabs(c->omega2 - w2) > 1e-9 * w2)
            st = fail_at(&r, line, "the row is not at the grid node it should be");
        rows++;
    }
    if (st == SWIM_OK && rows != map->n * map->n)
        st = fail_at(&r, cr.line, "not a complete map: rows missing");
    if (st == SWIM_OK && (st = swim_map_prepare(map)) != SWIM_OK)
        st = fail_at(&r, 0, "cannot build the interpolant");
    swim_checked_close(&cr);
    if (st != SWIM_OK && map->point)
        swim_map_free(map);
    return st;
}

swim_status swim_map_load_exact(const char *path, const swim_robot *robot, const swim_servo *servo,
                                const swim_map_grid *grid, const swim_steady_settings *steady,
                                swim_map *map, swim_error *err)
{
    /* not a FIFO (it would block) nor a device: a regular file, checked on
     * the open descriptor */
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    struct stat st_;
    if (fd < 0 || fstat(fd, &st_) != 0 || !S_ISREG(st_.st_mode)) {
        swim_error_set(err, path, NULL, NULL, fd < 0 ? "cannot open: %s" : "not a regular file%s",
                       fd < 0 ? strerror(errno) : "");
        if (fd >= 0)
            close(fd);
        return SWIM_ERR_IO;
    }
    close(fd);
    char *text;
    size_t size;
    swim_status st = swim_read_file(path, &text, &size, err);
    if (st != SWIM_OK)
        return st;
    static swim_map zero;
    swim_map want = zero;
    want.robot = *robot;
    want.amplitude = servo->amplitude;
    want.max_rate = servo->max_rate;
    want.grid = *grid;
    want.steady = *steady;
    size_t psize;
    char *params = to_memory(write_params, &want, &psize);
    st = params ? SWIM_OK : SWIM_ERR_NOMEM;
    char *cursor = params, *ln;
    while (st == SWIM_OK && (ln = swim_next_line(&cursor))) {
        char needle[300];
        snprintf(needle, sizeof needle, "\n%s\n", ln);
        if (strncmp(ln, "# ", 2) == 0 && strcmp(ln, FIRST_LINE) != 0 && !strstr(text, needle)) {
            swim_error_set(err, path, NULL, NULL, "made with other parameters (no '%s')", ln + 2);
            st = SWIM_ERR_INVALID;
        }
    }
    free(params);
    if (st == SWIM_OK)
        st = swim_map_parse(path, text, size, robot, servo, map, err);
    free(text);
    return st;
}

