/* The board core's state and what its files share: the AVR and its run
 * (swim_board_core.c), the pins on the model and the faults done to them
 * (swim_board_pins.c), the wire its UART speaks on (swim_board_wire.c).
 * Each file here calls only those below it: core -> pins, wire. */
#ifndef SWIM_BOARD_STATE_H
#define SWIM_BOARD_STATE_H

#include "swim_avr.h"
#include "swim_board.h"
#include "swim_link_pipe.h"
#include "swim_rng.h"
#include "swim_servo_model.h"

struct swim_board {
    swim_sitl_config cfg;
    swim_board_listener listener;
    swim_plant_outcome *out;        /* the owner's: the first fault, the warnings */
    avr_t *avr;
    elf_firmware_t fw;
    avr_logger_p logger;            /* simavr's, put back when the board is freed */
    swim_sim sim;
    int sim_ready;
    swim_servo_model servo;
    /* the pins */
    avr_irq_t *adc0, *uart_in;
    double last_pulse;              /* s: the last pulse the servo took */
    long ticks, pulses;
    double centre_us, us_per_pi, min_us, max_us; /* the calibration in use */
    double sensor_error;            /* rad: bias + this cycle's noise */
    int sensor_stuck, reset_done;
    uint32_t adc_mv, stuck_mv;      /* the last reading, and the one it is stuck at */
    double centred_since;           /* s: the pulses have been centred since (< 0: not) */
    double cmd_low, cmd_high;       /* the phi the pulses commanded over the cycle */
    double true_low, true_high;     /* the robot's theta over the cycle */
    double theta0;                  /* and at its start */
    unsigned long busy, max_tick_cycles, cycle_busiest;
    long polls;
    /* the board's cycles, as its pulses show them: a cycle begins where
     * the phi they command turns positive after its negative lobe */
    int last_sign;                  /* of the last phi commanded off centre */
    double lobe_t0, lobe_len[2];    /* s: the lobe's start; the last two lobes' lengths */
    double cycle_t0, cycle_q0;      /* the cycle's start and theta's integral there (t0 < 0:
                                     * no cycle running) */
    long pulse_cycles;              /* cycles ended, as the pulses show, since the board booted */
    double boundary_at;
    double sample_at;           /* s: the listener's next sample (INFINITY: none) */
    /* the wire: the link's damage, each way */
    swim_rng damage;
    swim_link_pipe to_board, to_host;
};

static inline double swim_board_time(const swim_board *b)
{
    return (double)b->avr->cycle / SWIM_BOARD_HZ;
}

/* ---- the pins and the faults (swim_board_pins.c) ------------------------- */

void swim_board_on_oc1a(struct avr_irq_t *irq, uint32_t value, void *param);
void swim_board_on_adc(struct avr_irq_t *irq, uint32_t value, void *param);
/* The faults due by now. */
void swim_board_faults(swim_board *b, double t);
/* The model swum to t under the servo. */
void swim_board_swim_to(swim_board *b, double t);
void swim_board_emit(swim_board *b, swim_plant_event_kind kind, double value, double value2);

/* ---- the wire (swim_board_wire.c) ---------------------------------------- */

/* A byte the board's UART sent (simavr's irq), into the wire. */
void swim_board_on_uart(struct avr_irq_t *irq, uint32_t value, void *param);
/* The wire's bytes whose time has come, delivered each way. */
void swim_board_wire_flush(swim_board *b);
/* A byte from the far end into the wire, toward the board. */
void swim_board_wire_in(swim_board *b, uint8_t byte);

#endif
