/* The firmware runtime on the host: the exported table against the MPC at
 * its nodes, wrap-around, the phase accumulator over an hour, gait changes
 * only at cycle boundaries, phi against eq. (10), the cycle-mean estimator,
 * and table files (refused when edited or made for another robot). */
#include "support.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <sim_avr.h>

#include "swim_checked.h"
#include "swim_fingerprint.h"
#include "swim_sitl.h"
#include "swim_fw.h"
#include "swim_table_gen.h"
#include "swim_outfile.h"
#include "swim_table_io.h"

#define A45 (45 * DEG)

static swim_map map;
static swim_turn_table turns;
static swim_robot paper;
static swim_servo servo;
static swim_table *table;       /* 9 errors x 5 asymmetries */
static swim_table_values *values, *loaded;
static swim_fw_table_q15 fwt;
static char header[64];

static int setup(void **state)
{
    (void)state;
    swim_servo_default(&servo);
    if (test_paper_map(&paper, 15, 6, &map) != SWIM_OK ||
        swim_turn_table_build(&turns, &map) != SWIM_OK)
        return 1;
    swim_mpc_settings m;
    swim_mpc_settings_default(&m);
    table = malloc(sizeof *table);
    values = malloc(sizeof *values);
    loaded = malloc(sizeof *loaded);
    int bad;
    double bad_value;
    if (swim_table_generate(&map, &turns, &m, 9, 5, table) != SWIM_OK ||
        swim_table_quantise(table, SWIM_TABLE_Q15, 1.0, 5.8 / A45, values, &bad, &bad_value) !=
            SWIM_OK)
        return 1;
    snprintf(header, sizeof header, "/tmp/swim_table_test_%d.h", (int)getpid());
    swim_table_meta meta = {"test", "map", 1, &paper, A45, 5.8, "mpc"};
    swim_error err;
    swim_outfile of;
    if (swim_outfile_open(&of, header, &err) != SWIM_OK)
        return 1;
    swim_table_write_header(of.f, values, &meta);
    if (swim_outfile_commit(&of, &err) != SWIM_OK ||
        swim_table_load(header, &paper, &servo, loaded, &err) != SWIM_OK)
        return 1;
    fwt = (swim_fw_table_q15){9, 5, (uint8_t)swim_table_shift(5), loaded->q1, loaded->q2};
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    unlink(header);
    free(table);
    free(values);
    free(loaded);
    swim_map_free(&map);
    return 0;
}

/* At every node the board's lookup returns the MPC's decision, up to the
 * q15 quantisation (half an LSB: 1.2e-4 rad/s), the decision made afresh
 * from the situation the generator gives the node; the end nodes take
 * their neighbours' decisions, and none of them fell back. */
static void lookup_at_nodes_is_the_mpc_decision(void **state)
{
    (void)state;
    swim_mpc_settings set;
    swim_mpc_settings_default(&set);
    set.max_time = 0; /* as the table generator: no time budget */
    swim_mpc *m;
    char why[300];
    assert_int_equal(swim_mpc_new(&map, &turns, &set, NULL, &m, why, sizeof why), SWIM_OK);
    const double lsb = SWIM_FW_OMEGA_SCALE / 32768;
    for (int j = 0; j < 5; j++)
        for (int i = 0; i < 9; i++) {
            swim_table_situation s;
            swim_table_situation_at(&map, &turns, 9, 5, i, j, &s);
            assert_near(s.error, -M_PI + 2 * M_PI * i / 8, 1e-15);
            assert_near(s.asked, i == 0 ? -0.75 * M_PI : i == 8 ? 0.75 * M_PI : s.error, 1e-15);
            /* the cycle just swum: the node's asymmetry with one lobe at the
             * cruise gait, steady, and of cycle-mean heading 0 */
            double asym = -8.0 + 4.0 * j;
            assert_near(fmax(s.prev1, s.prev2), turns.cruise, 1e-12);
            assert_near(s.prev1 - s.prev2, fmax(-turns.cruise + map.grid.omega_min,
                                                fmin(turns.cruise - map.grid.omega_min, asym)),
                        1e-12);
            double v[SWIM_TR_NFIELDS];
            swim_map_transient_all(&map, s.prev1, s.prev2, s.start.h0, v, NULL, NULL, NULL);
            assert_near(v[SWIM_TR_HEND], s.start.h0, 1e-9);
            assert_near(s.start.theta_start - v[SWIM_TR_DTHETA] + v[SWIM_TR_OFFSET], 0, 1e-9);
            swim_mpc_set_state(m, &s.start, s.prev1, s.prev2);
            swim_goal goal = swim_goal_plain(s.asked, swim_line_along(0, 0, s.asked));
            swim_mpc_decision d;
            assert_int_equal(swim_mpc_decide(m, &goal, &d), SWIM_OK);
            assert_false(d.fallback);
            int16_t w1, w2;
            /* +8 rad/s is one past int16 (the last row is met from just
             * below), and so is +pi (the last column) */
            int32_t aq = -32768 + 16384 * j, eq = -32768 + 8192 * i;
            double tol = (aq > 32767 ? 2.5 : 0.5) * lsb + (eq > 32767 ? lsb : 0) + 1e-12;
            swim_fw_lookup_q15(&fwt, (int16_t)(eq > 32767 ? 32767 : eq),
                               (int16_t)(aq > 32767 ? 32767 : aq), &w1, &w2);
            assert_near(w1 * lsb, d.omega1, tol);
            assert_near(w2 * lsb, d.omega2, tol);
        }
    swim_mpc_free(m);
}

