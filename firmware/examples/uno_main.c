/* An Arduino Uno (ATmega328P, 16 MHz) running the swimctl closed loop:
 * Timer1 makes the servo's 50 Hz pulse on pin 9 (OC1A) and ticks the loop;
 * each tick reads the heading, runs swim_fw_tick and sets the next pulse.
 *
 * Heading sensor: an analog compass (or any sensor with a heading voltage)
 * on A0, 0..5 V for -180..+180 deg. Replace read_heading() for an IMU.
 * The reference is the heading at power-up: the robot holds it.
 *
 * Build: make firmware (avr-gcc -mmcu=atmega328p -Os), then flash with
 * avrdude -p m328p -c arduino -P /dev/ttyACM0 -U flash:w:swim_uno.hex */
#include <avr/interrupt.h>
#include <avr/io.h>

#include "swim_fw.h"
#include "swim_table.h"

/* Servo pulse: 1500 us centre, SERVO_US_PER_PI us per pi rad of phi
 * (2000: 1000 us per 90 deg; calibrate for the servo at hand). */
#define SERVO_CENTRE_US 1500
#define SERVO_US_PER_PI 2000L

static const swim_fw_table_q15 table = SWIM_TABLE_INIT;
static swim_fw fw;
static volatile uint8_t tick;

ISR(TIMER1_OVF_vect)
{
    tick = 1;
}

/* q15 of pi from the ADC: 0..1023 -> -32768..32704 */
static int16_t read_heading(void)
{
    ADCSRA |= (uint8_t)(1 << ADSC);
    while (ADCSRA & (1 << ADSC))
        ;
    return (int16_t)(((int16_t)ADC - 512) * 64);
}

static void servo_pulse(int16_t phi)
{
    /* Timer1 counts at 2 MHz: 2 counts a microsecond */
    int32_t us = SERVO_CENTRE_US + (((int32_t)phi * SERVO_US_PER_PI) >> 15);
    OCR1A = (uint16_t)(2 * us);
}

int main(void)
{
    ADMUX = (uint8_t)(1 << REFS0);                  /* AVcc reference, channel 0 */
    ADCSRA = (uint8_t)((1 << ADEN) | 7);            /* on, clock / 128 */
    DDRB |= (uint8_t)(1 << PB1);                    /* pin 9: OC1A */
    TCCR1A = (uint8_t)((1 << COM1A1) | (1 << WGM11));   /* fast PWM, TOP = ICR1 */
    TCCR1B = (uint8_t)((1 << WGM13) | (1 << WGM12) | (1 << CS11)); /* clock / 8 */
    ICR1 = 40000;                                   /* 20 ms: 50 Hz */
    TIMSK1 = (uint8_t)(1 << TOIE1);
    swim_fw_init(&fw, &table, SWIM_TABLE_AMPLITUDE_Q15, read_heading());
    servo_pulse(0);
    sei();
    for (;;) {
        while (!tick)
            ;
        tick = 0;
        servo_pulse(swim_fw_tick(&fw, read_heading()));
    }
}
