/* One way of a simulated board's link, after its damage ([faults],
 * link_corruption): the bytes late by link_delay (a slow radio), whole ACK
 * frames lost (acks_lost, on the way to the host), so that the host's STOP
 * must be repeated, and from control_lost_at on the host's frames of
 * control lost (GAIT, REF, KEEP; its HELLO asks and STOPs pass: a host
 * whose loop has died while its link still asks). With none, a byte goes
 * through at once. */
#ifndef SWIM_LINK_PIPE_H
#define SWIM_LINK_PIPE_H

#include <stdint.h>

#include "swim_link.h"

#define SWIM_PIPE_CAP 4096 /* bytes in flight: a second of a busy 57600-baud link */

typedef struct {
    double delay;               /* s */
    int acks_to_lose;
    double control_lost_at;     /* s (< 0: never) */
    struct {
        uint8_t byte;
        double at;              /* when it arrives */
    } q[SWIM_PIPE_CAP];
    long head, tail;
    uint8_t frame[SWIM_LINK_MAX_FRAME]; /* a frame held until it is known whole (the ACK gate) */
    int n_frame;
    double frame_at;
    long dropped;               /* bytes that found the pipe full */
} swim_link_pipe;

void swim_link_pipe_init(swim_link_pipe *p, double delay, int acks_to_lose,
                         double control_lost_at);
/* A byte sent at t. */
void swim_link_pipe_push(swim_link_pipe *p, uint8_t byte, double t);
/* The next byte arrived by t: 1 and *byte, or 0. */
int swim_link_pipe_pop(swim_link_pipe *p, double t, uint8_t *byte);
/* When the next byte arrives (INFINITY: none in flight). */
double swim_link_pipe_next(const swim_link_pipe *p);

#endif
