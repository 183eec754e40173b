/* A board's plot data, bounded. */
#include "swim_board_trace.h"

#include <math.h>
#include <string.h>

static void series_init(swim_board_series *s)
{
    s->n = 0;
    s->stride = 1;
    s->seen = 0;
}

static void series_add(swim_board_series *s, double t, double v)
{
    if (s->seen++ % s->stride != 0)
        return;
    if (s->n == SWIM_BOARD_TRACE_CAP) {
        for (int i = 0; i < SWIM_BOARD_TRACE_CAP / 2; i++)
            s->p[i] = s->p[2 * i];
        s->n = SWIM_BOARD_TRACE_CAP / 2;
        s->stride *= 2;
        if ((s->seen - 1) % s->stride != 0)
            return;
    }
    s->p[s->n++] = (swim_board_point){t, v};
}

/* A point into a window (the oldest goes when it is full). */
static void window_add(swim_board_window *w, double t, double v)
{
    if (w->n == SWIM_BOARD_WINDOW_CAP) {
        memmove(w->p, w->p + 1, sizeof(swim_board_point) * (SWIM_BOARD_WINDOW_CAP - 1));
        w->n--;
    }
    w->p[w->n++] = (swim_board_point){t, v};
}

void swim_board_trace_init(swim_board_trace *t)
{
    t->win.cmd.n = t->win.servo.n = t->win.shown_cmd.n = t->win.shown_servo.n = 0;
    t->win.shown_from = 0;
    t->win.shown_to = -1;
    t->win.shown_turn = -1;
    t->win.cycles = 0;
    series_init(&t->phi);
    series_init(&t->load);
    series_init(&t->rejected);
    series_init(&t->lost);
    t->any = 0;
}

void swim_board_trace_add(swim_board_trace *t, const swim_plant_event *e)
{
    swim_board_series *s = e->kind == SWIM_EVENT_PULSE            ? &t->phi
                           : e->kind == SWIM_EVENT_LOAD           ? &t->load
                           : e->kind == SWIM_EVENT_FRAME_REJECTED ? &t->rejected
                           : e->kind == SWIM_EVENT_FRAME_LOST     ? &t->lost
                                                                  : NULL;
    if (!s)
        return;
    t->any = 1;
    series_add(s, e->t, e->kind == SWIM_EVENT_PULSE ? e->value2 : e->value);
    if (e->kind == SWIM_EVENT_PULSE)
        window_add(&t->win.cmd, e->t, e->value2);
}

void swim_board_trace_servo(swim_board_trace *t, double time, double phi)
{
    window_add(&t->win.servo, time, phi);
}

/* Drops the points before from. */
static void window_drop(swim_board_window *w, double from)
{
    int k = 0;
    while (k < w->n && w->p[k].t < from)
        k++;
    memmove(w->p, w->p + k, sizeof(swim_board_point) * (size_t)(w->n - k));
    w->n -= k;
}

void swim_board_trace_cycle(swim_board_trace *t, double t_end, double omega1, double omega2)
{
    swim_board_windows *w = &t->win;
    enum { N = SWIM_BOARD_WINDOW_CYCLES };
    /* ends[c % N]: the end of cycle c, for the last N cycles */
    double from = w->cycles >= N ? w->ends[w->cycles % N] : 0;
    double turn = omega1 + omega2 > 0 ? fabs(omega1 - omega2) / (omega1 + omega2) : 0;
    if (turn > w->shown_turn && w->cmd.n > 0) {
        w->shown_cmd = w->cmd;
        w->shown_servo = w->servo;
        w->shown_from = from;
        w->shown_to = t_end;
        w->shown_turn = turn;
        w->shown_omega1 = omega1;
        w->shown_omega2 = omega2;
    }
    w->ends[w->cycles % N] = t_end;
    w->cycles++;
    /* what the next window needs: from the end of its first cycle's predecessor */
    double keep = w->cycles >= N ? w->ends[w->cycles % N] : 0;
    window_drop(&w->cmd, keep);
    window_drop(&w->servo, keep);
}
