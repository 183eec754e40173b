/* What swims a scenario's course: its plant (the full model, or the board
 * in the loop, seen through the simulated sensors of [disturbance]) and,
 * unless the plant decides, the controller of its kind.
 * The plants are a name table (the run kind's plant names it), each made
 * from the scenario by a row of its own, which checks what it loads. */
#ifndef SWIM_RUNNER_H
#define SWIM_RUNNER_H

#include "swim_scenario.h"
#include "swim_sitl.h"

typedef struct {
    swim_plant *plant;
    swim_controller *ctrl;      /* NULL: the plant decides */
} swim_runner;

/* What a run's outputs want to hear of its plant (both may be empty). */
typedef struct {
    swim_observer samples;      /* the trajectory */
    swim_plant_events events;   /* warnings, pulses, frames lost, load */
} swim_runner_hooks;

/* A row of the plant table: its name and how a scenario makes it (cc:
 * the controller's shared parts, the map among them). */
typedef struct {
    const char *name;
    swim_status (*make)(const swim_scenario *sc, const swim_ctrl_config *cc,
                        const swim_runner_hooks *hooks, swim_plant **out, swim_error *err);
} swim_plant_maker;
extern const swim_names swim_plant_makers;

/* The scenario's runner; hooks may be NULL, cc: the controller's shared
 * parts. SWIM_ERR_INVALID with one line in err for what cannot be (a
 * missing firmware, a program for another chip, robot or table, settings a
 * kind refuses), SWIM_ERR_NOMEM. */
swim_status swim_runner_make(const swim_scenario *sc, const swim_ctrl_config *cc,
                             const swim_runner_hooks *hooks, swim_runner *out, swim_error *err);

/* The identity a board program for the scenario must have: its robot and
 * servo, and (check_table) the table [controller] table names, if any. */
swim_status swim_runner_identity(const swim_scenario *sc, uint64_t *identity, int *check_table,
                                 swim_error *err);
void swim_runner_free(swim_runner *r);
/* The program [controller] firmware names: one for the ATmega328P made
 * for the scenario's robot (and table, when it names one); SWIM_ERR_INVALID
 * and the line that says what it is instead (and how to build the right
 * one). */
swim_status swim_run_check_program(const swim_scenario *sc, swim_error *err);

/* The board in the loop's configuration from the scenario (the program,
 * the plant it moves, the servo, the link's damage, the faults; map: the
 * watch's, may be NULL), no identity asked, no hooks. */
void swim_run_board_config(const swim_scenario *sc, const swim_map *map, swim_sitl_config *c);

#endif
