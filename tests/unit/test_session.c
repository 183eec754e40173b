/* The host's session with a board (host/swim_board_session.c), on a fake
 * clock and a scripted board: the safety rules every drive and every
 * board in the loop rests on, each with the failure it guards against. */
#include "support.h"

#include <stdio.h>
#include <string.h>

#include "swim_board_session.h"
#include "swim_identity.h"

#define ID_ROBOT 0x11223344u
#define ID_TABLE 0x55667788u

/* The board's side: what the host sent it, decoded, and what it says. */
typedef struct {
    swim_link_decoder rx;
    int sent[SWIM_LINK_TYPES];      /* frames of each type the host sent */
    uint8_t stop_seq[64];
    int restarts, warnings, cycles;
    char warning[400];
    double now;
} fake_board;

static void to_board(void *user, const uint8_t *bytes, size_t n)
{
    fake_board *b = user;
    for (size_t i = 0; i < n; i++)
        swim_link_push(&b->rx, bytes[i]);
    swim_link_frame f;
    while (swim_link_pop(&b->rx, &f)) {
        if (f.type == SWIM_LINK_STOP && b->sent[SWIM_LINK_STOP] < 64)
            b->stop_seq[b->sent[SWIM_LINK_STOP]] = f.seq;
        b->sent[f.type]++;
    }
}

static double board_now(void *user)
{
    return ((fake_board *)user)->now;
}

static void restarted(void *user)
{
    ((fake_board *)user)->restarts++;
}

static void cycle_seen(void *user, const swim_link_cycle *c)
{
    (void)c;
    ((fake_board *)user)->cycles++;
}

static void event(void *user, const swim_plant_event *e)
{
    fake_board *b = user;
    if (e->kind == SWIM_EVENT_WARNING) {
        b->warnings++;
        snprintf(b->warning, sizeof b->warning, "%s", e->text);
    }
}

typedef struct {
    fake_board board;
    swim_plant_outcome out;
    swim_board_session s;
    uint8_t board_seq;
} rig;

/* A session in gait (or reference) mode, its clock at 0. */
static void rig_init(rig *r, int reference)
{
    memset(r, 0, sizeof *r);
    swim_link_decoder_init(&r->board.rx);
    swim_board_session_settings set;
    swim_board_session_settings_default(&set);
    set.link.identity = swim_identity_make(ID_ROBOT, ID_TABLE);
    set.link.check_robot = 1;
    set.reference = reference;
    set.longest_cycle = 2.0;
    swim_board_session_hooks h = {to_board, board_now, NULL, restarted, cycle_seen, event,
                                  &r->board};
    swim_board_session_init(&r->s, &set, &h, &r->out, 0);
}

/* The board sends a frame at t. */
static void says(rig *r, double t, uint8_t type, const uint8_t *payload, uint8_t len)
{
    r->board.now = t;
    swim_link_frame f = {type, r->board_seq++, len, {0}};
    if (len)
        memcpy(f.payload, payload, len);
    uint8_t b[SWIM_LINK_MAX_FRAME];
    uint8_t n = swim_link_encode(&f, b);
    for (uint8_t i = 0; i < n; i++)
        swim_board_session_receive(&r->s, t, b[i]);
}

static void says_hello(rig *r, double t, uint8_t version, uint8_t flags, uint8_t len)
{
    swim_link_hello h = {version, SWIM_LINK_RESET_EXTERNAL, 50, flags, 1500, 2000, 950, 2050,
                         2000, {0}, 5, 5461};
    swim_identity_to_bytes(swim_identity_make(ID_ROBOT, ID_TABLE), h.identity);
    uint8_t p[SWIM_LINK_MAX_PAYLOAD];
    swim_link_pack_hello(&h, p);
    if (!(flags & SWIM_LINK_HELLO_ANSWER))
        r->board_seq = 0; /* a boot begins its seq again */
    says(r, t, SWIM_LINK_HELLO, p, len);
}

static void says_cycle(rig *r, double t, uint16_t cycle, uint8_t late, uint16_t accepted)
{
    swim_link_cycle c = {cycle, 0, -10, 10, 20480, 20480, accepted, 0, 0, 0, late,
                         SWIM_LINK_MODE_GAIT, 0, 0, 20480, 20480};
    uint8_t p[SWIM_LINK_MAX_PAYLOAD];
    says(r, t, SWIM_LINK_CYCLE, p, swim_link_pack_cycle(&c, p));
}

static void says_status(rig *r, double t, uint8_t why)
{
    swim_link_status st = {SWIM_LINK_MODE_IDLE, why, 3};
    uint8_t p[SWIM_LINK_MAX_PAYLOAD];
    says(r, t, SWIM_LINK_STATUS, p, swim_link_pack_status(&st, p));
}

