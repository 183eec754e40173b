/* The board plant's state and what its files share: the plant and its
 * run (swim_sitl.c), the host's end of the link (swim_board_link.c), the
 * board's pins and the faults done to them (swim_board_pins.c). */
#ifndef SWIM_BOARD_H
#define SWIM_BOARD_H

#include "swim_avr.h"
#include "swim_board_session.h"
#include "swim_link.h"
#include "swim_link_pipe.h"
#include "swim_rng.h"
#include "swim_servo_model.h"
#include "swim_sitl.h"

#define SWIM_AVR_HZ 16000000.0

typedef struct swim_board swim_board;
struct swim_board {
    swim_sitl_config cfg;
    void (*uart_out)(swim_board *b, uint8_t byte);  /* where the board's UART goes, past the
                                                     * link's faults */
    void *owner;                    /* uart_out's (the virtual tank) */
    void (*heard)(swim_board *b, uint8_t byte);     /* each byte the board's UART takes, past
                                                     * the link's faults (may be NULL) */
    avr_t *avr;
    elf_firmware_t fw;
    avr_logger_p logger;            /* simavr's, put back when the board is freed */
    swim_sim sim;
    int sim_ready;
    swim_plant_outcome out;         /* the first fault (the model's status, or SWIM_ERR_IO for a
                                     * fault and its line), the warnings */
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
    double seen_range, command_range, busiest; /* of the cycle that ended, for the watch */
    unsigned long busy, max_tick_cycles, cycle_busiest;
    /* the link: the host's session on it, and what the bytes go through */
    swim_rng damage;
    swim_link_pipe to_board, to_host;
    swim_board_session session;
    swim_link_cycle report;         /* the board's last CYCLE, until matched */
    int fresh;                      /* not yet matched to a cycle */
    /* the run */
    const swim_plant_guide *guide;
    double streaming_at;            /* the session took control then */
    double servo_centred_at;
    long k, polls;
    /* the board's cycles, as its pulses show them: a cycle begins where
     * the phi they command turns positive after its negative lobe */
    int last_sign;                  /* of the last phi commanded off centre */
    double lobe_t0, lobe_len[2];    /* s: the lobe's start; the last two lobes' lengths */
    double cycle_t0, cycle_q0;      /* the cycle's start and theta's integral there (t0 < 0:
                                     * no cycle running) */
    long pulse_cycles;              /* cycles ended, as the pulses show, since the board booted */
    int cycle_ended;                /* a cycle has ended: its truth is in cycle */
    double boundary_at;
    swim_plant_cycle cycle;
    swim_board_watch watch;
    double cycle_ref;               /* the reference the running cycle was decided on */
    double err_sq;                  /* of the board's cycle means against the true ones */
    long err_n;
    double wall0, wall;
};

/* ---- the core (swim_board_core.c) ----------------------------------------- */

/* The fields from the configuration; the UART's bytes to uart_out. */
void swim_board_init(swim_board *b, const swim_sitl_config *cfg,
                     void (*uart_out)(swim_board *b, uint8_t byte));
/* The model at rest at start, the program loaded: the board powered. */
swim_status swim_board_power(swim_board *b, swim_pose start);
/* One step of the AVR (and the faults due): SWIM_ERR_IO when it crashed,
 * halted, or a fault ended the run. */
swim_status swim_board_step(swim_board *b);
/* simavr's parts freed, its logger put back (b itself is the caller's). */
void swim_board_release(swim_board *b);
double swim_board_wall_clock(void);
double swim_board_now(const swim_board *b);
/* The model swum to t under the servo. */
void swim_board_advance_plant(swim_board *b, double t);
void swim_board_event(swim_board *b, swim_plant_event_kind kind, double value, double value2);

/* ---- the link (swim_board_link.c) ---------------------------------------- */

/* The host's session, its hooks the board's. */
void swim_board_link_init(swim_board *b);
/* What the session's control needs at a pulse: the reference from where
 * the robot is now (the guide's), or the last, when one is due. */
void swim_board_stream(swim_board *b, double t);
/* A byte the board sent, at the host's end (the plant's uart_out). */
void swim_board_to_host(swim_board *b, uint8_t byte);
/* A byte on its way to the board, and one the board sent on its way out
 * (to uart_out), through the link's faults now. */
void swim_board_link_in(swim_board *b, uint8_t byte);
void swim_board_link_out(swim_board *b, uint8_t byte);
/* The bytes whose time has come, delivered (a slow link's). */
void swim_board_link_flush(swim_board *b);
/* The board's report of the cycle that ended (the pulses' cycle count),
 * and what the host saw of it, into b->cycle; a report lost: the cycle
 * stands as the pulses and the truth show it. */
void swim_board_match_report(swim_board *b);
/* A byte damaged as the link and its faults damage it, or -1: lost. */
int swim_board_through_link(swim_board *b, uint8_t byte, int to_board);

/* ---- the pins and the faults (swim_board_pins.c) ------------------------- */

void swim_board_on_oc1a(struct avr_irq_t *irq, uint32_t value, void *param);
/* A cycle ended at t: its truth into b->cycle. */
void swim_board_end_cycle(swim_board *b, double t);
void swim_board_on_adc(struct avr_irq_t *irq, uint32_t value, void *param);
/* The faults due by now. */
void swim_board_faults(swim_board *b, double t);

#endif
