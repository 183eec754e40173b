/* The host link's frames: a round trip, and every kind of damage a serial
 * line does (a flipped bit, a lost byte, a frame cut short, noise between
 * frames, a repeat) costs only the frame it hits. */
#include "support.h"

#include <string.h>

#include "swim_link.h"
#include "swim_rng.h"

static swim_link_frame make(uint8_t type, uint8_t seq, int16_t a, int16_t b)
{
    swim_link_frame f = {type, seq, 4, {0}};
    swim_link_put16(f.payload, (uint16_t)a);
    swim_link_put16(f.payload + 2, (uint16_t)b);
    return f;
}

/* Pushes n bytes and pops every frame they complete into got. */
static int feed(swim_link_decoder *d, const uint8_t *bytes, int n, swim_link_frame *got, int max)
{
    int k = 0;
    for (int i = 0; i < n; i++) {
        swim_link_push(d, bytes[i]);
        while (k < max && swim_link_pop(d, &got[k]))
            k++;
    }
    return k;
}

static void frames_round_trip(void **state)
{
    (void)state;
    /* CRC-16/CCITT-FALSE's check value */
    assert_int_equal(swim_link_crc((const uint8_t *)"123456789", 9), 0x29B1);
    swim_link_frame f = make(SWIM_LINK_CYCLE, 7, -12345, 32767), g;
    uint8_t buf[SWIM_LINK_MAX_FRAME];
    uint8_t n = swim_link_encode(&f, buf);
    assert_int_equal(n, 10);
    assert_int_equal(buf[0], SWIM_LINK_START);
    swim_link_decoder d;
    swim_link_decoder_init(&d);
    assert_int_equal(feed(&d, buf, n - 1, &g, 1), 0); /* not before its last byte */
    assert_int_equal(feed(&d, buf + n - 1, 1, &g, 1), 1);
    assert_int_equal(g.type, f.type);
    assert_int_equal(g.seq, 7);
    assert_int_equal((int16_t)swim_link_get16(g.payload), -12345);
    assert_int_equal((int16_t)swim_link_get16(g.payload + 2), 32767);
    assert_int_equal(d.accepted, 1);
}

