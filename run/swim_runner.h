/* What swims a scenario's course: its plant (the full model, or the board
 * in the loop) and, unless the plant decides, the controller of its kind.
 * The plants are a name table (the run kind's plant names it), each made
 * from the scenario by a row of its own, which checks what it loads. */
#ifndef SWIM_RUNNER_H
#define SWIM_RUNNER_H

#include "swim_scenario.h"

typedef struct {
    swim_plant *plant;
    swim_controller *ctrl;      /* NULL: the plant decides */
} swim_runner;

/* A row of the plant table: its name and how a scenario makes it. */
typedef struct {
    const char *name;
    swim_status (*make)(const swim_scenario *sc, const swim_observer *obs, swim_plant **out,
                        swim_error *err);
} swim_plant_maker;
extern const swim_names swim_plant_makers;

/* The scenario's runner; obs: the trajectory samples (may be NULL), cc:
 * the controller's shared parts. SWIM_ERR_INVALID with one line in err
 * for what cannot be (a missing or bad firmware, settings a kind
 * refuses), SWIM_ERR_NOMEM. */
swim_status swim_runner_make(const swim_scenario *sc, const swim_ctrl_config *cc,
                             const swim_observer *obs, swim_runner *out, swim_error *err);
void swim_runner_free(swim_runner *r);

#endif
