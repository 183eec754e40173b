/* How a plant's run is going: the first fault, which ends it (its status,
 * its stop reason and its line; later faults are consequences and are
 * dropped), and the warnings it gave on the way. The board in the loop,
 * the virtual tank's board and the live robot each keep one, so that the
 * rule "the first fault is the one that ended the run" is written once. */
#ifndef SWIM_PLANT_OUTCOME_H
#define SWIM_PLANT_OUTCOME_H

#include "swim_plant.h"

#define SWIM_OUTCOME_WARNINGS 6

typedef struct {
    swim_status st;             /* SWIM_OK until the run fails */
    swim_stop_reason reason;    /* of the first fault */
    char failure[400];          /* its line ("" when only a status said it) */
    int refused;                /* the first fault is a refusal: the board's program is not
                                 * the scenario's (another version, robot or table) */
    char warning[SWIM_OUTCOME_WARNINGS][300];
    int n_warnings;
} swim_plant_outcome;

/* A fault: kept when it is the first (st becomes SWIM_ERR_IO unless a
 * status came first). */
void swim_outcome_fail(swim_plant_outcome *o, swim_stop_reason reason, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
/* A warning's line, kept for the report (the first SWIM_OUTCOME_WARNINGS). */
void swim_outcome_warn(swim_plant_outcome *o, const char *text);
/* The plant table's failure: the line and its reason (failed when none). */
const char *swim_outcome_failure(const swim_plant_outcome *o, swim_stop_reason *reason);
/* "warnings": {"1": ..., ...} into the report, when there are any. */
void swim_outcome_report_warnings(const swim_plant_outcome *o, swim_report *r);

#endif