/* The example frames of firmware/README.md, byte for byte. */
static void the_documented_frames_are_these_bytes(void **state)
{
    (void)state;
    uint8_t b[SWIM_LINK_MAX_FRAME];
    swim_link_frame ref = {SWIM_LINK_REF, 7, 2, {0}};
    swim_link_put16(ref.payload, 5461); /* 30 deg */
    const uint8_t ref_bytes[] = {0xA5, 0x01, 0x07, 0x02, 0x55, 0x15, 0x37, 0xCE};
    assert_int_equal(swim_link_encode(&ref, b), sizeof ref_bytes);
    assert_memory_equal(b, ref_bytes, sizeof ref_bytes);
    swim_link_frame stop = {SWIM_LINK_STOP, 8, 0, {0}};
    const uint8_t stop_bytes[] = {0xA5, 0x02, 0x08, 0x00, 0x2B, 0x55};
    assert_int_equal(swim_link_encode(&stop, b), sizeof stop_bytes);
    assert_memory_equal(b, stop_bytes, sizeof stop_bytes);
    swim_link_frame gait = {SWIM_LINK_GAIT, 9, 4, {0}};
    swim_link_put16(gait.payload, 28672);      /* 7 rad/s */
    swim_link_put16(gait.payload + 2, 26624);  /* 6.5 rad/s */
    const uint8_t gait_bytes[] = {0xA5, 0x05, 0x09, 0x04, 0x00, 0x70, 0x00, 0x68, 0x7C, 0x2B};
    assert_int_equal(swim_link_encode(&gait, b), sizeof gait_bytes);
    assert_memory_equal(b, gait_bytes, sizeof gait_bytes);
    swim_link_frame now = {SWIM_LINK_GAIT, 9, 5, {0x00, 0x70, 0x00, 0x68, SWIM_LINK_GAIT_NOW}};
    const uint8_t now_bytes[] = {0xA5, 0x05, 0x09, 0x05, 0x00, 0x70, 0x00, 0x68, 0x01, 0xC1, 0x9A};
    assert_int_equal(swim_link_encode(&now, b), sizeof now_bytes);
    assert_memory_equal(b, now_bytes, sizeof now_bytes);
    swim_link_frame ask = {SWIM_LINK_HELLO, 10, 0, {0}};
    const uint8_t ask_bytes[] = {0xA5, 0x04, 0x0A, 0x00, 0xFF, 0x97};
    assert_int_equal(swim_link_encode(&ask, b), sizeof ask_bytes);
    assert_memory_equal(b, ask_bytes, sizeof ask_bytes);
    swim_link_hello h = {4, SWIM_LINK_RESET_POWER, 50, 0, 1500, 2000, 950, 2050, 2000,
                         {0x5e, 0xc2, 0xb1, 0xf2, 0x3c, 0x19, 0x3c, 0xa7}, 5, 5461};
    swim_link_frame hello = {SWIM_LINK_HELLO, 0, 0, {0}};
    hello.len = swim_link_pack_hello(&h, hello.payload);
    const uint8_t hello_bytes[] = {0xA5, 0x04, 0x00, 0x19, 0x04, 0x01, 0x32, 0x00, 0xDC, 0x05,
                                   0xD0, 0x07, 0xB6, 0x03, 0x02, 0x08, 0xD0, 0x07, 0x5E, 0xC2,
                                   0xB1, 0xF2, 0x3C, 0x19, 0x3C, 0xA7, 0x05, 0x55, 0x15, 0x4C,
                                   0x7E};
    assert_int_equal(swim_link_encode(&hello, b), sizeof hello_bytes);
    assert_memory_equal(b, hello_bytes, sizeof hello_bytes);
    swim_link_cycle c = {12, -910, -4551, 2730, 28672, 26624, 120, 3, 0, 0, 0,
                         SWIM_LINK_MODE_REFERENCE, 3, 1, 28672, 28672};
    swim_link_frame cyc = {SWIM_LINK_CYCLE, 42, 0, {0}};
    cyc.len = swim_link_pack_cycle(&c, cyc.payload);
    const uint8_t cyc_bytes[] = {0xA5, 0x03, 0x2A, 0x1C, 0x0C, 0x00, 0x72, 0xFC, 0x39, 0xEE,
                                 0xAA, 0x0A, 0x00, 0x70, 0x00, 0x68, 0x78, 0x00, 0x03, 0x00,
                                 0x00, 0x00, 0x00, 0x00, 0x00, 0x01, 0x03, 0x01, 0x00, 0x70,
                                 0x00, 0x70, 0xCB, 0x2C};
    assert_int_equal(swim_link_encode(&cyc, b), sizeof cyc_bytes);
    assert_memory_equal(b, cyc_bytes, sizeof cyc_bytes);
    swim_link_frame ack = {SWIM_LINK_ACK, 43, 2, {SWIM_LINK_STOP, 8}};
    const uint8_t ack_bytes[] = {0xA5, 0x06, 0x2B, 0x02, 0x02, 0x08, 0x7C, 0xD2};
    assert_int_equal(swim_link_encode(&ack, b), sizeof ack_bytes);
    assert_memory_equal(b, ack_bytes, sizeof ack_bytes);
    swim_link_status st = {SWIM_LINK_MODE_IDLE, SWIM_LINK_IDLE_TIMEOUT, 12};
    swim_link_frame status = {SWIM_LINK_STATUS, 44, 0, {0}};
    status.len = swim_link_pack_status(&st, status.payload);
    const uint8_t status_bytes[] = {0xA5, 0x07, 0x2C, 0x04, 0x00, 0x02, 0x0C, 0x00, 0x74, 0x6A};
    assert_int_equal(swim_link_encode(&status, b), sizeof status_bytes);
    assert_memory_equal(b, status_bytes, sizeof status_bytes);
    swim_link_frame keep = {SWIM_LINK_KEEP, 11, 0, {0}};
    const uint8_t keep_bytes[] = {0xA5, 0x08, 0x0B, 0x00, 0xB9, 0xC7};
    assert_int_equal(swim_link_encode(&keep, b), sizeof keep_bytes);
    assert_memory_equal(b, keep_bytes, sizeof keep_bytes);
}

