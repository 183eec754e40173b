/* An Arduino Uno (ATmega328P, 16 MHz) running the swimctl closed loop:
 * Timer1 makes the servo's pulse on pin 9 (OC1A) and ticks the loop at
 * SWIM_FW_TICK_HZ (50 Hz, any servo; 100 Hz for a digital one: TICK_HZ=100);
 * each tick reads the heading, runs swim_fw_tick and sets the next pulse.
 * Between ticks the CPU sleeps (idle: the timer and the UART run on).
 *
 * Heading sensor: an analog compass (or any sensor with a heading voltage)
 * on A0, 0..5 V for -180..+180 deg. Replace read_heading() for an IMU.
 *
 * Host link v4 (firmware/swim_link.h) on the UART, 57600 baud 8N1. At every
 * boot the board says HELLO (why it started, its servo calibration, its
 * identity) and waits, servo centred, until the host speaks: a REF frame
 * and the table steers to that heading, a GAIT frame and it swims the
 * host's gait from the next cycle boundary; at the end of every cycle it
 * sends a CYCLE frame, and while idle a STATUS every second. It fails
 * safe: STOP centres the servo (and is acknowledged); without a frame of
 * the host in control (GAIT, REF, KEEP; a HELLO asked is not one) for
 * SWIM_FW_LINK_TIMEOUT_MS it centres the servo and stops, until the next
 * REF or GAIT, and says why in a STATUS; the watchdog
 * restarts a program that stops ticking; pulses never leave the servo's
 * calibrated range. Built with -DSWIM_FW_AUTOSTART=1 it swims by itself
 * after power-up (holding its power-up heading) for a robot without a
 * host; the link timeout then applies once a host has spoken.
 *
 * Build: make firmware (avr-gcc -mmcu=atmega328p -Os), then flash with
 * avrdude -p m328p -c arduino -P /dev/ttyACM0 -U flash:w:swim_uno.hex */
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/pgmspace.h>
#include <avr/sleep.h>
#include <avr/wdt.h>

#include "swim_fw.h"
#include "swim_link.h"
#include "swim_table.h"

/* Servo pulse: SERVO_CENTRE_US for phi = 0, SERVO_US_PER_PI us per pi rad
 * of phi (2000: 1000 us per 90 deg; calibrate for the servo at hand), and
 * never more than the gait's amplitude and SERVO_MARGIN_US either way. */
#ifndef SERVO_CENTRE_US
#define SERVO_CENTRE_US 1500
#endif
#ifndef SERVO_US_PER_PI
#define SERVO_US_PER_PI 2000L
#endif
#ifndef SERVO_MARGIN_US
#define SERVO_MARGIN_US 50
#endif
#define SERVO_SPAN_US \
    ((int16_t)(((int32_t)SWIM_TABLE_AMPLITUDE_Q15 * SERVO_US_PER_PI) >> 15) + SERVO_MARGIN_US)
#define SERVO_MIN_US (SERVO_CENTRE_US - SERVO_SPAN_US)
#define SERVO_MAX_US (SERVO_CENTRE_US + SERVO_SPAN_US)
#ifndef SWIM_FW_LINK_TIMEOUT_MS
#define SWIM_FW_LINK_TIMEOUT_MS 2000
#endif
#ifndef SWIM_FW_AUTOSTART
#define SWIM_FW_AUTOSTART 0
#endif
#define LINK_TIMEOUT_TICKS ((uint16_t)((uint32_t)SWIM_FW_LINK_TIMEOUT_MS * SWIM_FW_TICK_HZ / 1000))
#define UBRR_57600 34 /* with U2X at 16 MHz: 57143 baud, 0.8 % off */
#define TX_RING 64

/* What this program was made for (swim_identity.h): the host reads it
 * from this symbol in the ELF, and from the HELLO. */
const uint8_t swim_identity[8] PROGMEM = SWIM_TABLE_IDENTITY_BYTES;
/* and the link it speaks, so that a host can refuse another before it runs */
const uint8_t swim_link_version PROGMEM = SWIM_LINK_VERSION;

