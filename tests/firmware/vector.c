/* One test vector through the fixed-point runtime, printed line by line:
 * table lookups over a spread of inputs, 3000 ticks of the whole loop on a
 * synthetic heading, and 400 host-link frames through a line that flips
 * bits and drops bytes (the frames decoded and the decoder's counts). Built for the host and for the ATmega328P
 * (run in simavr); the two outputs must be the same bit for bit. On the
 * AVR it also prints the cycle count of one lookup (Timer1 at clock / 1),
 * which the comparison leaves out. */
#include <stdint.h>

#include "swim_fw.h"
#include "swim_link.h"
#include "swim_table.h"

#ifdef __AVR__
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>
static void put(char c)
{
    while (!(UCSR0A & (1 << UDRE0)))
        ;
    UDR0 = (uint8_t)c;
}
#else
#include <stdio.h>
static void put(char c)
{
    putchar(c);
}
#endif

static void text(const char *s)
{
    while (*s)
        put(*s++);
}

static void number(int32_t v)
{
    char buf[12];
    int n = 0;
    uint32_t u = v < 0 ? (uint32_t)(-(v + 1)) + 1u : (uint32_t)v;
    if (v < 0)
        put('-');
    do {
        buf[n++] = (char)('0' + u % 10);
        u /= 10;
    } while (u);
    while (n)
        put(buf[--n]);
}

static uint32_t lcg = 12345;
static uint16_t next16(void)
{
    lcg = lcg * 1103515245u + 12345u;
    return (uint16_t)(lcg >> 16);
}

static const swim_fw_table_q15 table = SWIM_TABLE_INIT;

/* The link: frames of every type, 1 byte in 16 damaged (flipped, or
 * dropped), decoded as they come; the sender restarting now and then. */
static void link_vector(void)
{
    swim_link_decoder dec;
    swim_link_decoder_init(&dec);
    for (int32_t k = 0; k < 400; k++) {
        uint8_t type = (uint8_t)(1 + k % (SWIM_LINK_TYPES - 1));
        swim_link_frame f = {type, (uint8_t)(k % 50), (uint8_t)(type == SWIM_LINK_STOP ? 0 : 2 + k % 23),
                             {0}};
        if (k % 50 == 0)
            swim_link_forget(&dec); /* its seq begins again */
        for (uint8_t i = 0; i < f.len; i++)
            f.payload[i] = (uint8_t)next16();
        uint8_t buf[SWIM_LINK_MAX_FRAME];
        uint8_t n = swim_link_encode(&f, buf);
        for (uint8_t i = 0; i < n; i++) {
            uint16_t r = next16();
            if (r % 16 == 0)
                continue; /* lost */
            swim_link_push(&dec, r % 16 == 1 ? (uint8_t)(buf[i] ^ (1u << (r >> 13))) : buf[i]);
            swim_link_frame g;
            while (swim_link_pop(&dec, &g)) {
                text("K ");
                number(g.type);
                put(' ');
                number(g.seq);
                put(' ');
                number(g.len);
                put(' ');
                number(g.len ? g.payload[0] : -1);
                put('\n');
            }
        }
    }
    text("link ");
    number(dec.accepted);
    put(' ');
    number(dec.rejected);
    put(' ');
    number(dec.repeats);
    put(' ');
    number(dec.overruns);
    put('\n');
}

static void frame_bytes(const swim_link_frame *f)
{
    uint8_t buf[SWIM_LINK_MAX_FRAME];
    uint8_t n = swim_link_encode(f, buf);
    text("B");
    for (uint8_t i = 0; i < n; i++) {
        put(' ');
        number(buf[i]);
    }
    put('\n');
}

/* The payloads: packed, encoded, and unpacked back. */
static void payload_vector(void)
{
    swim_link_hello h = {SWIM_LINK_VERSION, SWIM_LINK_RESET_WATCHDOG, 50, SWIM_LINK_HELLO_ANSWER,
                         1500, 2000, 950, 2050, 2000, {1, 2, 3, 4, 250, 251, 252, 253}, 7, -5461}, h2;
    swim_link_frame f = {SWIM_LINK_HELLO, 9, 0, {0}};
    f.len = swim_link_pack_hello(&h, f.payload);
    frame_bytes(&f);
    swim_link_unpack_hello(&f, &h2);
    text("H ");
    number(h2.reset_cause);
    put(' ');
    number(h2.max_us);
    put(' ');
    number(h2.identity[7]);
    number(h2.grace_ticks);
    put(' ');
    number(h2.amplitude);
    put('\n');
    swim_link_cycle c = {65535, -32768, -200, 32767, 29491, 4096, 1, 2, 3, 4, 5, SWIM_LINK_MODE_GAIT,
                         9, 250, -29491, 4097}, c2;
    f.type = SWIM_LINK_CYCLE;
    f.len = swim_link_pack_cycle(&c, f.payload);
    frame_bytes(&f);
    swim_link_unpack_cycle(&f, &c2);
    text("C ");
    number(c2.cycle);
    put(' ');
    number(c2.mean);
    put(' ');
    number(c2.high);
    put(' ');
    number(c2.overruns);
    put(' ');
    number(c2.mode);
    put(' ');
    number(c2.begun1);
    put(' ');
    number(c2.switched);
    number(c2.missed);
    put('\n');
}

