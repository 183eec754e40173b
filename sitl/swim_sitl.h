/* The board in the loop, a plant of the closed loop (swim_plant.h): the
 * very program a user flashes (an ELF for the ATmega328P) runs in simavr,
 * cycle by cycle at 16 MHz, against the full model, and decides each gait
 * itself from the reference the host streams. What the board sees and
 * does is what it would on the robot:
 *
 *   heading  each ADC conversion the firmware starts reads A0, set from
 *            the outer body's heading at that instant plus the sensor's
 *            error the loop gives for the cycle (the bias plus a Gaussian
 *            drawn once a cycle, so the cycle mean the board measures has
 *            the noise every other plant's measurement has), 0..5 V for
 *            -180..+180 deg as uno_main.c reads it;
 *   servo    each period of Timer1 (OC1A) is one pulse; its width, in AVR
 *            cycles, is the commanded angle through the example's
 *            calibration (1500 us centre, 2000 us per pi), applied when the
 *            pulse ends (a width outside 500..2500 us is no command, as
 *            for a hobby servo); phi follows it (swim_servo_model.h);
 *   link     the host sends each cycle's reference heading over the UART
 *            (firmware/swim_link.h), refreshed from the course where the
 *            robot is now every reference_interval, and reads the cycle
 *            the board reports; with link_corruption > 0, that share of
 *            the bytes is damaged each way;
 *   time     AVR cycles and simulated time advance together; the firmware
 *            sleeps between ticks, which simavr skips.
 *
 * A cycle ends when the board reports it (its CYCLE frame). The width is
 * taken from OCR1A as the timer latches it at each period's start: simavr
 * 1.6 signals the period (the pin rises) but, in this PWM mode, not a
 * compare that moves with OCR1A, so the host times the fall itself. */
#ifndef SWIM_SITL_H
#define SWIM_SITL_H

#include "swim_elf.h"
#include "swim_plant.h"

typedef struct {
    const char *elf;                /* the program, for the ATmega328P */
    swim_model_config model;        /* the robot it swims, servo amplitude, sim, samples */
    double max_rate;                /* the servo's rate limit, rad/s */
    double centre_us, us_per_pi;    /* the servo's calibration, as the firmware's */
    double min_us, max_us;          /* a pulse outside is no command: the servo holds */
    double link_corruption;         /* share of the link's bytes damaged, each way */
    long seed;                      /* of the damage */
    double reference_interval;      /* s between two reference frames */
    double silence;                 /* s without a pulse: the board has stopped */
    double frame_silence;           /* s without a frame: the link is dead */
} swim_sitl_config;

/* The defaults: 5.8 rad/s, 1500 us, 2000 us per pi, pulses of 500 to
 * 2500 us, no damage, a reference every 0.1 s, 1 s without
 * pulses, 15 s without frames (two of the slowest cycles). */
void swim_sitl_config_default(swim_sitl_config *c);

extern const swim_plant_type swim_plant_board;

/* The board as a plant (the program is loaded when the plant starts).
 * Its report: firmware_cycles (AVR cycles simulated), firmware_ticks,
 * firmware_pulses, firmware_max_tick_cycles (the busiest tick, wake-up to
 * sleep), firmware_tick_budget_cycles, frames_sent, frames_received,
 * frames_rejected (by the host), board_frames_rejected,
 * firmware_mean_error_rms_deg (the board's cycle means against the true
 * ones, less the sensor's own error: what its ADC and its ticks cost) and
 * realtime_factor. */
swim_status swim_sitl_new(const swim_sitl_config *cfg, swim_plant **out);

#endif
