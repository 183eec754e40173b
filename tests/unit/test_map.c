/* The cycle-averaged map: steady states, the symmetries model.md gives,
 * agreement with long plain simulations, the interpolant against the full
 * model, one-cycle-ahead predictions, inverse queries, and map files. */
#include "support.h"

#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>
#include <string.h>

#include <inttypes.h>

#include "swim_checked.h"
#include "swim_map_check.h"
#include "swim_map_io.h"

#define A45 (45 * DEG)

static swim_map paper_map; /* 21 x 21 over the servo's range, built once */
static swim_robot paper;
static swim_steady_settings steady;
static swim_sim solver;     /* the steady solver's simulator, for the paper robot */

static int build_paper_map(void **state)
{
    (void)state;
    swim_robot_preset("paper", &paper);
    swim_steady_settings_default(&steady);
    swim_map_grid g = {1.0, 5.8 / A45, 21, 9};
    if (swim_steady_sim_init(&solver, &paper, A45, &steady) != SWIM_OK)
        return 1;
    return swim_map_build(&paper_map, &paper, A45, 5.8, &g, &steady, NULL, NULL) != SWIM_OK;
}

static int free_paper_map(void **state)
{
    (void)state;
    swim_map_free(&paper_map);
    swim_sim_free(&solver);
    return 0;
}

static const swim_steady_cycle *at(const swim_map *m, int i, int j)
{
    return &m->point[i * m->n + j];
}

static void every_point_converged(void **state)
{
    (void)state;
    int n = paper_map.n;
    assert_int_equal(swim_map_converged_count(&paper_map), n * n);
    double cycles = 0;
    for (int k = 0; k < n * n; k++) {
        assert_true(paper_map.point[k].residual <= 1e-9);
        cycles += paper_map.point[k].cycles;
    }
    assert_true(cycles / (n * n) <= 4.0); /* continuation + Broyden */
}

static void symmetric_gaits_do_not_turn_and_swaps_flip(void **state)
{
    (void)state;
    int n = paper_map.n;
    for (int i = 0; i < n; i++) {
        assert_near(at(&paper_map, i, i)->dtheta, 0, 1e-8);
        for (int j = 0; j < i; j++) {
            double a = at(&paper_map, i, j)->dtheta, b = at(&paper_map, j, i)->dtheta;
            assert_near(a, -b, 1e-8);
            assert_true(a < 0); /* faster positive lobe: clockwise */
        }
    }
}

/* Instant flaps: a cycle depends on omega1/omega2 only (its period on
 * their size); a flap that takes time to open breaks that. */
static void map_depends_on_the_ratio_only_with_instant_flaps(void **state)
{
    (void)state;
    swim_map_grid g = {1.0, 4.0, 7, 4}; /* nodes 1, 1.5, ..., 4 */
    swim_map m;
    for (int lag = 0; lag < 2; lag++) {
        swim_robot r = paper;
        r.flap_open_time = lag ? 0.13 : 0.0;
        assert_int_equal(swim_map_build(&m, &r, A45, 5.8, &g, &steady, NULL, NULL), SWIM_OK);
        /* (1, 1.5) and (2, 3): nodes (0, 1) and (2, 4) */
        const swim_steady_cycle *a = at(&m, 0, 1), *b = at(&m, 2, 4);
        assert_near(b->period, a->period / 2, 1e-12);
        if (!lag) {
            assert_near(b->dtheta, a->dtheta, 1e-8);
            assert_near(b->dforward, a->dforward, 1e-9);
            assert_near(b->dlateral, a->dlateral, 1e-9);
            assert_near(b->offset, a->offset, 1e-8);
            assert_near(b->speed, 2 * a->speed, 1e-8);
        } else {
            /* 0.08 deg here, seven orders above the instant flaps' gap */
            assert_true(fabs(b->dtheta - a->dtheta) > 0.02 * DEG);
            assert_true(fabs(b->dforward - a->dforward) > 1e-5);
        }
        swim_map_free(&m);
    }
}

