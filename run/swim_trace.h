/* A bounded, evenly thinned copy of a run's samples for plotting: when
 * full it drops every other sample and keeps every 2nd one from then on,
 * so a long run costs fixed memory and still spans the whole time range. */
#ifndef SWIM_TRACE_H
#define SWIM_TRACE_H

#include "swim_sim.h"

#define SWIM_TRACE_CAP 8192

typedef struct {
    swim_sample s[SWIM_TRACE_CAP];
    int n;
    long stride, seen;
    swim_sample last;       /* always kept: the final row */
    int has_last;
} swim_trace;

void swim_trace_init(swim_trace *t);
void swim_trace_add(swim_trace *t, const swim_sample *s);
/* Copies component offsetof(swim_sample, field) of every kept sample
 * (including the last) into out; returns the count. */
int swim_trace_column(const swim_trace *t, size_t field_offset, double *out);

#endif
