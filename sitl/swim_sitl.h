/* The board in the loop: the very program a user flashes (an ELF for the
 * ATmega328P) runs in simavr, cycle by cycle at 16 MHz, against the full
 * model. What the board sees and does is what it would on the robot:
 *
 *   heading  each ADC conversion the firmware starts reads A0, set from
 *            the outer body's heading at that instant plus the sensor's
 *            error, 0..5 V for -180..+180 deg as uno_main.c reads it; the
 *            error is the bias plus a Gaussian drawn once a cycle, so the
 *            cycle mean the board measures has the noise every other kind
 *            of controller sees ([disturbance] heading_noise_deg);
 *   servo    each period of Timer1 (OC1A) is one pulse; its width, in AVR
 *            cycles, is the commanded angle through the example's
 *            calibration (1500 us centre, 2000 us per pi), applied when the
 *            pulse ends (a width outside 500..2500 us is no command, as
 *            for a hobby servo); phi follows the command at the servo's rate
 *            limit, a straight move that stops on the command (every pulse
 *            and every stop is a breakpoint of the integrator);
 *   link     the host's planner sends each cycle's reference heading over
 *            the UART (firmware/swim_link.h) and reads the cycle the board
 *            reports; with link_corruption > 0, that share of the bytes is
 *            damaged each way;
 *   time     AVR cycles and simulated time advance together; the firmware
 *            sleeps between ticks, which simavr skips.
 *
 * The width is taken from OCR1A as the timer latches it at each period's
 * start: simavr 1.6 signals the period (the pin rises) but, in this PWM
 * mode, not a compare that moves with OCR1A, so the host times the fall
 * itself, where the pin would fall. */
#ifndef SWIM_SITL_H
#define SWIM_SITL_H

#include "swim_loop.h"

typedef struct {
    const char *elf;                /* the program, for the ATmega328P */
    swim_loop_config loop;          /* plant, servo amplitude, sim, [run] and the sensor */
    double max_rate;                /* the servo's rate limit, rad/s */
    double centre_us, us_per_pi;    /* the servo's calibration, as the firmware's */
    double min_us, max_us;          /* a pulse outside is no command: the servo holds */
    double link_corruption;         /* share of the link's bytes damaged, each way */
    double reference_interval;      /* s between two reference frames */
    double silence;                 /* s without a pulse: the board has stopped */
    double frame_silence;           /* s without a frame: the link is dead */
} swim_sitl_config;

/* The defaults: 5.8 rad/s, 1500 us, 2000 us per pi, pulses of 500 to
 * 2500 us, no damage, a reference every 0.1 s, 1 s without
 * pulses, 15 s without frames (two of the slowest cycles). */
void swim_sitl_config_default(swim_sitl_config *c);

typedef struct {
    swim_loop_result loop;          /* the figures every loop gives */
    unsigned long long avr_cycles;  /* simulated */
    long ticks;                     /* servo periods (Timer1's) */
    long pulses;                    /* of them, with a width the servo takes */
    unsigned long max_tick_cycles;  /* the busiest tick, from wake-up to sleep */
    unsigned long tick_cycles;      /* a whole tick: the budget (320000 at 50 Hz) */
    long frames_sent, frames_received, frames_rejected, board_rejected;
    /* the board's cycle means against the true ones (less the sensor's
     * own bias and noise): what its ADC and its 50 Hz sampling cost, rad */
    double mean_error_rms, mean_error_bias;
    double wall_s;
    char failure[200];              /* why the run failed, when it did */
} swim_sitl_result;

/* SWIM_OK when path is a program for the ATmega328P that fits its 32 KiB
 * of flash (an AVR ELF executable); else why says what it is instead. */
swim_status swim_sitl_check_program(const char *path, char *why, size_t why_size);

/* Swims the course with the board deciding; the status of the model, or
 * SWIM_ERR_IO when the program cannot be loaded or the board goes silent
 * (the run's stop reason is then failed, failure says why). */
swim_status swim_sitl_run(const swim_sitl_config *cfg, const swim_course *course,
                          swim_sitl_result *out);

#endif
