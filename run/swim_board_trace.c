/* A board's plot data, bounded. */
#include "swim_board_trace.h"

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

void swim_board_trace_init(swim_board_trace *t)
{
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
}
