/* The record of the servo: a board made of the host-compiled runtime
 * (what uno_main.c does each tick, pulse and report alike), its CYCLEs
 * replayed by host/swim_servo_record.c, and every pulse compared, width
 * and time; a lost report and missed pulses are named, not hidden. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "swim_fw.h"
#include "swim_servo_record.h"

#define AMPLITUDE 8192 /* 45 deg */
#define TICKS 1500 /* 30 s: long enough for the clock's rate */

static const swim_link_hello hello = {SWIM_LINK_VERSION, SWIM_LINK_RESET_POWER, 50, 0, 1500,
                                      2000, 950, 2050, 2000, {0}, 5, AMPLITUDE};

typedef struct {
    double t[TICKS + 1];        /* each pulse's rise, s from the first cycle's start */
    int32_t us[TICKS + 1];
    long n;
} pulses;

static int32_t pulse_us(int16_t phi)
{
    int32_t us = 1500 + (((int32_t)phi * 2000) >> 15);
    return us < 950 ? 950 : us > 2050 ? 2050 : us;
}

/* A board in gait mode for TICKS ticks: a new gait each cycle (the next
 * one's GAIT in time), and in cycle 3 a GAIT NOW in its grace, as
 * uno_main.c takes frames before each tick. Its reports go to rec, sent
 * as their tick began (t = tick / 50 s from the first), and its pulses
 * to out. */
static void swim_board(swim_servo_record *rec, pulses *out)
{
    static const int16_t gaits[][2] = {{29491, 29491}, {28000, 24000}, {24000, 30000},
                                       {30000, 30000}, {20000, 26000}, {27000, 27000}};
    swim_fw fw;
    swim_fw_init(&fw, NULL, AMPLITUDE, 0, 0);
    swim_fw_set_gait(&fw, gaits[0][0], gaits[0][1]);
    out->t[0] = 0;
    out->us[0] = 1500;
    out->n = 1;
    int switched = 0;
    for (long j = 0; j < TICKS; j++) {
        uint16_t c = fw.cycles;
        if (fw.started && c == 2 && fw.cycle_ticks == 2 && !switched)
            switched = swim_fw_set_gait_now(&fw, 31000, 25000);
        if (fw.started)
            swim_fw_set_gait(&fw, gaits[(c + 1) % 6][0], gaits[(c + 1) % 6][1]);
        swim_link_cycle g = {0};
        g.omega1 = fw.omega1;
        g.omega2 = fw.omega2;
        g.begun1 = fw.begun1;
        g.begun2 = fw.begun2;
        g.switched = fw.switched;
        g.mode = SWIM_LINK_MODE_GAIT;
        int16_t phi = swim_fw_tick(&fw, 0);
        if (fw.cycles != c) {
            g.cycle = fw.cycles;
            double sent = 0.02 * (double)j + 0.0004;
            swim_servo_record_cycle(rec, &g, sent + 10.0 / 57600, sent + 34 * 10.0 / 57600);
        }
        out->t[out->n] = 0.02 * (double)(j + 1);
        out->us[out->n++] = pulse_us(phi);
    }
    assert_true(switched);
}

static void the_replay_is_the_board_pulse_for_pulse(void **state)
{
    (void)state;
    swim_servo_record rec;
    swim_servo_record_init(&rec, 57600);
    swim_servo_record_hello(&rec, &hello);
    pulses *board = malloc(sizeof *board);
    assert_non_null(board);
    swim_board(&rec, board);
    assert_true(rec.n >= 6);
    swim_servo_replay p;
    assert_int_equal(swim_servo_record_replay(&rec, &p), SWIM_OK);
    assert_int_equal(p.cycles, rec.n);
    assert_int_equal(p.switched, 1);
    assert_int_equal(p.lost, 0);
    assert_int_equal(p.missed, 0);
    for (long k = 0; k < p.cycles; k++)
        assert_int_equal(p.inexact[k], 0);
    /* the replay's clock: the first cycle began 0.4 ms before its reports
     * say (the board's work before it sends) */
    assert_true(fabs(p.start_at - 0.0004) < 1e-9);
    assert_true(fabs(p.rate - 1) < 1e-12);
    assert_true(p.n > 100);
    for (long k = 0; k < p.n; k++) {
        assert_true(fabs(p.pulse[k].t - board->t[k]) < 1e-9);
        assert_int_equal((int32_t)lround(p.pulse[k].width * 1e6), board->us[k]);
        double command = (board->us[k] - 1500) / 2000.0 * M_PI;
        assert_true(fabs(p.pulse[k].command - command) < 1e-12);
    }
    swim_servo_replay_free(&p);
    swim_servo_record_free(&rec);
    free(board);
}

/* A report lost (cycle 3's) and a missed period (in cycle 5) are named:
 * the lost cycle and the one after it, and the late one. */