static void lookup_interpolates_and_wraps(void **state)
{
    (void)state;
    int16_t a1, a2, b1, b2, m1, m2;
    /* halfway between two error nodes: the mean of the two */
    swim_fw_lookup_q15(&fwt, 8192, 0, &a1, &a2);
    swim_fw_lookup_q15(&fwt, 16384, 0, &b1, &b2);
    swim_fw_lookup_q15(&fwt, 12288, 0, &m1, &m2);
    assert_true(abs(m1 - (a1 + b1) / 2) <= 1 && abs(m2 - (a2 + b2) / 2) <= 1);
    /* +-pi: the first entry at -32768, the last one approached from below */
    swim_fw_lookup_q15(&fwt, -32768, 0, &a1, &a2);
    assert_int_equal(a1, loaded->q1[2 * 9 + 0]);
    swim_fw_lookup_q15(&fwt, 32767, 0, &b1, &b2);
    assert_true(abs(b1 - loaded->q1[2 * 9 + 8]) <= 1);
    /* both ends turn the way of their neighbours: left for e -> +pi */
    assert_true(b2 > b1);
    assert_true(a1 > a2);
    /* the runtime's error wraps as int16 angles do: a reference of 165 deg
     * and a heading of -165 deg are 30 deg apart the short way (-5536) */
    swim_fw fw;
    swim_fw_init(&fw, &fwt, 8192, 30000, 1);
    swim_fw_tick(&fw, -30000);
    assert_int_equal(fw.last_error, -5536);
    swim_fw_set_reference(&fw, -30000);
    int16_t heading = 30000;
    for (int t = 0; t < 200; t++)
        swim_fw_tick(&fw, heading);
    assert_int_equal(fw.last_mean, 30000);
    assert_int_equal(fw.last_error, 5536);
    /* the float table agrees with the q15 one within its quantisation */
    swim_fw_table_f ft = {9, 5, loaded->f1, loaded->f2};
    float f1, f2;
    swim_fw_lookup_f(&ft, (float)(0.3 * M_PI), 1.5f, &f1, &f2);
    swim_fw_lookup_q15(&fwt, (int16_t)(0.3 * 32768), (int16_t)(1.5 / 8 * 32768), &a1, &a2);
    assert_near(f1, a1 / 4096.0, 2e-3);
    assert_near(f2, a2 / 4096.0, 2e-3);
}

/* The board's modes: idle (centred, no cycle) until told; the table on a
 * reference from rest; the host's gait from the next boundary, the last
 * one again (counted late) when none came; stopped at once. */
