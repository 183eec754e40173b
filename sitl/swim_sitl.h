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
 *            cycles, is the commanded angle through the calibration the
 *            board's HELLO declares (1500 us centre, 2000 us per pi until
 *            it has), applied when the pulse ends; phi follows it
 *            (swim_servo_model.h). A width outside the declared range, or
 *            one that commands phi beyond the amplitude and phi_margin, is
 *            a fault (servo_out_of_range);
 *   link     link v4 (firmware/swim_link.h): the HELLO and its identity,
 *            each cycle's reference heading over the UART, refreshed from
 *            the course where the robot is now every reference_interval,
 *            the cycle the board reports, STOP and its ACK; with
 *            link_corruption > 0, that share of the bytes is damaged each
 *            way, and [faults] cut, damage or reset at set times;
 *   cycles   from the pulses: a cycle ends where the phi they command
 *            starts its next positive lobe, and the board's report of it
 *            is matched by its count (a cycle whose report is lost is
 *            swum, tallied and marked lost);
 *   time     AVR cycles and simulated time advance together; the firmware
 *            sleeps between ticks, which simavr skips.
 */
#ifndef SWIM_SITL_H
#define SWIM_SITL_H

#include "swim_board_watch.h"
#include "swim_elf.h"
#include "swim_faults.h"
#include "swim_plant.h"

typedef struct {
    const char *elf;                /* the program, for the ATmega328P */
    swim_model_config model;        /* the robot it swims, servo amplitude, sim, samples */
    double max_rate;                /* the servo's rate limit, rad/s */
    /* the servo's calibration until the board's HELLO says its own */
    double centre_us, us_per_pi, min_us, max_us;
    double phi_margin;              /* rad a pulse may command beyond the amplitude */
    double link_corruption;         /* share of the link's bytes damaged, each way */
    long seed;                      /* of the damage */
    double reference_interval;      /* s between two reference frames */
    double silence;                 /* s without a pulse: the board has stopped */
    double hello_wait;              /* s for the board's first HELLO */
    double link_silence;            /* s without a byte from the board: the link is lost */
    double frame_silence;           /* s without a new valid frame: the link is lost */
    double ask_after;               /* s without a valid frame before the host asks HELLO */
    double stop_wait;               /* s the host repeats STOP for, until acknowledged */
    int check_robot, check_table;   /* the HELLO's identity must be identity's, in part */
    uint64_t identity;
    swim_faults faults;             /* what happens to the board and its link */
    const swim_map *map;            /* the rocking each gait makes, for the watch (may be NULL) */
    swim_plant_events events;       /* warnings, pulses, lost frames, load (may be empty) */
} swim_sitl_config;

/* The defaults: 5.8 rad/s; 1500 us, 2000 us per pi, pulses of 500 to
 * 2500 us until the HELLO, and phi within the amplitude and 10 deg; no
 * damage; a reference every 0.1 s; 1 s without pulses, 30 s for the HELLO,
 * 3 s without a byte or 30 s without a new frame; HELLO asked after 0.5 s
 * of quiet; STOP repeated for 1 s; no identity asked; no faults. */
void swim_sitl_config_default(swim_sitl_config *c);

extern const swim_plant_type swim_plant_board;

/* The board as a plant (the program is loaded when the plant starts).
 * The host waits for the board's HELLO (checking its identity against the
 * asked one, and taking its servo calibration), then streams the
 * reference; a HELLO later means the board restarted (a warning; the run
 * goes on); STOP at the end is repeated until acknowledged. It ends the
 * run, each with its stop reason and a line, when the board crashes,
 * halts or stops pulsing (failed), the link goes dead (link_lost), a pulse
 * leaves the calibrated range (servo_out_of_range), the servo does not do
 * the gait the board reports or its sensor does not see the robot
 * (swim_board_watch.h). Its report: the board's cycles, ticks, pulses and
 * busiest tick; the frames each way and the link's health; its HELLO;
 * restarts; the STOP's acknowledgement; when the servo was centred. */
swim_status swim_sitl_new(const swim_sitl_config *cfg, swim_plant **out);

#endif