/* The watch every 0.1 s from t0 to t1, the board answering each HELLO
 * asked (asks: its answers); the time of the first fault (NAN: none). */
static double watch_until(rig *r, double t0, double t1, int answer)
{
    for (double t = t0; t <= t1 + 1e-9; t += 0.1) {
        int asked = r->board.sent[SWIM_LINK_HELLO];
        r->board.now = t;
        swim_board_session_watch(&r->s, t, 1);
        swim_board_session_stream(&r->s, t, NULL, NAN, NAN);
        if (r->out.st != SWIM_OK)
            return t;
        if (answer && r->board.sent[SWIM_LINK_HELLO] > asked)
            says_hello(r, t + 0.005, SWIM_LINK_VERSION, SWIM_LINK_HELLO_ANSWER,
                       SWIM_LINK_HELLO_LEN);
    }
    return NAN;
}

/* A board that answers every HELLO asked and reports no cycle once the
 * host swims it (its link timed out, or it hangs with its UART alive): a
 * HELLO answer is no progress, so the missing cycles are link_lost within
 * the longest cycle and the margin, however long it goes on answering. */
static void a_hello_answer_is_not_progress(void **state)
{
    (void)state;
    rig r;
    rig_init(&r, 0);
    says_hello(&r, 0.6, SWIM_LINK_VERSION, 0, SWIM_LINK_HELLO_LEN);
    swim_board_session_take_control(&r.s, 1.0);
    swim_board_session_send_gait(&r.s, 1.0, 5, 5, 1); /* 1.26 s a cycle */
    says_cycle(&r, 2.26, 1, 0, 1);
    double t = watch_until(&r, 2.3, 20, 1);
    assert_true(r.board.sent[SWIM_LINK_HELLO] >= 3); /* it was asked, and answered */
    assert_int_equal(r.out.reason, SWIM_STOP_LINK_LOST);
    /* the last cycle at 2.26, its gait's 1.26 s and the 1 s margin */
    assert_near(t, 2.26 + 1.2566 + 1.0, 0.1 + 1e-9);
    assert_non_null(strstr(r.out.failure, "no cycle reported by the board for"));
    swim_board_session_free(&r.s);
}

/* Damaged frames may have been CYCLEs: they hold the watch off (a noisy
 * link is not a dead board); a silence of them does not. */
static void damaged_frames_may_be_cycles(void **state)
{
    (void)state;
    rig r;
    rig_init(&r, 1); /* reference mode: the table's slowest cycle, 2 s */
    says_hello(&r, 0.6, SWIM_LINK_VERSION, 0, SWIM_LINK_HELLO_LEN);
    swim_board_session_take_control(&r.s, 1.0);
    uint8_t junk[8] = {SWIM_LINK_START, SWIM_LINK_CYCLE, 9, 0, 0x12, 0x34};
    for (double t = 1.5; t < 8; t += 1.0) /* a frame a second, every one damaged */
        for (int i = 0; i < 6; i++)
            swim_board_session_receive(&r.s, t, junk[i]);
    assert_true(isnan(watch_until(&r, 1.0, 8.0, 1)));
    assert_near(watch_until(&r, 8.0, 20, 1), 7.5 + 2.0 + 1.0, 0.1 + 1e-9);
    swim_board_session_free(&r.s);
}

/* An idle board's STATUS while it swims: stopped by its link timeout (or a
 * STOP nobody sent) is link_lost at once; one it sent before it heard the
 * host take control, or that says it has not been told anything, is not. */
static void an_idle_board_has_stopped(void **state)
{
    (void)state;
    rig r;
    rig_init(&r, 0);
    says_hello(&r, 0.6, SWIM_LINK_VERSION, 0, SWIM_LINK_HELLO_LEN);
    swim_board_session_take_control(&r.s, 1.0);
    swim_board_session_send_gait(&r.s, 1.0, 5, 5, 1);
    says_status(&r, 1.01, SWIM_LINK_IDLE_STOP); /* a previous session's, on its way */
    assert_true(isnan(watch_until(&r, 1.0, 1.4, 0)));
    says_status(&r, 1.45, SWIM_LINK_IDLE_BOOT);
    assert_true(isnan(watch_until(&r, 1.5, 1.9, 0)));
    says_cycle(&r, 2.26, 1, 0, 1);
    assert_true(isnan(watch_until(&r, 2.3, 3.25, 0)));
    says_status(&r, 3.3, SWIM_LINK_IDLE_TIMEOUT);
    assert_near(watch_until(&r, 3.3, 5, 0), 3.3, 1e-9);
    assert_int_equal(r.out.reason, SWIM_STOP_LINK_LOST);
    assert_non_null(strstr(r.out.failure, "stopped by itself (its link timeout"));
    swim_board_session_free(&r.s);
}