static void the_board_swims_only_when_told(void **state)
{
    (void)state;
    swim_fw fw;
    swim_fw_init(&fw, &fwt, 8192, 0, 0);
    for (int t = 0; t < 200; t++)
        assert_int_equal(swim_fw_tick(&fw, 1000), 0);
    assert_int_equal(fw.cycles, 0);
    assert_int_equal(swim_fw_mode(&fw), SWIM_FW_IDLE);
    swim_fw_set_reference(&fw, 0);
    assert_int_equal(swim_fw_mode(&fw), SWIM_FW_REFERENCE);
    int16_t first = swim_fw_tick(&fw, 0);
    assert_true(first > 0 && first < 8192 / 4); /* from rest: the positive lobe's start */
    while (fw.cycles < 2)
        swim_fw_tick(&fw, 0);
    int16_t w1 = swim_table_omega_q15(5.0), w2 = swim_table_omega_q15(3.0);
    swim_fw_set_gait(&fw, w1, w2);
    assert_int_equal(swim_fw_mode(&fw), SWIM_FW_REFERENCE); /* until the boundary */
    while (fw.cycles < 3)
        swim_fw_tick(&fw, 0);
    assert_int_equal(swim_fw_mode(&fw), SWIM_FW_GAIT);
    assert_int_equal(fw.omega1, w1);
    assert_int_equal(fw.omega2, w2);
    assert_int_equal(fw.late, 0);
    while (fw.cycles < 4) /* no new gait: the same again, late */
        swim_fw_tick(&fw, 0);
    assert_int_equal(fw.omega1, w1);
    assert_int_equal(fw.late, 1);
    swim_fw_stop(&fw);
    assert_int_equal(swim_fw_tick(&fw, 0), 0);
    assert_int_equal(swim_fw_mode(&fw), SWIM_FW_IDLE);
    uint16_t c = fw.cycles;
    for (int t = 0; t < 200; t++)
        assert_int_equal(swim_fw_tick(&fw, 0), 0);
    assert_int_equal(fw.cycles, c);
    /* from idle, the host's first two gaits: the first at once, the second at
     * the first boundary (as swim drive sends them, before the board ticks) */
    int16_t v1 = swim_table_omega_q15(6.0), v2 = swim_table_omega_q15(4.0);
    swim_fw_set_gait(&fw, w1, w2);
    swim_fw_set_gait(&fw, v1, v2);
    swim_fw_tick(&fw, 0);
    assert_int_equal(fw.omega1, w1);
    assert_int_equal(fw.omega2, w2);
    uint8_t late = fw.late;
    while (fw.cycles < c + 1)
        swim_fw_tick(&fw, 0);
    assert_int_equal(fw.omega1, v1);
    assert_int_equal(fw.omega2, v2);
    assert_int_equal(fw.late, late); /* neither was late */
    /* autostart: the table steers from power-up */
    swim_fw_init(&fw, &fwt, 8192, 0, 1);
    assert_int_equal(swim_fw_mode(&fw), SWIM_FW_REFERENCE);
    assert_true(swim_fw_tick(&fw, 0) > 0);
}

/* A GAIT for the cycle running (the host decides right after the board's
 * report): taken in the cycle's first SWIM_FW_GRACE_TICKS with phi
 * continuous, and the cycle not counted late; after them, the next
 * cycle's, and the cycle late (once). */
static void a_gait_for_the_running_cycle_within_its_grace(void **state)
{
    (void)state;
    swim_fw fw;
    swim_fw_init(&fw, &fwt, 8192, 0, 0);
    int16_t w = swim_table_omega_q15(7.0), v = swim_table_omega_q15(3.0),
            x = swim_table_omega_q15(5.0);
    assert_int_equal(swim_fw_set_gait_now(&fw, w, w), 1); /* idle: the first cycle, at once */
    while (fw.cycles < 1)
        swim_fw_tick(&fw, 0);
    assert_int_equal(fw.late, 1); /* it began with no gait of its own, yet */
    int16_t a = swim_fw_tick(&fw, 0), b = swim_fw_tick(&fw, 0);
    assert_int_equal(swim_fw_set_gait_now(&fw, v, v), 1);
    assert_int_equal(fw.late, 0);
    assert_int_equal(fw.omega1, v);
    int16_t c = swim_fw_tick(&fw, 0);
    /* phi goes on from where it is, more slowly */
    assert_true(a > 0 && b > a && c > b && c - b < b - a);
    int ticks = 3;
    while (fw.cycles < 2) {
        swim_fw_tick(&fw, 0);
        ticks++;
    }
    /* 2 ticks at 7 rad/s, the rest at 3: the period at 3 (104.7 ticks of
     * 50 Hz) less what the 2 fast ticks saved */
    assert_true(fabs(ticks - (2 * M_PI / 3.0 * 50 - 2 * (7.0 / 3.0 - 1))) <= 1.5);
    for (int k = 0; k <= SWIM_FW_GRACE_TICKS; k++)
        swim_fw_tick(&fw, 0);
    assert_int_equal(swim_fw_set_gait_now(&fw, x, x), 0); /* too late for this one */
    assert_int_equal(fw.omega1, v);
    assert_int_equal(fw.late, 1);
    while (fw.cycles < 3)
        swim_fw_tick(&fw, 0);
    assert_int_equal(fw.omega1, x); /* the next cycle's */
    assert_int_equal(fw.late, 1);
    /* this cycle began with a gait (the late one); its own, past its grace,
     * is late too: a host always a tick too slow is late every cycle */
    for (int k = 0; k <= SWIM_FW_GRACE_TICKS; k++)
        swim_fw_tick(&fw, 0);
    assert_int_equal(swim_fw_set_gait_now(&fw, w, w), 0);
    assert_int_equal(fw.late, 2);
}

