/* Programs that are not the controller, for the board-in-the-loop tests:
 * each must end the run in its own way, never hang it, and be named for
 * what it does wrong. All but SILENT and END say HELLO (with the table's
 * identity, so that the host lets them run) and pulse at 50 Hz.
 *
 *   CENTRE    centres the servo but reports cycles of a 4 rad/s gait:
 *             the host sees no cycle in its pulses (servo_mismatch)
 *   MUTE      pulses, centred, and never sends a byte (link_lost)
 *   SILENT    spins without starting Timer1: no pulse (failed)
 *   END       halts: sleeps with interrupts off (failed)
 *   STALE     swims a 4 rad/s gait and reports every cycle with the same
 *             seq: every report after the first is a repeat (link_lost)
 *   WIDE      pulses 500 us, outside its calibrated range (servo_out_of_range)
 *   LIAR      declares the servo's whole range, 500..2500 us, and pulses
 *             600 us: in it, but phi = -81 deg against the gait's 45
 *             (servo_out_of_range)
 *   HARDOVER  swims, then holds the servo hard over while it goes on
 *             reporting the gait (servo_mismatch)
 *   WATCHDOG  swims, then hangs without resetting the watchdog: the
 *             watchdog restarts it, it says so, and swims on (a warning)
 *   FLOOD     swims, with garbage between its frames (a warning)
 *   HELLOONLY pulses, centred, and answers every HELLO asked, but never
 *             reports a cycle (link_lost: an answer is no progress)
 *   OLDLINK   says it speaks link v4 in its ELF, but its HELLO is v2's
 *             (refused when it says so)
 *   SHORTHELLO a HELLO one byte short of its version's (refused)
 *   OLDELF    keeps swim_link_version 2 (an old build: refused before it
 *             runs) */
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/pgmspace.h>
#include <avr/sleep.h>
#include <avr/wdt.h>

#include "swim_fw.h"
#include "swim_link.h"
#include "swim_table.h"

#define UBRR_57600 34
#define OMEGA_Q15 16384 /* 4 rad/s */

const uint8_t swim_identity[8] PROGMEM = SWIM_TABLE_IDENTITY_BYTES;
#ifdef OLDELF
const uint8_t swim_link_version PROGMEM = 2;
#else
const uint8_t swim_link_version PROGMEM = SWIM_LINK_VERSION;
#endif
uint8_t reset_flags __attribute__((section(".noinit")));
void save_reset_flags(void) __attribute__((naked, used, section(".init3")));
void save_reset_flags(void)
{
    reset_flags = MCUSR;
    MCUSR = 0;
    wdt_disable();
}

#if !defined(END) && !defined(SILENT)
static volatile uint8_t tick;

ISR(TIMER1_OVF_vect)
{
    tick = 1;
}

static void start_timer(void)
{
    DDRB |= (uint8_t)(1 << PB1);
    ICR1 = 40000;
    OCR1A = 3000; /* 1500 us: centred */
    TCCR1A = (uint8_t)((1 << COM1A1) | (1 << WGM11));
    TCCR1B = (uint8_t)((1 << WGM13) | (1 << WGM12) | (1 << CS11));
    TIMSK1 = (uint8_t)(1 << TOIE1);
}

static void wait_tick(void)
{
    set_sleep_mode(SLEEP_MODE_IDLE);
    for (;;) {
        cli();
        if (tick)
            break;
        sleep_enable();
        sei();
        sleep_cpu();
        sleep_disable();
    }
    tick = 0;
    sei();
}

static int16_t read_heading(void)
{
    ADCSRA |= (uint8_t)(1 << ADSC);
    while (ADCSRA & (1 << ADSC))
        ;
    return (int16_t)(((int16_t)ADC - 512) * 64 + 32);
}

static void put(uint8_t b)
{
    while (!(UCSR0A & (1 << UDRE0)))
        ;
    UDR0 = b;
}

static uint8_t seq;

static void send(uint8_t type, const uint8_t *payload, uint8_t len)
{
    swim_link_frame f = {type, seq, len, {0}};
#ifndef STALE
    seq++;
#endif
    for (uint8_t i = 0; i < len; i++)
        f.payload[i] = payload[i];
    uint8_t b[SWIM_LINK_MAX_FRAME];
    uint8_t n = swim_link_encode(&f, b);
    for (uint8_t i = 0; i < n; i++)
        put(b[i]);
}

