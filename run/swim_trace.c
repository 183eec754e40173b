/* A bounded, evenly thinned copy of a run's samples for plotting. */
#include "swim_trace.h"

#include <string.h>

void swim_trace_init(swim_trace *t)
{
    t->n = 0;
    t->stride = 1;
    t->seen = 0;
    t->has_last = 0;
}

void swim_trace_add(swim_trace *t, const swim_sample *s)
{
    t->last = *s;
    t->has_last = 1;
    if (t->seen++ % t->stride != 0)
        return;
    if (t->n == SWIM_TRACE_CAP) {
        for (int i = 0; i < SWIM_TRACE_CAP / 2; i++)
            t->s[i] = t->s[2 * i];
        t->n = SWIM_TRACE_CAP / 2;
        t->stride *= 2;
        if ((t->seen - 1) % t->stride != 0)
            return;
    }
    t->s[t->n++] = *s;
}

int swim_trace_column(const swim_trace *t, size_t off, double *out)
{
    int k = 0;
    for (int i = 0; i < t->n; i++)
        memcpy(&out[k++], (const char *)&t->s[i] + off, sizeof(double));
    if (t->has_last && (t->n == 0 || t->s[t->n - 1].t != t->last.t))
        memcpy(&out[k++], (const char *)&t->last + off, sizeof(double));
    return k;
}