/* The cycle mean's least and greatest sample, across +-pi as the
 * differences wrap. */
static void cycle_range_wraps(void **state)
{
    (void)state;
    swim_fw_mean m;
    swim_fw_mean_reset(&m);
    const int16_t samples[] = {32000, -32000, 31000, -31500, 30500};
    for (int i = 0; i < 5; i++)
        swim_fw_mean_add(&m, samples[i]);
    assert_int_equal(swim_fw_mean_low(&m), 30500);
    assert_int_equal(swim_fw_mean_high(&m), -31500); /* 30500 .. -31500 the short way */
}

/* An hour at 50 Hz: every cycle boundary within a tick of k T. */
static void phase_accumulator_does_not_drift(void **state)
{
    (void)state;
    int16_t w1 = swim_table_omega_q15(6.1), w2 = swim_table_omega_q15(2.3);
    double T = M_PI / (w1 / 4096.0) + M_PI / (w2 / 4096.0);
    swim_fw_gen g;
    swim_fw_gen_init(&g, 8192, w1, w2);
    long cycles = 0;
    double worst = 0;
    for (long t = 1; t <= 3600L * SWIM_FW_TICK_HZ; t++) {
        uint8_t end;
        swim_fw_gen_tick(&g, &end);
        if (end) {
            cycles++;
            worst = fmax(worst, fabs(t - cycles * T * SWIM_FW_TICK_HZ));
        }
    }
    assert_near(cycles, 3600 / T, 1.0);
    assert_true(worst <= 1.0);
}

/* A gait set mid-cycle starts at the next boundary, not before. */
static void gait_changes_only_at_cycle_boundaries(void **state)
{
    (void)state;
    swim_fw_gen g;
    swim_fw_gen_init(&g, 8192, swim_table_omega_q15(5), swim_table_omega_q15(5));
    uint32_t inc0 = g.inc[0];
    uint8_t end = 0;
    for (int t = 0; t < 20; t++)
        swim_fw_gen_tick(&g, &end);
    swim_fw_gen_set(&g, swim_table_omega_q15(7), swim_table_omega_q15(2));
    int ticks = 0;
    do {
        assert_int_equal(g.inc[0], inc0);
        swim_fw_gen_tick(&g, &end);
        ticks++;
    } while (!end);
    assert_true(g.inc[0] == swim_fw_increment(swim_table_omega_q15(7)));
    assert_true(ticks < 63); /* one cycle at 5 rad/s is 63 ticks */
}

/* phi against A sin(omega t) of eq. (10), sampled at the ticks. */
static void phi_follows_eq_10(void **state)
{
    (void)state;
    double w1 = 6.0, w2 = 3.0, A = 0.25 * M_PI; /* 8192 = pi / 4 */
    swim_fw_gen g;
    swim_fw_gen_init(&g, 8192, swim_table_omega_q15(w1), swim_table_omega_q15(w2));
    double T = M_PI / w1 + M_PI / w2, worst = 0;
    for (int t = 1; t < 400; t++) {
        uint8_t end;
        double phi = swim_fw_gen_tick(&g, &end) * M_PI / 32768;
        double tc = fmod((double)t / SWIM_FW_TICK_HZ, T);
        double want = tc < M_PI / w1 ? A * sin(w1 * tc) : -A * sin(w2 * (tc - M_PI / w1));
        worst = fmax(worst, fabs(phi - want));
    }
    /* q15 and the quantised frequencies (a few 1e-4 rad/s) over 8 s */
    assert_true(worst < 3e-3);
}