/* Each map point against the last cycles of a long run from rest. */
static void points_agree_with_long_simulations(void **state)
{
    (void)state;
    swim_sim_settings set = steady.sim;
    int idx[][2] = {{0, 0}, {20, 0}, {3, 17}, {12, 9}, {20, 20}, {7, 2}};
    for (int q = 0; q < 6; q++) {
        const swim_steady_cycle *p = at(&paper_map, idx[q][0], idx[q][1]);
        swim_cycle last, prev;
        assert_int_equal(test_swim(&paper, A45, &set, p->omega1, p->omega2, 40,
                                   &last, &prev), SWIM_OK);
        assert_near(last.theta_mean - prev.theta_mean, p->dtheta, 1e-8);
        assert_near(last.theta_mean - last.theta_start, p->offset, 1e-8);
        double hm = last.theta_mean;
        double dx = last.state_end[SWIM_S_X] - last.state_start[SWIM_S_X];
        double dy = last.state_end[SWIM_S_Y] - last.state_start[SWIM_S_Y];
        assert_near(-sin(hm) * dx + cos(hm) * dy, p->dforward, 1e-8);
        assert_near(cos(hm) * dx + sin(hm) * dy, p->dlateral, 1e-8);
        assert_near(0.5 * (last.theta_max - last.theta_min), p->rocking, 1e-8);
        assert_near(last.state_start[SWIM_S_H], p->z[0], 1e-8);
    }
}

static void solvers_agree_and_never_fake_convergence(void **state)
{
    (void)state;
    double rest[SWIM_Z_MAX] = {0};
    swim_steady_cycle c[3];
    for (int m = 0; m < 3; m++) {
        swim_steady_settings s = steady;
        s.method = (swim_steady_method)m;
        assert_int_equal(swim_steady_solve(&solver, &s, 6.5, 2.5, rest, NULL, &c[m]),
                         SWIM_OK);
        assert_true(c[m].converged && c[m].residual <= 1e-9);
    }
    for (int m = 1; m < 3; m++)
        for (int i = 0; i < 3; i++)
            assert_near(c[m].z[i], c[0].z[i], 2e-9);
    /* Newton pays n + 1 cycles a step: the Broyden default is cheaper */
    assert_true(c[SWIM_STEADY_BROYDEN].cycles < c[SWIM_STEADY_NEWTON].cycles);

    swim_steady_settings tight = steady;
    tight.max_cycles = 2;
    swim_steady_cycle u;
    assert_int_equal(swim_steady_solve(&solver, &tight, 6.5, 2.5, rest, NULL, &u),
                     SWIM_OK);
    assert_false(u.converged);
    assert_true(u.residual > 1e-9);
    assert_int_equal(u.cycles, 2);
}

/* Exact at the nodes; between them within 0.25 deg of heading change per
 * cycle and 0.1 mm of advance of the full model (21 x 21 grid; a 41 x 41
 * grid gets within 0.05 deg). */
static void interpolant_is_exact_at_nodes_and_close_between(void **state)
{
    (void)state;
    int n = paper_map.n;
    for (int i = 0; i < n; i += 3)
        for (int j = 0; j < n; j += 2) {
            const swim_steady_cycle *p = at(&paper_map, i, j);
            assert_near(swim_map_eval(&paper_map, SWIM_MAP_DTHETA, p->omega1, p->omega2,
                                      NULL, NULL), p->dtheta, 1e-12);
            assert_near(swim_map_eval(&paper_map, SWIM_MAP_SPEED, p->omega1, p->omega2,
                                      NULL, NULL), p->speed, 1e-12);
        }
    double rest[SWIM_Z_MAX] = {0};
    for (int i = 0; i < n - 1; i += 4)
        for (int j = 1; j < n - 1; j += 5) {
            double w1 = 0.5 * (at(&paper_map, i, 0)->omega1 + at(&paper_map, i + 1, 0)->omega1);
            double w2 = 0.5 * (at(&paper_map, 0, j)->omega2 + at(&paper_map, 0, j + 1)->omega2);
            swim_steady_cycle c;
            assert_int_equal(swim_steady_solve(&solver, &steady, w1, w2, rest, NULL, &c),
                             SWIM_OK);
            assert_near(swim_map_eval(&paper_map, SWIM_MAP_DTHETA, w1, w2, NULL, NULL),
                        c.dtheta, 0.25 * DEG);
            assert_near(swim_map_eval(&paper_map, SWIM_MAP_DFORWARD, w1, w2, NULL, NULL),
                        c.dforward, 1e-4);
        }
    /* the gradient is that of the interpolant: central differences agree */
    double d1, d2, e = 1e-6;
    swim_map_eval(&paper_map, SWIM_MAP_DTHETA, 4.1, 2.3, &d1, &d2);
    double f1 = (swim_map_eval(&paper_map, SWIM_MAP_DTHETA, 4.1 + e, 2.3, NULL, NULL) -
                 swim_map_eval(&paper_map, SWIM_MAP_DTHETA, 4.1 - e, 2.3, NULL, NULL)) / (2 * e);
    double f2 = (swim_map_eval(&paper_map, SWIM_MAP_DTHETA, 4.1, 2.3 + e, NULL, NULL) -
                 swim_map_eval(&paper_map, SWIM_MAP_DTHETA, 4.1, 2.3 - e, NULL, NULL)) / (2 * e);
    assert_near(d1, f1, 1e-6);
    assert_near(d2, f2, 1e-6);
    double g1, g2, gh;
    swim_map_transient(&paper_map, SWIM_TR_DTHETA, 4.1, 2.3, 0.37, &g1, &g2, &gh);
    double fh = (swim_map_transient(&paper_map, SWIM_TR_DTHETA, 4.1, 2.3, 0.37 + e, 0, 0, 0) -
                 swim_map_transient(&paper_map, SWIM_TR_DTHETA, 4.1, 2.3, 0.37 - e, 0, 0, 0)) / (2 * e);
    assert_near(gh, fh, 1e-6);
}

