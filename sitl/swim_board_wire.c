/* The wire the board's UART speaks on: each byte through the link's damage
 * (link_corruption, [faults] cuts and bursts) and its pipe (a slow radio's
 * delay, ACKs lost, the host's control lost), delivered at its time: to
 * the board's UART, or to the listener at the far end. */
#include "swim_board_state.h"

/* A byte damaged as the link and its faults damage it, or -1: lost. */
static int through_link(swim_board *b, uint8_t byte, int to_board)
{
    const swim_faults *f = &b->cfg.faults;
    double t = swim_board_time(b);
    int cut = f->link_cut == SWIM_CUT_BOTH || (f->link_cut == SWIM_CUT_TO_BOARD) == to_board;
    if (cut && swim_faults_during(t, f->link_cut_at, f->link_cut_for))
        return -1;
    int burst = swim_faults_during(t, f->link_burst_at, f->link_burst_for);
    if (burst || (b->cfg.link_corruption > 0 &&
                  swim_rng_uniform(&b->damage) < b->cfg.link_corruption))
        return (uint8_t)(byte ^ (1u << (swim_rng_next(&b->damage) % 8)));
    return byte;
}

void swim_board_wire_flush(swim_board *b)
{
    double t = swim_board_time(b);
    uint8_t byte;
    while (swim_link_pipe_pop(&b->to_board, t, &byte)) {
        avr_raise_irq(b->uart_in, byte);
        if (b->listener.heard)
            b->listener.heard(b->listener.user, byte);
    }
    while (swim_link_pipe_pop(&b->to_host, t, &byte))
        b->listener.byte_out(b->listener.user, byte);
}

void swim_board_wire_in(swim_board *b, uint8_t value)
{
    int byte = through_link(b, value, 1);
    if (byte >= 0)
        swim_link_pipe_push(&b->to_board, (uint8_t)byte, swim_board_time(b));
    swim_board_wire_flush(b);
}

void swim_board_on_uart(struct avr_irq_t *irq, uint32_t value, void *param)
{
    (void)irq;
    swim_board *b = param;
    int byte = through_link(b, (uint8_t)value, 0);
    if (byte >= 0)
        swim_link_pipe_push(&b->to_host, (uint8_t)byte, swim_board_time(b));
    swim_board_wire_flush(b);
}
