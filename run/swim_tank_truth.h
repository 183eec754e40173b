/* The virtual tank's truth of a session: every cycle the board swam, as
 * the pulses and the model show it, against the course as the drive's
 * loop lays it (the leg of the cycle's start, its reference heading),
 * summed up by the loop's own tally (swim_loop_tally_cycle), so that the
 * tank's figures and a run's are one definition; and the session's
 * summary.json. */
#ifndef SWIM_TANK_TRUTH_H
#define SWIM_TANK_TRUTH_H

#include "swim_report.h"
#include "swim_scenario.h"
#include "swim_tank.h"

typedef struct {
    const swim_scenario *sc;
    swim_route route;
    swim_course course;
    swim_goal goal;
    int done;                   /* the course is finished (a [plan]: none to measure) */
    swim_loop_tally tally;
    swim_loop_result res;       /* the tally's figures */
    double last_t;              /* the last cycle's end */
} swim_tank_truth;

/* A session begins: the course from [initial]. */
void swim_tank_truth_begin(swim_tank_truth *t, const swim_scenario *sc);
/* A cycle the board swam. */
void swim_tank_truth_cycle(swim_tank_truth *t, const swim_plant_cycle *c);
/* The session's summary: how it ended, the true figures, the board's. */
void swim_tank_truth_report(swim_tank_truth *t, const swim_tank_config *c,
                            const swim_tank_result *r, swim_report *rep);

#endif