/* A board connected, then left waiting while a fleet's other robots
 * connect (10 s with no byte from it): its silence counts from when the
 * host takes control, so it swims; silent after that, it is link_lost
 * link_silence later. */
static void a_board_left_waiting_is_not_lost(void **state)
{
    (void)state;
    rig r;
    rig_init(&r, 0);
    says_hello(&r, 0.1, SWIM_LINK_VERSION, 0, SWIM_LINK_HELLO_LEN);
    swim_board_session_take_control(&r.s, 10.0);
    swim_board_session_send_gait(&r.s, 10.0, 5, 5, 1);
    assert_true(isnan(watch_until(&r, 10.0, 11.2, 0)));
    says_cycle(&r, 11.26, 1, 0, 1);
    double t = watch_until(&r, 11.3, 30, 0);
    assert_int_equal(r.out.reason, SWIM_STOP_LINK_LOST);
    assert_true(t > 11.3 && t < 11.26 + r.s.link.set.link_silence + 2.3);
    swim_board_session_free(&r.s);
}

/* Only the host in control holds the board's link timeout off: a KEEP
 * when nothing else went for keep_every, none while REFs flow, none before
 * control is taken or once STOP has begun. */
static void the_host_in_control_keeps_the_link(void **state)
{
    (void)state;
    rig r;
    rig_init(&r, 0);
    says_hello(&r, 0.1, SWIM_LINK_VERSION, 0, SWIM_LINK_HELLO_LEN);
    for (double t = 0; t < 3; t += 0.05)
        swim_board_session_stream(&r.s, t, NULL, NAN, NAN);
    assert_int_equal(r.board.sent[SWIM_LINK_KEEP], 0);
    swim_board_session_take_control(&r.s, 3.0);
    swim_board_session_send_gait(&r.s, 3.0, 5, 5, 1);
    for (double t = 3.0; t < 5.01; t += 0.05)
        swim_board_session_stream(&r.s, t, NULL, NAN, NAN);
    assert_int_equal(r.board.sent[SWIM_LINK_KEEP], 4); /* at 3.5, 4.0, 4.5, 5.0 */
    assert_near(swim_board_session_due(&r.s), 5.5, 1e-9);
    swim_board_session_stop_begin(&r.s, 5.1);
    for (double t = 5.1; t < 8; t += 0.05)
        swim_board_session_stream(&r.s, t, NULL, NAN, NAN);
    assert_int_equal(r.board.sent[SWIM_LINK_KEEP], 4);
    /* reference mode: the REFs at 10 Hz are the keepalive */
    rig_init(&r, 1);
    says_hello(&r, 0.1, SWIM_LINK_VERSION, 0, SWIM_LINK_HELLO_LEN);
    swim_board_session_take_control(&r.s, 1.0);
    for (double t = 1.0; t < 3.0; t += 0.02)
        swim_board_session_stream(&r.s, t, NULL, NAN, NAN);
    assert_int_equal(r.board.sent[SWIM_LINK_KEEP], 0);
    assert_true(r.board.sent[SWIM_LINK_REF] >= 19 && r.board.sent[SWIM_LINK_REF] <= 21);
    swim_board_session_free(&r.s);
}

/* STOP until acknowledged: a repeat every stop_every, each with a seq of
 * its own (the board drops a repeated seq), none after the ACK; with no
 * ACK, repeats for stop_wait and a warning. */
static void stop_is_repeated_until_acknowledged(void **state)
{
    (void)state;
    rig r;
    rig_init(&r, 0);
    says_hello(&r, 0.1, SWIM_LINK_VERSION, 0, SWIM_LINK_HELLO_LEN);
    swim_board_session_take_control(&r.s, 1.0);
    swim_board_session_stop_begin(&r.s, 2.0);
    for (double t = 2.0; t < 2.19; t += 0.01)
        swim_board_session_stop_tick(&r.s, t);
    assert_int_equal(r.board.sent[SWIM_LINK_STOP], 2); /* the first is lost, it seems */
    assert_int_not_equal(r.board.stop_seq[0], r.board.stop_seq[1]);
    uint8_t ack[2] = {SWIM_LINK_STOP, r.board.stop_seq[1]};
    says(&r, 2.19, SWIM_LINK_ACK, ack, 2);
    assert_true(swim_board_session_stop_over(&r.s, 2.2));
    for (double t = 2.2; t < 4; t += 0.01)
        swim_board_session_stop_tick(&r.s, t);
    assert_int_equal(r.board.sent[SWIM_LINK_STOP], 2);
    swim_board_session_stop_finish(&r.s);
    assert_int_equal(r.board.warnings, 0);
    /* a board that never answers */
    rig_init(&r, 0);
    says_hello(&r, 0.1, SWIM_LINK_VERSION, 0, SWIM_LINK_HELLO_LEN);
    swim_board_session_stop_begin(&r.s, 2.0);
    double t = 2.0;
    for (; !swim_board_session_stop_over(&r.s, t); t += 0.01)
        swim_board_session_stop_tick(&r.s, t);
    assert_near(t, 3.0, 0.011);
    assert_int_equal(r.board.sent[SWIM_LINK_STOP], 10);
    swim_board_session_stop_finish(&r.s);
    assert_non_null(strstr(r.board.warning, "did not acknowledge STOP in 1 s"));
    swim_board_session_free(&r.s);
}