/* One cycle ahead against the full model: far below 0.5 deg of heading
 * even across jumps between straight and the strongest turns, which a map
 * of steady cycles alone misses by about 15 deg. */
static void predictions_meet_the_heading_target(void **state)
{
    (void)state;
    swim_sim_settings set;
    swim_sim_settings_default(&set);
    for (int k = 0; k < SWIM_SEQ_COUNT; k++) {
        swim_prediction_error e;
        assert_int_equal(swim_map_check_sequence(&paper_map, &set, (swim_sequence_kind)k,
                                                 80, 3, &e), SWIM_OK);
        assert_int_equal(e.cycles, 78);
        assert_true(e.heading_rms < 0.1 * DEG);
        assert_true(e.heading_max < 0.3 * DEG);
        assert_true(e.position_rms < 0.02);
    }
}

static void fastest_gait_for_a_turn(void **state)
{
    (void)state;
    double w1, w2, got;
    double want = -20 * DEG;
    assert_int_equal(swim_map_gait_for_turn(&paper_map, want, &w1, &w2, &got), SWIM_OK);
    assert_near(got, want, 1e-8);
    assert_true(swim_map_admissible(&paper_map, w1, w2));
    double best = swim_map_eval(&paper_map, SWIM_MAP_DFORWARD, w1, w2, 0, 0) /
                  swim_map_eval(&paper_map, SWIM_MAP_PERIOD, w1, w2, 0, 0);
    /* no gait on a fine scan turns as much (within 0.2 deg) and is faster */
    double lo = paper_map.grid.omega_min, hi = paper_map.grid.omega_max;
    for (int a = 0; a <= 150; a++)
        for (int b = 0; b <= 150; b++) {
            double x = lo + (hi - lo) * a / 150, y = lo + (hi - lo) * b / 150;
            if (fabs(swim_map_eval(&paper_map, SWIM_MAP_DTHETA, x, y, 0, 0) - want) < 0.2 * DEG)
                assert_true(swim_map_eval(&paper_map, SWIM_MAP_DFORWARD, x, y, 0, 0) /
                                swim_map_eval(&paper_map, SWIM_MAP_PERIOD, x, y, 0, 0) <=
                            best + 2e-4);
        }
    /* straight: a symmetric gait, the fastest one (the servo's limit) */
    assert_int_equal(swim_map_gait_for_turn(&paper_map, 0, &w1, &w2, &got), SWIM_OK);
    assert_near(w1, w2, 1e-6);
    assert_near(w1, hi, 0.05);
    /* out of reach: the strongest turn that way */
    assert_int_equal(swim_map_gait_for_turn(&paper_map, -3.0, &w1, &w2, &got), SWIM_OK);
    assert_true(got > -3.0 && got < -80 * DEG);
    assert_near(w1, hi, 1e-9);
    assert_near(w2, lo, 1e-9);
}

