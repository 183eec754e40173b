/* An Arduino Uno (ATmega328P, 16 MHz) running the swimctl closed loop:
 * Timer1 makes the servo's pulse on pin 9 (OC1A) and ticks the loop at
 * SWIM_FW_TICK_HZ (50 Hz, any servo; 100 Hz for a digital one: TICK_HZ=100);
 * each tick reads the heading, runs swim_fw_tick and sets the next pulse.
 * Between ticks the CPU sleeps (idle: the timer and the UART run on).
 *
 * Heading sensor: an analog compass (or any sensor with a heading voltage)
 * on A0, 0..5 V for -180..+180 deg. Replace read_heading() for an IMU.
 *
 * Host link (firmware/swim_link.h) on the UART, 57600 baud 8N1: a REF
 * frame sets the reference heading. The board waits up to 1 s for the
 * first, servo centred, then swims; without one it holds its heading at
 * power-up. STOP centres the servo and stops; at the
 * end of every gait cycle the board sends a CYCLE frame (the cycle's
 * number, its mean heading, the gait it swam, the frames it rejected). The same bytes go over USB (the Uno's serial
 * port), a radio module, or simavr's UART in swim run's kind = firmware.
 *
 * Build: make firmware (avr-gcc -mmcu=atmega328p -Os), then flash with
 * avrdude -p m328p -c arduino -P /dev/ttyACM0 -U flash:w:swim_uno.hex */
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/sleep.h>

#include "swim_fw.h"
#include "swim_link.h"
#include "swim_table.h"

/* Servo pulse: 1500 us centre, SERVO_US_PER_PI us per pi rad of phi
 * (2000: 1000 us per 90 deg; calibrate for the servo at hand). */
#define SERVO_CENTRE_US 1500
#define SERVO_US_PER_PI 2000L
#define UBRR_57600 34 /* with U2X at 16 MHz: 57143 baud, 0.8 % off */
#define TX_RING 32
#define HOST_WAIT_TICKS SWIM_FW_TICK_HZ /* 1 s for a first reference, then the power-up heading */

static const swim_fw_table_q15 table = SWIM_TABLE_INIT;
static swim_fw fw;
static swim_link_decoder rx;
static volatile uint8_t tick;
static volatile uint8_t tx_ring[TX_RING], tx_head, tx_tail;

ISR(TIMER1_OVF_vect)
{
    tick = 1;
}

ISR(USART_RX_vect)
{
    swim_link_push(&rx, UDR0);
}

ISR(USART_UDRE_vect)
{
    if (tx_head == tx_tail) {
        UCSR0B &= (uint8_t)~(1 << UDRIE0);
        return;
    }
    UDR0 = tx_ring[tx_head];
    tx_head = (uint8_t)((tx_head + 1) & (TX_RING - 1));
}

/* Queues a frame for the UART (dropped whole if the ring has no room). */
static void send(swim_link_frame *f)
{
    static uint8_t seq;
    uint8_t b[SWIM_LINK_MAX_FRAME];
    f->seq = seq++;
    uint8_t n = swim_link_encode(f, b);
    uint8_t room = (uint8_t)((tx_head - tx_tail - 1) & (TX_RING - 1));
    if (room < n)
        return;
    for (uint8_t i = 0; i < n; i++) {
        tx_ring[tx_tail] = b[i];
        tx_tail = (uint8_t)((tx_tail + 1) & (TX_RING - 1));
    }
    UCSR0B |= (uint8_t)(1 << UDRIE0);
}

/* q15 of pi from the ADC: code k stands for [k, k + 1) of 1024 steps,
 * so the heading is its middle (the lower edge would bias every reading
 * by half a step, 0.18 deg: millimetres off every leg) */
static int16_t read_heading(void)
{
    ADCSRA |= (uint8_t)(1 << ADSC);
    while (ADCSRA & (1 << ADSC))
        ;
    return (int16_t)(((int16_t)ADC - 512) * 64 + 32);
}

static void servo_pulse(int16_t phi)
{
    /* Timer1 counts at 2 MHz: 2 counts a microsecond */
    int32_t us = SERVO_CENTRE_US + (((int32_t)phi * SERVO_US_PER_PI) >> 15);
    OCR1A = (uint16_t)(2 * us);
}

/* Sleeps until the next tick; an interrupt between the test and the
 * sleep cannot be lost (sei takes effect after the next instruction). */
static void wait_tick(void)
{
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

/* The cycle that ended: its number, its mean heading, the gait it swam. */
static void report_cycle(int16_t omega1, int16_t omega2)
{
    swim_link_frame f = {SWIM_LINK_CYCLE, 0, 10, {0}};
    swim_link_put16(f.payload, fw.cycles);
    swim_link_put16(f.payload + 2, (uint16_t)fw.last_mean);
    swim_link_put16(f.payload + 4, (uint16_t)omega1);
    swim_link_put16(f.payload + 6, (uint16_t)omega2);
    swim_link_put16(f.payload + 8, rx.rejected);
    send(&f);
}

int main(void)
{
    ADMUX = (uint8_t)(1 << REFS0);                  /* AVcc reference, channel 0 */
    ADCSRA = (uint8_t)((1 << ADEN) | 7);            /* on, clock / 128 */
    DDRB |= (uint8_t)(1 << PB1);                    /* pin 9: OC1A */
    ICR1 = (uint16_t)(2000000L / SWIM_FW_TICK_HZ);  /* 2 MHz counts a tick (before the clock starts) */
    servo_pulse(0);                                 /* so is the first pulse: centred */
    TCCR1A = (uint8_t)((1 << COM1A1) | (1 << WGM11));   /* fast PWM, TOP = ICR1 */
    TCCR1B = (uint8_t)((1 << WGM13) | (1 << WGM12) | (1 << CS11)); /* clock / 8 */
    TIMSK1 = (uint8_t)(1 << TOIE1);
    UBRR0 = UBRR_57600;
    UCSR0A = (uint8_t)(1 << U2X0);
    UCSR0B = (uint8_t)((1 << RXEN0) | (1 << TXEN0) | (1 << RXCIE0));
    UCSR0C = (uint8_t)(3 << UCSZ00);                /* 8N1 */
    swim_link_decoder_init(&rx);
    swim_fw_init(&fw, &table, SWIM_TABLE_AMPLITUDE_Q15, read_heading());
    set_sleep_mode(SLEEP_MODE_IDLE);
    sei();
    uint8_t stopped = 0, waiting = HOST_WAIT_TICKS;
    uint16_t reported = 0;
    for (;;) {
        wait_tick();
        swim_link_frame f;
        while (swim_link_pop(&rx, &f)) {
            if (f.type == SWIM_LINK_REF && f.len >= 2) {
                swim_fw_set_reference(&fw, (int16_t)swim_link_get16(f.payload));
                waiting = 0;
            } else if (f.type == SWIM_LINK_STOP) {
                stopped = 1;
            }
        }
        /* a host that streams the reference is heard before the first
         * stroke, so that the first cycle already swims its course */
        if (stopped || waiting) {
            if (waiting)
                waiting--;
            servo_pulse(0);
            continue;
        }
        int16_t w1 = fw.omega1, w2 = fw.omega2; /* the gait of the cycle running */
        servo_pulse(swim_fw_tick(&fw, read_heading()));
        if (fw.cycles != reported) {
            reported = fw.cycles;
            report_cycle(w1, w2);
        }
    }
}