/* A board that restarts while it swims is idle: told its course again at
 * once (the gait of the next boundary), and its restart said. */
static void a_restarted_board_is_told_its_course_again(void **state)
{
    (void)state;
    rig r;
    rig_init(&r, 0);
    says_hello(&r, 0.1, SWIM_LINK_VERSION, 0, SWIM_LINK_HELLO_LEN);
    swim_board_session_take_control(&r.s, 1.0);
    swim_board_session_send_gait(&r.s, 1.0, 5, 4, 0);
    int gaits = r.board.sent[SWIM_LINK_GAIT];
    says_hello(&r, 3.0, SWIM_LINK_VERSION, 0, SWIM_LINK_HELLO_LEN); /* a boot */
    assert_int_equal(r.board.restarts, 1);
    assert_int_equal(r.board.sent[SWIM_LINK_GAIT], gaits + 1);
    assert_int_equal(r.out.st, SWIM_OK);
    assert_non_null(strstr(r.board.warning, "restarted at t = 3.00 s"));
    /* a HELLO answered is no restart */
    says_hello(&r, 3.5, SWIM_LINK_VERSION, SWIM_LINK_HELLO_ANSWER, SWIM_LINK_HELLO_LEN);
    assert_int_equal(r.board.restarts, 1);
    swim_board_session_free(&r.s);
}

/* A program of another link version, or whose HELLO is of another
 * length, is refused (a refusal, not a fault: exit 2), named. */
static void another_version_is_refused(void **state)
{
    (void)state;
    rig r;
    rig_init(&r, 0);
    says_hello(&r, 0.6, 2, 0, SWIM_LINK_HELLO_LEN);
    assert_int_equal(r.out.refused, 1);
    assert_non_null(strstr(r.out.failure, "the board speaks link v2, the host v4"));
    rig_init(&r, 0);
    says_hello(&r, 0.6, SWIM_LINK_VERSION, 0, SWIM_LINK_HELLO_LEN - 1);
    assert_int_equal(r.out.refused, 1);
    assert_non_null(strstr(r.out.failure, "HELLO has 24 bytes where link v4's has 25"));
    rig_init(&r, 0);
    says_hello(&r, 0.6, SWIM_LINK_VERSION, 0, SWIM_LINK_HELLO_LEN);
    assert_int_equal(r.out.st, SWIM_OK);
    swim_board_session_free(&r.s);
}

/* What the board could not hear (asks sent while it was in its bootloader)
 * is not lost on the link; its late count is added up past 256. */
static void the_board_counts_what_it_could_hear(void **state)
{
    (void)state;
    rig r;
    rig_init(&r, 0);
    watch_until(&r, 0, 0.65, 0); /* asks before the boot */
    int asks = r.board.sent[SWIM_LINK_HELLO];
    assert_true(asks >= 1);
    says_hello(&r, 0.7, SWIM_LINK_VERSION, 0, SWIM_LINK_HELLO_LEN);
    swim_board_session_take_control(&r.s, 1.0);
    swim_board_session_send_gait(&r.s, 1.0, 5, 5, 1);
    says_cycle(&r, 2.2, 1, 250, 1); /* it heard the one GAIT */
    double to_host, to_board;
    swim_host_link_loss(&r.s.link, &to_host, &to_board);
    assert_near(to_board, 0, 1e-12);
    says_cycle(&r, 3.4, 2, 4, 1); /* 10 more late: 260, its count wrapped */
    assert_int_equal(swim_host_link_board_late(&r.s.link), 260);
    swim_board_session_free(&r.s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(a_hello_answer_is_not_progress),
        cmocka_unit_test(damaged_frames_may_be_cycles),
        cmocka_unit_test(an_idle_board_has_stopped),
        cmocka_unit_test(the_host_in_control_keeps_the_link),
        cmocka_unit_test(a_board_left_waiting_is_not_lost),
        cmocka_unit_test(stop_is_repeated_until_acknowledged),
        cmocka_unit_test(a_restarted_board_is_told_its_course_again),
        cmocka_unit_test(another_version_is_refused),
        cmocka_unit_test(the_board_counts_what_it_could_hear),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
