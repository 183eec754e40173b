/* One way of a simulated link: delay, and the ACKs lost. */
#include "swim_link_pipe.h"

#include <math.h>

void swim_link_pipe_init(swim_link_pipe *p, double delay, int acks_to_lose,
                         double control_lost_at)
{
    p->delay = delay;
    p->acks_to_lose = acks_to_lose;
    p->control_lost_at = control_lost_at;
    p->head = p->tail = 0;
    p->n_frame = 0;
    p->dropped = 0;
}

static void enqueue(swim_link_pipe *p, uint8_t byte, double t)
{
    if (p->tail - p->head >= SWIM_PIPE_CAP) {
        p->dropped++; /* a radio's buffer overflows */
        return;
    }
    p->q[p->tail % SWIM_PIPE_CAP].byte = byte;
    p->q[p->tail % SWIM_PIPE_CAP].at = t + p->delay;
    p->tail++;
}

static void release(swim_link_pipe *p, double t)
{
    for (int i = 0; i < p->n_frame; i++)
        enqueue(p, p->frame[i], t);
    p->n_frame = 0;
}

/* A whole frame held: an ACK among the first acks_to_lose is lost, and a
 * frame of control once control is lost. */
static void frame_done(swim_link_pipe *p, double t)
{
    uint8_t len = p->frame[3], type = p->frame[1];
    uint16_t crc = (uint16_t)(p->frame[4 + len] << 8 | p->frame[5 + len]);
    int whole = crc == swim_link_crc(p->frame + 1, (uint8_t)(3 + len));
    int control = type == SWIM_LINK_GAIT || type == SWIM_LINK_REF || type == SWIM_LINK_KEEP;
    if (whole && type == SWIM_LINK_ACK && p->acks_to_lose > 0) {
        p->acks_to_lose--;
        p->n_frame = 0;
    } else if (whole && control && p->control_lost_at >= 0 && t >= p->control_lost_at) {
        p->n_frame = 0;
    } else {
        release(p, t);
    }
}

void swim_link_pipe_push(swim_link_pipe *p, uint8_t byte, double t)
{
    if (p->acks_to_lose <= 0 && p->control_lost_at < 0 && p->n_frame == 0) {
        enqueue(p, byte, t);
        return;
    }
    if (p->n_frame == 0 && byte != SWIM_LINK_START) {
        enqueue(p, byte, t);
        return;
    }
    p->frame[p->n_frame++] = byte;
    if (p->n_frame >= 4 && p->frame[3] > SWIM_LINK_MAX_PAYLOAD)
        release(p, t); /* no frame starts there */
    else if (p->n_frame >= 4 && p->n_frame == 6 + p->frame[3])
        frame_done(p, t);
}

int swim_link_pipe_pop(swim_link_pipe *p, double t, uint8_t *byte)
{
    if (p->head == p->tail || p->q[p->head % SWIM_PIPE_CAP].at > t)
        return 0;
    *byte = p->q[p->head % SWIM_PIPE_CAP].byte;
    p->head++;
    return 1;
}

double swim_link_pipe_next(const swim_link_pipe *p)
{
    return p->head == p->tail ? INFINITY : p->q[p->head % SWIM_PIPE_CAP].at;
}
