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
 * dropped), decoded as they come. */
static void link_vector(void)
{
    swim_link_decoder dec;
    swim_link_decoder_init(&dec);
    for (int32_t k = 0; k < 400; k++) {
        swim_link_frame f = {(uint8_t)(1 + k % 3), (uint8_t)k, (uint8_t)(k % 3 == 1 ? 0 : 2 + k % 9),
                             {0}};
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
    put('\n');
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
    swim_fw_init(&fw, &table, SWIM_TABLE_AMPLITUDE_Q15, 1000);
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