/* The payloads come back as they were packed; one too short is refused. */
static void payloads_round_trip(void **state)
{
    (void)state;
    swim_link_hello h = {2, SWIM_LINK_RESET_BROWNOUT | SWIM_LINK_RESET_EXTERNAL, 100,
                         SWIM_LINK_HELLO_AUTOSTART, 1520, 1980, 1000, 2040, 1500,
                         {1, 2, 3, 4, 5, 6, 7, 255}, 10, -1234}, h2;
    swim_link_frame f = {SWIM_LINK_HELLO, 1, 0, {0}};
    f.len = swim_link_pack_hello(&h, f.payload);
    assert_int_equal(f.len, SWIM_LINK_HELLO_LEN);
    assert_true(f.len <= SWIM_LINK_MAX_PAYLOAD);
    assert_int_equal(swim_link_unpack_hello(&f, &h2), 1);
    /* field by field (the struct has padding) */
    assert_int_equal(h2.version, h.version);
    assert_int_equal(h2.reset_cause, h.reset_cause);
    assert_int_equal(h2.tick_hz, h.tick_hz);
    assert_int_equal(h2.flags, h.flags);
    assert_int_equal(h2.centre_us, h.centre_us);
    assert_int_equal(h2.us_per_pi, h.us_per_pi);
    assert_int_equal(h2.min_us, h.min_us);
    assert_int_equal(h2.max_us, h.max_us);
    assert_int_equal(h2.link_timeout_ms, h.link_timeout_ms);
    assert_memory_equal(h2.identity, h.identity, 8);
    assert_int_equal(h2.grace_ticks, h.grace_ticks);
    assert_int_equal(h2.amplitude, h.amplitude);
    f.len--;
    assert_int_equal(swim_link_unpack_hello(&f, &h2), 0);
    swim_link_cycle c = {65535, -32768, -1, 32767, 1, -2, 65535, 4, 5, 6, 255,
                         SWIM_LINK_MODE_GAIT, 254, 7, -3, 32767}, c2;
    f.type = SWIM_LINK_CYCLE;
    f.len = swim_link_pack_cycle(&c, f.payload);
    assert_int_equal(f.len, SWIM_LINK_CYCLE_MAX_LEN); /* it began with another gait */
    assert_int_equal(swim_link_unpack_cycle(&f, &c2), 1);
    assert_memory_equal(&c, &c2, sizeof c);
    c.begun1 = c.omega1; /* one that began with its own: the short form, the gait given back */
    c.begun2 = c.omega2;
    f.len = swim_link_pack_cycle(&c, f.payload);
    assert_int_equal(f.len, SWIM_LINK_CYCLE_LEN);
    memset(&c2, 0, sizeof c2);
    assert_int_equal(swim_link_unpack_cycle(&f, &c2), 1);
    assert_memory_equal(&c, &c2, sizeof c);
    f.type = SWIM_LINK_HELLO; /* not a CYCLE */
    assert_int_equal(swim_link_unpack_cycle(&f, &c2), 0);
    swim_link_status s = {SWIM_LINK_MODE_IDLE, SWIM_LINK_IDLE_STOP, 65534}, s2;
    f.type = SWIM_LINK_STATUS;
    f.len = swim_link_pack_status(&s, f.payload);
    assert_int_equal(f.len, SWIM_LINK_STATUS_LEN);
    assert_int_equal(swim_link_unpack_status(&f, &s2), 1);
    assert_int_equal(s2.mode, s.mode);
    assert_int_equal(s2.why, s.why);
    assert_int_equal(s2.cycles, s.cycles);
    f.len--;
    assert_int_equal(swim_link_unpack_status(&f, &s2), 0);
}

/* A board that restarts sends HELLO with seq 0 and begins again: the HELLO
 * is never a repeat, and once the host forgets, its frames are new. */
static void a_restarted_sender_is_heard(void **state)
{
    (void)state;
    swim_link_decoder d;
    swim_link_decoder_init(&d);
    uint8_t b[SWIM_LINK_MAX_FRAME];
    swim_link_frame got[4];
    swim_link_frame hello = {SWIM_LINK_HELLO, 0, 0, {0}};
    swim_link_frame cyc = make(SWIM_LINK_CYCLE, 1, 5, 6);
    uint8_t nh = swim_link_encode(&hello, b);
    assert_int_equal(feed(&d, b, nh, got, 4), 1);
    uint8_t cb[SWIM_LINK_MAX_FRAME];
    uint8_t nc = swim_link_encode(&cyc, cb);
    assert_int_equal(feed(&d, cb, nc, got, 4), 1);
    assert_int_equal(feed(&d, cb, nc, got, 4), 0); /* the same seq: a repeat */
    for (int boot = 1; boot < 3; boot++) { /* it restarts: HELLO, seq 0 again */
        assert_int_equal(feed(&d, b, nh, got, 4), 1);
        assert_int_equal(got[0].type, SWIM_LINK_HELLO);
        assert_int_equal(feed(&d, cb, nc, got, 4), 0); /* still a repeat to the filter */
        swim_link_forget(&d);
        assert_int_equal(feed(&d, cb, nc, got, 4), 1); /* heard, once forgotten */
    }
    assert_int_equal(d.accepted, 6);
}

