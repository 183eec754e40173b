/* The board's core: simavr's ATmega328P running the program a user
 * flashes, its pins on the full model (Timer1's pulses to the servo
 * model, the ADC reading the heading), the faults done to the board and
 * its pins, and the wire its UART speaks on (the link's damage and delay,
 * [faults]). It knows nothing of who is at the wire's far end: it emits
 * events (a byte at the far end, a byte its UART took, a servo period, a
 * cycle its pulses ended) to one listener, and is told the rest through
 * the functions below. The board in the loop's host (swim_board_host.h)
 * and the virtual tank (swim_tank.h) are its two listeners. */
#ifndef SWIM_BOARD_H
#define SWIM_BOARD_H

#include <stdint.h>

#include "swim_plant_outcome.h"
#include "swim_sitl.h"

#define SWIM_BOARD_HZ 16000000.0 /* the ATmega328P's clock */

typedef struct swim_board swim_board;

/* A cycle the pulses ended: the truth (heading_ref NAN, the gait from the
 * lobes' lengths, status "lost" until a report says otherwise), and what
 * the watch compares with the board's report of it. */
typedef struct {
    swim_plant_cycle truth;
    double seen_range;          /* rad: the robot's rocking over the cycle */
    double command_range;       /* rad: the phi the pulses commanded (NAN: none) */
    double busiest;             /* its busiest tick, a share of the period */
} swim_board_cycle;

typedef struct {
    void (*byte_out)(void *user, uint8_t byte);     /* a byte the board sent, at the far end */
    void (*heard)(void *user, uint8_t byte);        /* a byte its UART took (may be NULL) */
    void (*pulse)(void *user, double t);            /* a servo period began (may be NULL) */
    void (*cycle_end)(void *user, const swim_board_cycle *c); /* (may be NULL) */
    /* the model at the instant swim_board_sample_at asked for, before it
     * swims past it (may be NULL) */
    void (*sample)(void *user, double t);
    void *user;
} swim_board_listener;

/* The listener's sample at board time t: the model stops there once on
 * its way (a tracker sees the robot at its instant, not at the next pin
 * event after it). INFINITY: none. */
void swim_board_sample_at(swim_board *b, double t);

/* What the core has counted, as it goes (a copy, taken when asked). */
typedef struct {
    int powered;                /* the program is loaded */
    double now;                 /* s: board time */
    unsigned long long avr_cycles;
    double last_pulse;          /* s: the last pulse the servo took */
    double centred_since;       /* s: the pulses have been centred since (< 0: not) */
    double boundary_at;         /* s: the last cycle's end */
    double servo_t;             /* s: the servo model's time */
    double servo_period;        /* s: the servo's period as the pulses show it */
    long ticks, pulses;
    long cycles;                /* ended, as the pulses show, since the board booted */
    unsigned long max_tick_cycles; /* AVR cycles of the busiest tick */
} swim_board_figures;

/* The core of cfg's program, reporting its faults into out (the owner's,
 * which outlives it); NULL when out of memory. */
swim_board *swim_board_new(const swim_sitl_config *cfg, swim_plant_outcome *out,
                           const swim_board_listener *listener);
/* simavr's parts freed, its logger put back. */
void swim_board_free(swim_board *b);

/* The model at rest at start, the program loaded: the board powered
 * (from_reset_pin: the program reads its reset pin as the cause, as an Uno
 * on USB does when its port opens). */
swim_status swim_board_power(swim_board *b, swim_pose start, int from_reset_pin);
/* Its reset pin pulled: the program starts again, its RAM lost. */
void swim_board_reset(swim_board *b);
/* One step of the AVR (and the faults due, and the wire's bytes whose
 * time has come): SWIM_ERR_IO when it crashed, halted, or a fault ended
 * the run. */
swim_status swim_board_step(swim_board *b);

/* A byte into the wire at its far end, toward the board's UART. */
void swim_board_send(swim_board *b, uint8_t byte);
/* The wire's bytes whose time has come, delivered (a slow link's). */
void swim_board_flush(swim_board *b);

/* The servo calibration the pulses are read with (a HELLO's). */
void swim_board_calibrate(swim_board *b, double centre_us, double us_per_pi, double min_us,
                          double max_us);
/* The board restarted: its cycles count from 0 again, the running one lost. */
void swim_board_forget_cycle(swim_board *b);
/* The heading sensor's error (rad) until told another. */
void swim_board_set_sensor_error(swim_board *b, double error);

/* Board time, s (AVR cycles at 16 MHz). */
double swim_board_now(const swim_board *b);
/* The model swum to t under the servo, and where it is; never past the
 * board's own time (a pulse the board has yet to send would be skipped). */
void swim_board_advance_plant(swim_board *b, double t);
void swim_board_pose(const swim_board *b, double *x, double *y, double *theta);
/* The inner body's angle to the outer now (the servo's), rad. */
double swim_board_phi(const swim_board *b);
swim_board_figures swim_board_figures_of(const swim_board *b);
/* An event of the plant's (cfg's events) at board time now. */
void swim_board_event(swim_board *b, swim_plant_event_kind kind, double value, double value2);

#endif