__attribute__((unused)) static void hello(uint8_t flags)
{
#ifdef LIAR
    swim_link_hello h = {pgm_read_byte(&swim_link_version), (uint8_t)(reset_flags & 0x0F), 50,
                         flags, 1500, 2000, 500, 2500, 2000, {0}, 5, 5461};
#else
    swim_link_hello h = {pgm_read_byte(&swim_link_version), (uint8_t)(reset_flags & 0x0F), 50,
                         flags, 1500, 2000, 950, 2050, 2000, {0}, 5, 5461};
#endif
#ifdef OLDLINK
    h.version = 2;
#endif
    for (uint8_t i = 0; i < 8; i++)
        h.identity[i] = pgm_read_byte(&swim_identity[i]);
    uint8_t p[SWIM_LINK_MAX_PAYLOAD];
    uint8_t n = swim_link_pack_hello(&h, p);
#ifdef SHORTHELLO
    n = SWIM_LINK_HELLO_LEN - 1;
#endif
    send(SWIM_LINK_HELLO, p, n);
}

/* The HELLOs the host asks for, answered (the rest ignored). */
__attribute__((unused)) static void answer_asks(swim_link_decoder *rx)
{
    while (UCSR0A & (1 << RXC0))
        swim_link_push(rx, UDR0);
    swim_link_frame f;
    while (swim_link_pop(rx, &f))
        if (f.type == SWIM_LINK_HELLO)
            hello(SWIM_LINK_HELLO_ANSWER);
}

__attribute__((unused)) static void report(uint16_t cycle, int16_t mean, int16_t low,
                                           int16_t high)
{
    swim_link_cycle c = {cycle, mean, low, high, OMEGA_Q15, OMEGA_Q15, 0, 0, 0, 0, 0,
                         SWIM_LINK_MODE_REFERENCE, 0, 0, OMEGA_Q15, OMEGA_Q15};
    uint8_t p[SWIM_LINK_MAX_PAYLOAD];
    send(SWIM_LINK_CYCLE, p, swim_link_pack_cycle(&c, p));
}
#endif

int main(void)
{
#if defined(END)
    cli();
    sleep_enable();
    sleep_cpu();
    for (;;)
        ;
#elif defined(SILENT)
    for (;;)
        ;
#else
    ADMUX = (uint8_t)(1 << REFS0);
    ADCSRA = (uint8_t)((1 << ADEN) | 7);
    UBRR0 = UBRR_57600;
    UCSR0A = (uint8_t)(1 << U2X0);
    UCSR0B = (uint8_t)((1 << RXEN0) | (1 << TXEN0));
    UCSR0C = (uint8_t)(3 << UCSZ00);
    start_timer();
    static swim_link_decoder rx;
    swim_link_decoder_init(&rx);
#ifdef WATCHDOG
    wdt_enable(WDTO_120MS);
#endif
    sei();
#ifndef MUTE
    hello(0);
#endif
    swim_fw_gen gen;
    swim_fw_gen_init(&gen, 8192, OMEGA_Q15, OMEGA_Q15); /* 45 deg at 4 rad/s */
    swim_fw_mean mean;
    swim_fw_mean_reset(&mean);
    __attribute__((unused)) uint16_t cycles = 0;
    uint32_t ticks = 0;
    for (;;) {
        wait_tick();
        ticks++;
#ifdef WATCHDOG
        if (ticks < 300 || (reset_flags & SWIM_LINK_RESET_WATCHDOG))
            wdt_reset(); /* then, once, it hangs: the watchdog restarts it */
#endif
        swim_fw_mean_add(&mean, read_heading());
        uint8_t end;
        int16_t phi = swim_fw_gen_tick(&gen, &end);
#if defined(HELLOONLY)
        answer_asks(&rx);
        phi = 0;
        end = 0;
#elif defined(CENTRE) || defined(MUTE)
        phi = 0;
        end = ticks % 43 == 0;
#elif defined(HARDOVER)
        if (ticks > 400)
            phi = 8192; /* hard over, at +45 deg, for good */
#endif
        int32_t us = 1500 + (((int32_t)phi * 2000L) >> 15);
#ifdef WIDE
        us = 500;
#elif defined(LIAR)
        if (ticks > 100)
            us = 600;
#endif
        OCR1A = (uint16_t)(2 * us);
#ifdef FLOOD
        for (uint8_t i = 0; i < 6; i++)
            put((uint8_t)(ticks * 37 + i * 101)); /* no frame: noise on the line */
#endif
        if (end) {
#ifndef MUTE
            report(++cycles, swim_fw_mean_value(&mean), swim_fw_mean_low(&mean),
                   swim_fw_mean_high(&mean));
#endif
            swim_fw_mean_reset(&mean);
        }
    }
#endif
}
