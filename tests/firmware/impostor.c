/* Programs that are not the controller, for the board-in-the-loop tests:
 * each must end the run in its own way, never hang it.
 *
 *   CENTRE  pulses and talks like the real program (a CYCLE frame every
 *           43 ticks with the mean heading it read) but always centres
 *           the servo: the robot cannot make progress, which shows the
 *           ELF, not the host, is in the loop;
 *   MUTE    pulses, centred, and never sends a frame;
 *   SILENT  spins without starting Timer1: no pulse at all;
 *   END     halts: sleeps with interrupts off, as a program does that has
 *           given up (returning from main would spin, as SILENT). */
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>

#include "swim_link.h"

#define UBRR_57600 34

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
    sei();
    uint16_t cycles = 0;
    uint8_t n = 0, seq = 0;
    int32_t sum = 0;
    for (;;) {
        wait_tick();
        sum += read_heading();
        if (++n < 43)
            continue;
#if defined(CENTRE)
        swim_link_frame f = {SWIM_LINK_CYCLE, seq++, 10, {0}};
        swim_link_put16(f.payload, ++cycles);
        swim_link_put16(f.payload + 2, (uint16_t)(int16_t)(sum / n));
        swim_link_put16(f.payload + 4, 16384); /* 4 rad/s, as if it swam */
        swim_link_put16(f.payload + 6, 16384);
        uint8_t b[SWIM_LINK_MAX_FRAME];
        uint8_t len = swim_link_encode(&f, b);
        for (uint8_t i = 0; i < len; i++)
            put(b[i]);
#else
        (void)cycles;
        (void)seq;
        (void)put;
#endif
        n = 0;
        sum = 0;
    }
#endif
}