/* The runtime through its modes: idle, the table on a reference, the
 * host's gaits (one late), a stop, and a reference again. */
static void mode_vector(void)
{
    swim_fw fw;
    swim_fw_init(&fw, &table, SWIM_TABLE_AMPLITUDE_Q15, 0, 0);
    int16_t heading = 3000;
    for (int32_t k = 0; k < 900; k++) {
        if (k == 10)
            swim_fw_set_reference(&fw, -4000);
        if (k == 200 || k == 260 || k == 420)
            swim_fw_set_gait(&fw, (int16_t)(20000 + k), (int16_t)(15000 - k));
        if (k == 480 || k == 520 || k == 545) /* for the cycle running: in its grace or not */
            swim_fw_set_gait_now(&fw, (int16_t)(18000 + k), (int16_t)(9000 + k));
        if (k == 600)
            swim_fw_stop(&fw);
        if (k == 601)
            swim_fw_set_gait_now(&fw, 16000, 16000); /* idle: at once */
        if (k == 640)
            swim_fw_stop(&fw);
        if (k == 650)
            swim_fw_set_reference(&fw, 12000);
        heading = (int16_t)(heading + (int16_t)(next16() % 200) - 100);
        uint16_t before = fw.cycles;
        int16_t phi = swim_fw_tick(&fw, heading);
        if (k % 11 == 0 || fw.cycles != before) {
            text("M ");
            number(k);
            put(' ');
            number(swim_fw_mode(&fw));
            put(' ');
            number(phi);
            put(' ');
            number(fw.cycles);
            put(' ');
            number(fw.last_low);
            put(' ');
            number(fw.last_high);
            put(' ');
            number(fw.omega1);
            put(' ');
            number(fw.late);
            put('\n');
        }
    }
}

int main(void)
{
#ifdef __AVR__
    UCSR0B = (uint8_t)(1 << TXEN0);
    TCCR1A = 0;
    TCCR1B = 1; /* Timer1 at the CPU clock: counts cycles */
#endif
    int16_t w1, w2;
    for (int k = 0; k < 200; k++) {
        int16_t e = (int16_t)next16();
        int16_t a = (int16_t)((int32_t)(int16_t)next16() * 7 / 8);
        swim_fw_lookup_q15(&table, e, a, &w1, &w2);
        text("L ");
        number(e);
        put(' ');
        number(a);
        put(' ');
        number(w1);
        put(' ');
        number(w2);
        put('\n');
    }
    swim_fw fw;
    swim_fw_init(&fw, &table, SWIM_TABLE_AMPLITUDE_Q15, 1000, 1);
    int16_t heading = -2000;
    for (int32_t k = 0; k < 3000; k++) {
        /* a heading that drifts and wobbles, through +-pi */
        heading = (int16_t)(heading + 23 + (int16_t)(next16() % 64) - 32);
        uint8_t lobe = fw.gen.lobe;
        int16_t phi = swim_fw_tick(&fw, heading);
        if (k % 7 == 0 || fw.gen.lobe != lobe) {
            text("T ");
            number(k);
            put(' ');
            number(phi);
            put(' ');
            number(fw.last_mean);
            put(' ');
            number(fw.last_error);
            put(' ');
            number(fw.omega1);
            put(' ');
            number(fw.omega2);
            put('\n');
        }
    }
    link_vector();
    payload_vector();
    mode_vector();
#ifdef __AVR__
    uint16_t t0 = TCNT1;
    swim_fw_lookup_q15(&table, 12345, -3000, &w1, &w2);
    uint16_t t1 = TCNT1;
    text("cycles ");
    number((int32_t)(uint16_t)(t1 - t0));
    put('\n');
#endif
    text("done\n");
#ifdef __AVR__
    cli();
    sleep_cpu();
#endif
    return 0;
}