static void cycle_mean_heading(void **state)
{
    (void)state;
    swim_fw_mean m;
    swim_fw_mean_reset(&m);
    for (int k = 0; k < 50; k++)
        swim_fw_mean_add(&m, 1234);
    assert_int_equal(swim_fw_mean_value(&m), 1234);
    /* a ramp: its middle */
    swim_fw_mean_reset(&m);
    for (int k = 0; k <= 100; k++)
        swim_fw_mean_add(&m, (int16_t)(-5000 + 100 * k));
    assert_int_equal(swim_fw_mean_value(&m), 0);
    /* samples on both sides of +-pi average to +-pi, not to 0 */
    swim_fw_mean_reset(&m);
    for (int k = 0; k < 40; k++)
        swim_fw_mean_add(&m, (int16_t)(k % 2 ? 32700 : -32700));
    int16_t v = swim_fw_mean_value(&m);
    assert_true(v > 32600 || v < -32600);
}

static void table_files_refuse_edits_and_other_robots(void **state)
{
    (void)state;
    swim_error err;
    swim_table_values *t = malloc(sizeof *t);
    swim_robot heavy = paper;
    heavy.mass = 1.5;
    assert_int_equal(swim_table_load(header, &heavy, &servo, t, &err), SWIM_ERR_INVALID);
    assert_non_null(strstr(err.msg, "the table was made with robot.mass = 1.03 but the "
                                    "scenario has 1.5"));
    /* one value edited */
    FILE *f = fopen(header, "rb");
    char *text = calloc(1, 200000);
    size_t n = fread(text, 1, 199999, f);
    fclose(f);
    char *p = strstr(text, "swim_table_omega2[");
    p = strchr(p, '{') + 1;
    while (*p == ' ' || *p == '\n')
        p++;
    while (p[1] >= '0' && p[1] <= '9')
        p++; /* the last digit of the first value: one less (or more) */
    *p = *p > '0' ? (char)(*p - 1) : '1';
    char edited[80];
    snprintf(edited, sizeof edited, "%s.edited.h", header);
    f = fopen(edited, "wb");
    fwrite(text, 1, n, f);
    fclose(f);
    assert_int_equal(swim_table_load(edited, &paper, &servo, t, &err), SWIM_ERR_INVALID);
    assert_non_null(strstr(err.msg, "checksum mismatch"));
    unlink(edited);
    /* the CSV twin loads to the same values */
    char csv[80];
    snprintf(csv, sizeof csv, "%s.csv", header);
    swim_table_meta meta = {"test", "map", 1, &paper, A45, 5.8, "mpc"};
    swim_outfile of;
    assert_int_equal(swim_outfile_open(&of, csv, &err), SWIM_OK);
    assert_int_equal(swim_table_write_csv(of.f, values, &meta), SWIM_OK);
    assert_int_equal(swim_outfile_commit(&of, &err), SWIM_OK);
    assert_int_equal(swim_table_load(csv, &paper, &servo, t, &err), SWIM_OK);
    assert_int_equal(t->n * t->m, 45);
    assert_memory_equal(t->q1, loaded->q1, 45 * sizeof(int16_t));
    assert_memory_equal(t->q2, loaded->q2, 45 * sizeof(int16_t));
    unlink(csv);
    free(text);
    free(t);
}

/* text with `from` (its first occurrence) replaced by `to`, written to
 * path with its checksum line made right. */
static void write_forged(const char *path, const char *text, const char *from, const char *to)
{
    size_t body = (size_t)(strstr(text, "# checksum") - text);
    char *buf = malloc(body + strlen(to) + 1);
    const char *at = strstr(text, from);
    assert_true(at && at < text + body);
    size_t pre = (size_t)(at - text);
    memcpy(buf, text, pre);
    strcpy(buf + pre, to);
    size_t n = pre + strlen(to);
    memcpy(buf + n, at + strlen(from), body - pre - strlen(from));
    n += body - pre - strlen(from);
    swim_error err;
    assert_int_equal(swim_checked_write(path, buf, n, &err), SWIM_OK);
    free(buf);
}

/* Table files with their checksums made right but values no export can
 * give are refused, for what is wrong. */
