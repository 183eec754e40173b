/* The host's end of the board in the loop's wire, a listener of the
 * board's core (swim_board.h): the host's one session
 * (host/swim_board_session.h) on the bytes that come out, the servo
 * calibration each HELLO gives the core, every cycle the core's pulses
 * end matched with the board's report of it, and the watch on what the
 * board says it swims against what its pins show. */
#ifndef SWIM_BOARD_HOST_H
#define SWIM_BOARD_HOST_H

#include "swim_board.h"
#include "swim_board_session.h"

typedef struct {
    const swim_sitl_config *cfg;
    swim_board *board;
    swim_plant_outcome *out;        /* the plant's */
    swim_board_session session;
    const swim_plant_guide *guide;  /* where the reference streamed comes from */
    swim_link_cycle report;         /* the board's last CYCLE, until matched */
    int fresh;                      /* not yet matched to a cycle */
    /* the last cycle the pulses ended, as the host has it */
    swim_board_cycle ended;
    int cycle_ended;                /* and not yet taken (swim_board_host_take) */
    double cycle_ref;               /* the reference the running cycle was decided on */
    swim_board_watch watch;
    long k;
    double err_sq;                  /* of the board's cycle means against the true ones */
    long err_n;
} swim_board_host;

/* The session's settings from cfg (which outlives h), its faults into out. */
void swim_board_host_init(swim_board_host *h, const swim_sitl_config *cfg,
                          swim_plant_outcome *out);
/* The listener the core is made with (user: h). */
swim_board_listener swim_board_host_listener(swim_board_host *h);
/* The core it speaks to, once made. */
void swim_board_host_attach(swim_board_host *h, swim_board *b);

/* The board's report of the last cycle the pulses ended has come. */
int swim_board_host_reported(const swim_board_host *h);
/* That cycle with what the host saw of it (its report's mean, gait and
 * status, the watch's verdict; a report lost: the cycle stands as the
 * pulses and the truth show it, marked lost); sensor_error is the one the
 * board read the cycle with. */
swim_plant_cycle swim_board_host_take(swim_board_host *h, double sensor_error);

/* The board's cycle means against the truth, RMS (rad). */
double swim_board_host_mean_error(const swim_board_host *h);

#endif