static char *slurp(const char *path, size_t *size)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *buf = malloc((size_t)n + 1);
    assert_int_equal(fread(buf, 1, (size_t)n, f), (size_t)n);
    fclose(f);
    buf[n] = '\0';
    *size = (size_t)n;
    return buf;
}

/* Every field of every point and every transient value, bit for bit. */
static void assert_same_map(const swim_map *a, const swim_map *b)
{
    assert_int_equal(a->n, b->n);
    assert_int_equal(a->grid.h0_points, b->grid.h0_points);
    assert_true(a->h0_min == b->h0_min && a->h0_max == b->h0_max);
    assert_memory_equal(&a->robot, &b->robot, sizeof a->robot);
    assert_true(a->amplitude == b->amplitude && a->max_rate == b->max_rate);
    for (int k = 0; k < a->n * a->n; k++) {
        const swim_steady_cycle *p = &a->point[k], *q = &b->point[k];
        double x[] = {p->omega1, p->omega2, p->period, p->dtheta, p->dforward, p->dlateral,
                      p->speed, p->offset, p->rocking, p->peak_rate, p->effort,
                      p->z[0], p->z[1], p->z[2], p->z[3]};
        double y[] = {q->omega1, q->omega2, q->period, q->dtheta, q->dforward, q->dlateral,
                      q->speed, q->offset, q->rocking, q->peak_rate, q->effort,
                      q->z[0], q->z[1], q->z[2], q->z[3]};
        for (size_t f = 0; f < sizeof x / sizeof x[0]; f++)
            if (x[f] != y[f])
                fail_msg("point %d field %zu: %.17g vs %.17g", k, f, x[f], y[f]);
        assert_near(q->residual, p->residual, 5e-3 * p->residual); /* written %.3g */
        assert_int_equal(q->cycles, p->cycles);
        assert_int_equal(q->converged, p->converged);
    }
    long nt = (long)a->n * a->n * a->grid.h0_points * SWIM_TR_NFIELDS;
    assert_memory_equal(a->transient, b->transient, sizeof(double) * nt);
}

/* The file's body cut after `cut` bytes, with its checksum made right, so
 * that the parser (not the checksum) has to see the cut. */
static swim_status parse_cut(const char *text, size_t cut, swim_map *m, swim_error *err)
{
    swim_servo servo;
    swim_servo_default(&servo);
    char *buf = malloc(cut + 64);
    memcpy(buf, text, cut);
    if (cut > 0 && buf[cut - 1] != '\n')
        buf[cut++] = '\n';
    int n = snprintf(buf + cut, 64, "# checksum fnv1a64 = %016" PRIx64 "\n",
                     swim_fnv1a64(buf, cut));
    swim_status st = swim_map_parse("m.csv", buf, cut + (size_t)n, &paper, &servo, m, err);
    free(buf);
    return st;
}