static void forged_tables_are_refused(void **state)
{
    (void)state;
    char csv[80], *text = NULL;
    size_t size = 0;
    snprintf(csv, sizeof csv, "%s.forged.csv", header);
    swim_table_meta meta = {"test", "map", 1, &paper, A45, 5.8, "mpc"};
    FILE *mem = open_memstream(&text, &size);
    assert_int_equal(swim_table_write_csv(mem, values, &meta), SWIM_OK);
    fclose(mem);
    /* the first two rows, as written */
    const char *r0 = strstr(text, "omega2_q15\n") + strlen("omega2_q15\n");
    const char *r1 = strchr(r0, '\n') + 1, *r2 = strchr(r1, '\n') + 1;
    char row0[200], row1[200], swapped[400], forged[200];
    snprintf(row0, sizeof row0, "%.*s", (int)(r1 - r0), r0);
    snprintf(row1, sizeof row1, "%.*s", (int)(r2 - r1), r1);
    snprintf(swapped, sizeof swapped, "%s%s", row1, row0);
    const char *end = strstr(text, "# checksum"), *lr = end - 1;
    while (lr[-1] != '\n')
        lr--;
    char lastrow[200]; /* with the newline before it: a row's end may repeat */
    snprintf(lastrow, sizeof lastrow, "\n%.*s", (int)(end - lr), lr);
    char both[400];
    snprintf(both, sizeof both, "%s%s", row0, row1);
    /* row 0 with its omega1 column moved by 0.5 rad/s, the q15 ones kept */
    const char *c2 = strchr(strchr(row0, ',') + 1, ',') + 1, *c3 = strchr(c2, ',');
    snprintf(forged, sizeof forged, "%.*s%.9g%s", (int)(c2 - row0), row0, atof(c2) + 0.5, c3);
    swim_table_values *t = malloc(sizeof *t);
    swim_error err;
    struct {
        const char *from, *to, *says;
    } cases[] = {
        {both, swapped, "the row is not at node 0"},
        {"# table.points = 9\n", "# table.points = 9\n# table.points = 9\n", "given twice"},
        {"# table.points = 9\n", "# table.points = 5\n", "the row is not at node 1"},
        {"# table.points = 9\n", "# table.points = 4294967305\n", "is no table"},
        {row0, forged, "the omega and q15 columns disagree"},
        {row0, "", "the row is not at node 0"},
        {lastrow, "\n", "not a complete table: 44 rows of 9 x 5"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        write_forged(csv, text, cases[i].from, cases[i].to);
        if (swim_table_load(csv, &paper, &servo, t, &err) == SWIM_OK)
            fail_msg("case %zu accepted", i);
        if (!strstr(err.msg, cases[i].says))
            fail_msg("case %zu: '%s', want '%s'", i, err.msg, cases[i].says);
    }
    /* a q15 value beyond int16 in a row */
    char *last = strrchr(row0, ',');
    snprintf(forged, sizeof forged, "%.*s,70000\n", (int)(last - row0), row0);
    write_forged(csv, text, row0, forged);
    assert_int_equal(swim_table_load(csv, &paper, &servo, t, &err), SWIM_ERR_INVALID);
    assert_non_null(strstr(err.msg, "within int16"));
    /* the header file: its sizes parsed strictly, once each */
    FILE *f = fopen(header, "rb");
    char *h = calloc(1, 200000);
    size_t hn = fread(h, 1, 199999, f);
    fclose(f);
    char edited[96];
    snprintf(edited, sizeof edited, "%s.forged.h", header);
    const char *from[] = {"#define SWIM_TABLE_N 9\n", "#define SWIM_TABLE_N 9\n",
                          " *   robot.mass = 1.03\n"};
    const char *to[] = {"#define SWIM_TABLE_N 4294967305\n",
                        "#define SWIM_TABLE_N 9\n#define SWIM_TABLE_N 9\n",
                        " *   robot.mass = 1.03\n *   robot.mass = 1.03\n"};
    const char *says[] = {"no single whole SWIM_TABLE_N", "no single whole SWIM_TABLE_N",
                          "robot.mass given twice"};
    for (int i = 0; i < 3; i++) {
        char *copy = malloc(hn + 100), *at = strstr(h, from[i]);
        assert_non_null(at);
        size_t pre = (size_t)(at - h);
        memcpy(copy, h, pre);
        strcpy(copy + pre, to[i]);
        strcat(copy, at + strlen(from[i]));
        f = fopen(edited, "wb");
        fputs(copy, f);
        fclose(f);
        free(copy);
        assert_int_equal(swim_table_load(edited, &paper, &servo, t, &err), SWIM_ERR_INVALID);
        if (!strstr(err.msg, says[i]))
            fail_msg("case %d: '%s', want '%s'", i, err.msg, says[i]);
    }
    unlink(edited);
    unlink(csv);
    free(h);
    free(text);
    free(t);
}

/* What a program was made for: the header's identity is the robot's
 * fingerprint over the table's; another robot, or another table, changes
 * its part only; the bytes a board keeps give it back. */
static void identities_name_robot_and_table(void **state)
{
    (void)state;
    char *text;
    size_t size;
    swim_error err;
    assert_int_equal(swim_read_file(header, &text, &size, &err), SWIM_OK);
    const char *d = strstr(text, "#define SWIM_TABLE_IDENTITY 0x");
    assert_non_null(d);
    unsigned long long id = strtoull(d + strlen("#define SWIM_TABLE_IDENTITY 0x"), NULL, 16);
    uint32_t robot = swim_fingerprint_robot(&paper, A45, 5.8), tab = swim_fingerprint_table(loaded);
    assert_true(robot != 0 && tab != 0);
    assert_true(id == swim_identity_make(robot, tab));
    uint8_t bytes[8];
    swim_identity_to_bytes(id, bytes);
    char list[80];
    snprintf(list, sizeof list, "{0x%02x, 0x%02x, 0x%02x, 0x%02x, 0x%02x, 0x%02x, 0x%02x, 0x%02x}",
             bytes[0], bytes[1], bytes[2], bytes[3], bytes[4], bytes[5], bytes[6], bytes[7]);
    assert_non_null(strstr(text, list)); /* SWIM_TABLE_IDENTITY_BYTES, least significant first */
    assert_true(swim_identity_from_bytes(bytes) == id);
    free(text);
    swim_robot heavy = paper;
    heavy.mass *= 1.01;
    assert_true(swim_fingerprint_robot(&heavy, A45, 5.8) != robot);
    assert_true(swim_fingerprint_robot(&paper, A45, 5.7) != robot); /* the servo counts too */
    swim_table_values other = *loaded;
    other.q1[3]++;
    assert_true(swim_fingerprint_table(&other) != tab);
    char words[64];
    swim_identity_text(swim_identity_make(0x1a2b3c4d, 0x5e6f7a8b), words, sizeof words);
    assert_string_equal(words, "robot 1a2b3c4d, table 5e6f7a8b");
}

/* simavr's global logger is the caller's again once the library is done
 * with a board, or with checking a program. */
static void quiet_logger(avr_t *avr, const int level, const char *format, va_list ap)
{
    (void)avr;
    (void)level;
    (void)format;
    (void)ap;
}

static void simavr_logger_is_restored(void **state)
{
    (void)state;
    avr_logger_p before = avr_global_logger_get();
    avr_global_logger_set(quiet_logger);
    swim_sitl_config c;
    swim_sitl_config_default(&c);
    c.elf = "/nonexistent.elf";
    swim_plant *p;
    assert_int_equal(swim_sitl_new(&c, &p), SWIM_OK);
    assert_ptr_not_equal(avr_global_logger_get(), quiet_logger); /* the board's own */
    swim_plant_free(p);
    assert_ptr_equal(avr_global_logger_get(), quiet_logger);
    char why[300];
    swim_program prog;
    assert_int_equal(swim_sitl_check_program("/proc/self/exe", &prog, why, sizeof why),
                     SWIM_ERR_INVALID);
    assert_non_null(strstr(why, "not an AVR program"));
    assert_ptr_equal(avr_global_logger_get(), quiet_logger);
    avr_global_logger_set(before);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(lookup_at_nodes_is_the_mpc_decision),
        cmocka_unit_test(lookup_interpolates_and_wraps),
        cmocka_unit_test(phase_accumulator_does_not_drift),
        cmocka_unit_test(gait_changes_only_at_cycle_boundaries),
        cmocka_unit_test(phi_follows_eq_10),
        cmocka_unit_test(cycle_mean_heading),
        cmocka_unit_test(table_files_refuse_edits_and_other_robots),
        cmocka_unit_test(forged_tables_are_refused),
        cmocka_unit_test(simavr_logger_is_restored),
        cmocka_unit_test(the_board_swims_only_when_told),
        cmocka_unit_test(a_gait_for_the_running_cycle_within_its_grace),
        cmocka_unit_test(cycle_range_wraps),
        cmocka_unit_test(identities_name_robot_and_table),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
