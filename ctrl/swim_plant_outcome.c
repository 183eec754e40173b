/* A plant's first fault and its warnings. */
#include "swim_plant_outcome.h"

#include <stdarg.h>
#include <stdio.h>

void swim_outcome_fail(swim_plant_outcome *o, swim_stop_reason reason, const char *fmt, ...)
{
    if (o->failure[0])
        return; /* the first fault is the one that ended the run */
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(o->failure, sizeof o->failure, fmt, ap);
    va_end(ap);
    o->reason = reason;
    if (o->st == SWIM_OK)
        o->st = SWIM_ERR_IO;
}

void swim_outcome_warn(swim_plant_outcome *o, const char *text)
{
    if (o->n_warnings < SWIM_OUTCOME_WARNINGS)
        snprintf(o->warning[o->n_warnings++], sizeof o->warning[0], "%s", text);
}

const char *swim_outcome_failure(const swim_plant_outcome *o, swim_stop_reason *reason)
{
    *reason = o->failure[0] ? o->reason : SWIM_STOP_FAILED;
    return o->failure[0] ? o->failure : NULL;
}

void swim_outcome_report_warnings(const swim_plant_outcome *o, swim_report *r)
{
    static const char *const keys[SWIM_OUTCOME_WARNINGS] = {"1", "2", "3", "4", "5", "6"};
    if (!o->n_warnings)
        return;
    swim_report_begin(r, "warnings");
    for (int i = 0; i < o->n_warnings; i++)
        swim_report_text(r, keys[i], o->warning[i]);
    swim_report_end(r);
}