static const swim_fw_table_q15 table = SWIM_TABLE_INIT;
static swim_fw fw;
static swim_link_decoder rx;
static volatile uint8_t tick;
static volatile uint8_t missed; /* periods whose tick was still pending: their pulse repeated */
static volatile uint8_t tx_ring[TX_RING], tx_head, tx_tail;

/* MCUSR as the board started, kept before anything clears it; the
 * watchdog is off until main turns it on (a reset left it running). */
uint8_t reset_flags __attribute__((section(".noinit")));
void save_reset_flags(void) __attribute__((naked, used, section(".init3")));
void save_reset_flags(void)
{
    reset_flags = MCUSR;
    MCUSR = 0;
    wdt_disable();
}

ISR(TIMER1_OVF_vect)
{
    missed += tick; /* the last period's tick not yet taken: OCR1A was not updated in time */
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
static void send(uint8_t type, const uint8_t *payload, uint8_t len)
{
    static uint8_t seq;
    swim_link_frame f = {type, seq++, len, {0}};
    for (uint8_t i = 0; i < len; i++)
        f.payload[i] = payload[i];
    uint8_t b[SWIM_LINK_MAX_FRAME];
    uint8_t n = swim_link_encode(&f, b);
    uint8_t room = (uint8_t)((tx_head - tx_tail - 1) & (TX_RING - 1));
    if (room < n)
        return;
    for (uint8_t i = 0; i < n; i++) {
        tx_ring[tx_tail] = b[i];
        tx_tail = (uint8_t)((tx_tail + 1) & (TX_RING - 1));
    }
    UCSR0B |= (uint8_t)(1 << UDRIE0);
}

/* answer: 1 when the host asked (0: at boot) */
static void say_hello(uint8_t answer)
{
    uint8_t flags = (uint8_t)((SWIM_FW_AUTOSTART ? SWIM_LINK_HELLO_AUTOSTART : 0) |
                              (answer ? SWIM_LINK_HELLO_ANSWER : 0));
    swim_link_hello h = {pgm_read_byte(&swim_link_version), (uint8_t)(reset_flags & 0x0F),
                         SWIM_FW_TICK_HZ,
                         flags, SERVO_CENTRE_US,
                         SERVO_US_PER_PI, SERVO_MIN_US, SERVO_MAX_US, SWIM_FW_LINK_TIMEOUT_MS,
                         {0}, SWIM_FW_GRACE_TICKS, SWIM_TABLE_AMPLITUDE_Q15};
    for (uint8_t i = 0; i < 8; i++)
        h.identity[i] = pgm_read_byte(&swim_identity[i]);
    uint8_t p[SWIM_LINK_MAX_PAYLOAD];
    send(SWIM_LINK_HELLO, p, swim_link_pack_hello(&h, p));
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
    int32_t us = SERVO_CENTRE_US + (((int32_t)phi * SERVO_US_PER_PI) >> 15);
    if (us < SERVO_MIN_US)
        us = SERVO_MIN_US;
    if (us > SERVO_MAX_US)
        us = SERVO_MAX_US;
    OCR1A = (uint16_t)(2 * us); /* Timer1 counts at 2 MHz: 2 counts a microsecond */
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

/* What the cycle running has told the servo, kept before its last tick
 * begins the next one. */
typedef struct {
    int16_t omega1, omega2, begun1, begun2;
    uint8_t switched, mode;
} cycle_gait;

/* The cycle that ended: what it measured, the gait and mode it swam in. */
static void report_cycle(const cycle_gait *g)
{
    /* the cycle just begun, still in its grace, is not late yet */
    uint8_t late = (uint8_t)(fw.late - fw.awaiting);
    swim_link_cycle c = {fw.cycles,   fw.last_mean, fw.last_low,  fw.last_high,
                         g->omega1,   g->omega2,    rx.accepted,  rx.rejected,
                         rx.repeats,  rx.overruns,  late,         g->mode,
                         g->switched, missed,       g->begun1,    g->begun2};
    uint8_t p[SWIM_LINK_MAX_PAYLOAD];
    send(SWIM_LINK_CYCLE, p, swim_link_pack_cycle(&c, p));
}

/* An idle board says so (as it stops, then every second), so that a
 * host tells a stopped board from a dead one. */
static void report_status(uint8_t why)
{
    swim_link_status st = {SWIM_LINK_MODE_IDLE, why, fw.cycles};
    uint8_t p[SWIM_LINK_MAX_PAYLOAD];
    send(SWIM_LINK_STATUS, p, swim_link_pack_status(&st, p));
}

/* A frame from the host; 1 when it is the host in control speaking (GAIT,
 * REF, KEEP, STOP): only those hold off the link timeout, so that a host
 * that only asks for HELLO cannot keep a robot swimming. */
static uint8_t take(const swim_link_frame *f, uint8_t *idle_why)
{
    if (f->type == SWIM_LINK_REF && f->len >= 2) {
        swim_fw_set_reference(&fw, (int16_t)swim_link_get16(f->payload));
    } else if (f->type == SWIM_LINK_GAIT && f->len >= 4) {
        int16_t w1 = (int16_t)swim_link_get16(f->payload);
        int16_t w2 = (int16_t)swim_link_get16(f->payload + 2);
        if (f->len >= 5 && f->payload[4] == SWIM_LINK_GAIT_NOW)
            swim_fw_set_gait_now(&fw, w1, w2);
        else
            swim_fw_set_gait(&fw, w1, w2);
    } else if (f->type == SWIM_LINK_STOP) {
        uint8_t ack[2] = {SWIM_LINK_STOP, f->seq};
        swim_fw_stop(&fw);
        send(SWIM_LINK_ACK, ack, 2);
        *idle_why = SWIM_LINK_IDLE_STOP;
        report_status(SWIM_LINK_IDLE_STOP);
    } else if (f->type == SWIM_LINK_HELLO) {
        say_hello(1);
        return 0;
    } else if (f->type != SWIM_LINK_KEEP) {
        return 0;
    }
    return 1;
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
    swim_fw_init(&fw, &table, SWIM_TABLE_AMPLITUDE_Q15, read_heading(), SWIM_FW_AUTOSTART);
    set_sleep_mode(SLEEP_MODE_IDLE);
    wdt_enable(WDTO_120MS); /* six ticks at 50 Hz */
    sei();
    say_hello(0);
    uint8_t heard = 0;      /* the host has taken control: its silence now counts */
    uint16_t quiet = 0;     /* ticks since its last frame in control */
    uint16_t reported = 0;
    uint8_t idle_why = SWIM_LINK_IDLE_BOOT, idle_ticks = 0;
    for (;;) {
        wait_tick();
        wdt_reset();
        swim_link_frame f;
        while (swim_link_pop(&rx, &f))
            if (take(&f, &idle_why)) {
                heard = 1;
                quiet = 0;
            }
        if (heard && quiet < LINK_TIMEOUT_TICKS && ++quiet == LINK_TIMEOUT_TICKS &&
            swim_fw_mode(&fw) != SWIM_FW_IDLE) {
            swim_fw_stop(&fw); /* the link is dead: centred until the host speaks again */
            idle_why = SWIM_LINK_IDLE_TIMEOUT;
            report_status(idle_why);
        }
        uint8_t mode = swim_fw_mode(&fw);
        cycle_gait g = {fw.omega1, fw.omega2, fw.begun1, fw.begun2, fw.switched, mode};
        servo_pulse(swim_fw_tick(&fw, read_heading()));
        if (fw.cycles != reported) {
            reported = fw.cycles;
            report_cycle(&g);
        }
        /* idle: said every second */
        idle_ticks = mode == SWIM_FW_IDLE ? (uint8_t)(idle_ticks + 1) : 0;
        if (idle_ticks >= SWIM_FW_TICK_HZ) {
            idle_ticks = 0;
            report_status(idle_why);
        }
    }
}