static void map_files_round_trip_and_refuse_what_they_should(void **state)
{
    (void)state;
    char path[] = "/tmp/swim_map_test_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    swim_error err;
    swim_servo servo;
    swim_servo_default(&servo);
    assert_int_equal(swim_map_write(path, &paper_map, &err), SWIM_OK);
    swim_map m;
    assert_int_equal(swim_map_load(path, &paper, &servo, &m, &err), SWIM_OK);
    assert_same_map(&paper_map, &m);
    assert_true(swim_map_transient(&m, SWIM_TR_OFFSET, 3.3, 6.1, 0.5, 0, 0, 0) ==
                swim_map_transient(&paper_map, SWIM_TR_OFFSET, 3.3, 6.1, 0.5, 0, 0, 0));
    swim_map_free(&m);

    /* other parameters */
    swim_robot heavy = paper;
    heavy.mass = 1.2;
    assert_int_equal(swim_map_load(path, &heavy, &servo, &m, &err), SWIM_ERR_INVALID);
    assert_non_null(strstr(err.msg, ":2: the map was made with robot.mass = 1.03 but the "
                                    "scenario has 1.2"));
    swim_servo wide = servo;
    wide.amplitude = 40 * DEG;
    assert_int_equal(swim_map_load(path, &paper, &wide, &m, &err), SWIM_ERR_INVALID);
    assert_non_null(strstr(err.msg, "servo.amplitude_deg = 45"));

    size_t size;
    char *text = slurp(path, &size);
    /* truncated anywhere: the checksum refuses it */
    for (size_t cut = 1; cut < size; cut += size / 7)
        assert_int_equal(swim_map_parse("m.csv", text, cut, &paper, &servo, &m, &err),
                         SWIM_ERR_INVALID);
    /* and with the checksum made right, the parser: in the header, in the
     * rows, after the last row */
    const char *rows = strstr(text, "\nomega1,omega2,") + 1;
    const char *row1_end = strchr(strchr(rows, '\n') + 1, '\n');
    size_t body = (size_t)(strstr(text, "# checksum") - text);
    size_t cuts[] = {(size_t)(strstr(text, "# map.points") - text), (size_t)(rows - text) - 1,
                     (size_t)(row1_end - text) - 60, body - 60};
    const char *says[] = {"not a complete file", "not a complete file", "a row needs",
                          "a row needs"};
    for (int k = 0; k < 4; k++) {
        assert_int_equal(parse_cut(text, cuts[k], &m, &err), SWIM_ERR_INVALID);
        if (!strstr(err.msg, says[k]))
            fail_msg("cut at %zu: '%s', want '%s'", cuts[k], err.msg, says[k]);
    }
    /* whole rows missing */
    const char *last_row = text + body - 1;
    while (last_row[-1] != '\n')
        last_row--;
    assert_int_equal(parse_cut(text, (size_t)(last_row - text), &m, &err), SWIM_ERR_INVALID);
    assert_non_null(strstr(err.msg, "rows missing"));
    /* the whole body parses: the cut is what it refused */
    assert_int_equal(parse_cut(text, body, &m, &err), SWIM_OK);
    swim_map_free(&m);
    /* a header edited to match other parameters */
    char *edit = strstr(text, "# robot.mass = 1.03");
    assert_non_null(edit);
    memcpy(edit, "# robot.mass = 1.20", 19);
    assert_int_equal(swim_map_parse("m.csv", text, size, &heavy, &servo, &m, &err),
                     SWIM_ERR_INVALID);
    assert_non_null(strstr(err.msg, "m.csv: checksum mismatch"));
    free(text);
    unlink(path);
    close(fd);
}

/* The map's text with field `field` of its first row set to value (or a
 * header line replaced), its checksum made right, parsed. */
static swim_status parse_forged(const char *text, int field, const char *value,
                                const char *old_line, const char *new_line, swim_map *m,
                                swim_error *err)
{
    swim_servo servo;
    swim_servo_default(&servo);
    size_t body = (size_t)(strstr(text, "# checksum") - text);
    char *buf = malloc(body + 4096);
    char *out = buf;
    const char *row = strstr(text, "\nomega1,omega2,");
    row = strchr(row + 1, '\n') + 1; /* the first data row */
    const char *hl = old_line ? strstr(text, old_line) : NULL;
    for (const char *p = text; p < text + body;) {
        if (p == hl) {
            out += sprintf(out, "%s", new_line);
            p += strlen(old_line);
            continue;
        }
        if (p == row && field >= 0) {
            for (int k = 0; k < field; k++) {
                const char *c = strchr(p, ',');
                memcpy(out, p, (size_t)(c - p + 1));
                out += c - p + 1;
                p = c + 1;
            }
            out += sprintf(out, "%s", value);
            p += strcspn(p, ",\n");
            continue;
        }
        *out++ = *p++;
    }
    size_t n = (size_t)(out - buf);
    n += (size_t)sprintf(out, "# checksum fnv1a64 = %016" PRIx64 "\n", swim_fnv1a64(buf, n));
    swim_status st = swim_map_parse("m.csv", buf, n, &paper, &servo, m, err);
    free(buf);
    return st;
}

/* A map with its checksum made right but values no identification can
 * give is refused, at its line, for what is wrong. */