static void what_the_replay_cannot_know_is_named(void **state)
{
    (void)state;
    swim_servo_record rec, gapped;
    swim_servo_record_init(&rec, 57600);
    swim_servo_record_init(&gapped, 57600);
    swim_servo_record_hello(&rec, &hello);
    swim_servo_record_hello(&gapped, &hello);
    pulses *board = malloc(sizeof *board);
    assert_non_null(board);
    swim_board(&rec, board);
    for (long k = 0; k < rec.n; k++) {
        swim_servo_report c = rec.cycle[k];
        if (c.report.cycle == 3)
            continue;
        c.report.missed = c.report.cycle >= 5 ? 1 : 0;
        swim_servo_record_cycle(&gapped, &c.report, c.first, c.arrived);
    }
    swim_servo_replay p;
    assert_int_equal(swim_servo_record_replay(&gapped, &p), SWIM_OK);
    assert_int_equal(p.cycles, rec.n);
    assert_int_equal(p.lost, 1);
    assert_int_equal(p.missed, 1);
    assert_int_equal(p.inexact[2], SWIM_REPLAY_LOST);
    assert_int_equal(p.inexact[3], SWIM_REPLAY_LOST);
    assert_int_equal(p.inexact[4], SWIM_REPLAY_MISSED);
    assert_int_equal(p.inexact[0] | p.inexact[1], 0);
    for (long k = 5; k < p.cycles; k++) /* missed counts once, in the cycle it grew */
        assert_int_equal(p.inexact[k], 0);
    swim_servo_replay_free(&p);
    /* reports this runtime does not make: 200 periods missed in a cycle, a
     * gait whose cycles would last longer than the reports took to come */
    swim_servo_record odd;
    for (int kind = 0; kind < 2; kind++) {
        swim_servo_record_init(&odd, 57600);
        swim_servo_record_hello(&odd, &hello);
        for (long k = 0; k < rec.n; k++) {
            swim_link_cycle c = rec.cycle[k].report;
            if (k == 2 && kind == 0)
                c.missed = 200;
            if (k == 2 && kind == 1)
                c.omega1 = c.begun1 = 1;
            swim_servo_record_cycle(&odd, &c, rec.cycle[k].first, rec.cycle[k].arrived);
        }
        assert_int_equal(swim_servo_record_replay(&odd, &p), SWIM_ERR_INVALID);
        assert_non_null(strstr(p.why, "do not replay"));
        assert_null(p.pulse);
        swim_servo_record_free(&odd);
    }
    /* a record without its HELLO cannot be replayed */
    swim_servo_record bare;
    swim_servo_record_init(&bare, 57600);
    swim_servo_record_cycle(&bare, &rec.cycle[0].report, 0, 0);
    assert_int_equal(swim_servo_record_replay(&bare, &p), SWIM_ERR_INVALID);
    swim_servo_record_free(&bare);
    swim_servo_record_free(&gapped);
    swim_servo_record_free(&rec);
    free(board);
}

/* A board whose clock runs 0.05 % slow against the host's (a resonator),
 * some reports stalled 0.1 s on the way: the clock is the line under the
 * reports, its rate and offset found through the stalls. */
static void the_clock_is_the_line_under_the_reports(void **state)
{
    (void)state;
    swim_servo_record rec, host;
    swim_servo_record_init(&rec, 57600);
    swim_servo_record_init(&host, 57600);
    swim_servo_record_hello(&rec, &hello);
    swim_servo_record_hello(&host, &hello);
    pulses *board = malloc(sizeof *board);
    assert_non_null(board);
    swim_board(&rec, board);
    assert_true(rec.n > 30);
    const double rate = 1.0005, offset = 0.25;
    for (long k = 0; k < rec.n; k++) {
        double late = k % 7 == 3 ? 0.1 : 0;
        swim_servo_record_cycle(&host, &rec.cycle[k].report,
                                offset + rate * rec.cycle[k].first + late,
                                offset + rate * rec.cycle[k].arrived + late);
    }
    swim_servo_replay p;
    assert_int_equal(swim_servo_record_replay(&host, &p), SWIM_OK);
    assert_true(fabs(p.rate - rate) < 1e-9);
    assert_true(fabs(p.start_at - (offset + rate * 0.0004)) < 1e-6); /* a byte's time, scaled */
    assert_true(fabs(p.pulse[p.n - 1].t - rate * board->t[p.n - 1]) < 1e-9);
    swim_servo_replay_free(&p);
    swim_servo_record_free(&host);
    swim_servo_record_free(&rec);
    free(board);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(the_replay_is_the_board_pulse_for_pulse),
        cmocka_unit_test(what_the_replay_cannot_know_is_named),
        cmocka_unit_test(the_clock_is_the_line_under_the_reports),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