static void damage_costs_only_the_frame_it_hits(void **state)
{
    (void)state;
    uint8_t stream[200];
    int n = 0;
    swim_link_frame sent[6];
    for (int i = 0; i < 6; i++) {
        sent[i] = make(SWIM_LINK_REF, (uint8_t)i, (int16_t)(1000 * i), (int16_t)-i);
        n += swim_link_encode(&sent[i], stream + n);
    }
    /* frame 1: a bit flipped; frame 3: cut short after 5 bytes; noise
     * (with a start byte in it) before frame 5; frame 4 sent twice */
    uint8_t wire[300];
    int w = 0, at = 0;
    for (int i = 0; i < 6; i++) {
        int len = 6 + sent[i].len;
        if (i == 5) {
            const uint8_t noise[] = {0x00, SWIM_LINK_START, 0x02, 0x09, 0xFF};
            memcpy(wire + w, noise, sizeof noise);
            w += (int)sizeof noise;
        }
        memcpy(wire + w, stream + at, (size_t)(i == 3 ? 5 : len));
        if (i == 1)
            wire[w + 5] ^= 0x10;
        w += i == 3 ? 5 : len;
        if (i == 4) {
            memcpy(wire + w, stream + at, (size_t)len);
            w += len;
        }
        at += len;
    }
    swim_link_decoder d;
    swim_link_decoder_init(&d);
    swim_link_frame got[10];
    int k = feed(&d, wire, w, got, 10);
    assert_int_equal(k, 4); /* 0, 2, 4, 5 */
    const int want[] = {0, 2, 4, 5};
    for (int i = 0; i < 4; i++) {
        assert_int_equal(got[i].seq, want[i]);
        assert_memory_equal(got[i].payload, sent[want[i]].payload, 4);
    }
    assert_int_equal(d.repeats, 1);
    assert_true(d.rejected >= 2);
}

/* 1 % of the bytes corrupted over 5000 frames: most get through, and no
 * frame that gets through differs from one that was sent. */
static void a_noisy_line_never_delivers_a_wrong_frame(void **state)
{
    (void)state;
    swim_rng rng;
    swim_rng_seed(&rng, 8);
    swim_link_decoder d;
    swim_link_decoder_init(&d);
    int delivered = 0;
    for (int i = 0; i < 5000; i++) {
        swim_link_frame f = make(SWIM_LINK_CYCLE, (uint8_t)i, (int16_t)i,
                                 (int16_t)(uint16_t)(i * 31 ^ 0x5a5a));
        uint8_t buf[SWIM_LINK_MAX_FRAME];
        uint8_t n = swim_link_encode(&f, buf);
        for (uint8_t j = 0; j < n; j++)
            if (swim_rng_uniform(&rng) < 0.01)
                buf[j] ^= (uint8_t)(1u << (swim_rng_next(&rng) % 8));
        swim_link_frame got[4];
        int k = feed(&d, buf, n, got, 4);
        for (int j = 0; j < k; j++) {
            /* exactly the frame it claims to be */
            int src = swim_link_get16(got[j].payload);
            assert_true(src <= i);
            assert_int_equal(swim_link_get16(got[j].payload + 2), (uint16_t)(src * 31 ^ 0x5a5a));
            assert_int_equal(got[j].seq, (uint8_t)src);
            delivered++;
        }
    }
    assert_true(delivered > 4400 && delivered <= 5000);
    assert_int_equal(d.accepted, delivered);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(frames_round_trip),
        cmocka_unit_test(the_documented_frames_are_these_bytes),
        cmocka_unit_test(payloads_round_trip),
        cmocka_unit_test(a_restarted_sender_is_heard),
        cmocka_unit_test(damage_costs_only_the_frame_it_hits),
        cmocka_unit_test(a_noisy_line_never_delivers_a_wrong_frame),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