static void forged_maps_are_refused(void **state)
{
    (void)state;
    char path[] = "/tmp/swim_map_forged_XXXXXX";
    int fd = mkstemp(path);
    swim_error err;
    assert_int_equal(swim_map_write(path, &paper_map, &err), SWIM_OK);
    size_t size;
    char *text = slurp(path, &size);
    swim_map m;
    /* unchanged, it parses: what the cases change is what is refused */
    assert_int_equal(parse_forged(text, -1, NULL, NULL, NULL, &m, &err), SWIM_OK);
    swim_map_free(&m);
    struct {
        int field;
        const char *value, *says;
    } cases[] = {
        {2, "-1.5", "period -1.5 is not pi/omega1 + pi/omega2"},
        {2, "0", "period 0 is not"},
        {3, "1e300", "a heading figure is beyond half a turn"},
        {6, "12", "speed 12 is not |displacement| / period"},
        {9, "99", "peak_rate 99 is not A max(omega1, omega2)"},
        {10, "0.001", "effort 0.001 is not the gait's"},
        {11, "1000", "residual 1000 is above the map's tolerance"},
        {12, "2.5", "cycles must be a whole number"},
        {14, "1e9", "the steady state z0 = 1e+09 is not a swimmer's"},
        {18, "1e308", "transient dtheta = 1e+308 is not a swimmer's"},
        {21, "-1e308", "transient dforward = -1e+308 is not a swimmer's"},
        {4, "0x1p-3", "is not a finite decimal number"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        swim_status st = parse_forged(text, cases[i].field, cases[i].value, NULL, NULL, &m, &err);
        if (st == SWIM_OK) {
            swim_map_free(&m);
            fail_msg("case %zu (field %d = %s) accepted", i, cases[i].field, cases[i].value);
        }
        if (!strstr(err.msg, cases[i].says) || !strstr(err.msg, "m.csv:"))
            fail_msg("case %zu: '%s', want '%s'", i, err.msg, cases[i].says);
    }
    /* the header: a key given twice, a grid beyond the servo's limit */
    assert_int_equal(parse_forged(text, -1, NULL, "# map.points = 21\n",
                                  "# map.points = 21\n# map.points = 21\n", &m, &err),
                     SWIM_ERR_INVALID);
    assert_non_null(strstr(err.msg, "map.points given twice"));
    char line[80];
    snprintf(line, sizeof line, "# map.omega_max = %.17g\n", paper_map.grid.omega_max);
    assert_int_equal(parse_forged(text, -1, NULL, line, "# map.omega_max = 9\n", &m, &err),
                     SWIM_ERR_INVALID);
    assert_non_null(strstr(err.msg, "map.omega_max 9 is above the servo's limit"));
    free(text);
    unlink(path);
    close(fd);
}

/* An unconverged point is written honestly and refused on load. */
static void unconverged_maps_are_refused(void **state)
{
    (void)state;
    swim_map_grid g = {2.0, 5.0, 4, 4};
    swim_steady_settings s = steady;
    s.max_cycles = 2;
    swim_map m;
    assert_int_equal(swim_map_build(&m, &paper, A45, 5.8, &g, &s, NULL, NULL), SWIM_OK);
    assert_true(swim_map_converged_count(&m) < 16);
    char path[] = "/tmp/swim_map_test_XXXXXX";
    int fd = mkstemp(path);
    swim_error err;
    assert_int_equal(swim_map_write(path, &m, &err), SWIM_OK);
    swim_map_free(&m);
    assert_int_equal(swim_map_load(path, NULL, NULL, &m, &err), SWIM_ERR_INVALID);
    assert_non_null(strstr(err.msg, "did not converge"));
    unlink(path);
    close(fd);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(every_point_converged),
        cmocka_unit_test(symmetric_gaits_do_not_turn_and_swaps_flip),
        cmocka_unit_test(map_depends_on_the_ratio_only_with_instant_flaps),
        cmocka_unit_test(points_agree_with_long_simulations),
        cmocka_unit_test(solvers_agree_and_never_fake_convergence),
        cmocka_unit_test(interpolant_is_exact_at_nodes_and_close_between),
        cmocka_unit_test(predictions_meet_the_heading_target),
        cmocka_unit_test(fastest_gait_for_a_turn),
        cmocka_unit_test(map_files_round_trip_and_refuse_what_they_should),
        cmocka_unit_test(forged_maps_are_refused),
        cmocka_unit_test(unconverged_maps_are_refused),
    };
    return cmocka_run_group_tests(tests, build_paper_map, free_paper_map);
}
