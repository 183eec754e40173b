/* What swims a scenario's course: its plant (the full model or the board
 * in the loop, seen through the simulated sensors of [disturbance]; or a
 * live robot, seen as it is) and, unless the plant decides, the
 * controller. The plants are a name table (the run kind's plant names
 * one, swim drive the robot), each made from the scenario by a row of its
 * own, which checks what it loads. */
#ifndef SWIM_RUNNER_H
#define SWIM_RUNNER_H

#include <signal.h>

#include "swim_live_robot.h"
#include "swim_scenario.h"
#include "swim_sitl.h"

typedef struct {
    swim_plant *plant;
    swim_controller *ctrl;      /* NULL: the plant decides */
} swim_runner;

/* What a run's outputs want to hear of its plant (any may be empty). */
typedef struct {
    swim_observer samples;      /* the trajectory */
    swim_plant_events events;   /* warnings, pulses, frames lost, load */
    const volatile sig_atomic_t *interrupted; /* a live robot's stop: nonzero, the user's */
} swim_runner_hooks;

/* A row of the plant table: its name, how a scenario makes it (cc: the
 * controller's shared parts, the map among them), and its controller. */
typedef struct {
    const char *name;
    swim_status (*make)(const swim_scenario *sc, const swim_ctrl_config *cc,
                        const swim_runner_hooks *hooks, swim_plant **out, swim_error *err);
    /* the controller it swims with (NULL: the run kind's, none when the
     * plant decides) */
    swim_status (*controller)(const swim_scenario *sc, const swim_ctrl_config *cc,
                              swim_controller **out, swim_error *err);
    int simulated;              /* seen through the simulated sensors of [disturbance] */
} swim_plant_maker;
extern const swim_names swim_plant_makers;

/* The row called plant, or the run kind's when plant is NULL (NULL: no
 * such row). */
const swim_plant_maker *swim_runner_maker(const swim_scenario *sc, const char *plant);

/* The scenario's runner on the plant maker m (swim_runner_maker); hooks
 * may be NULL, cc: the controller's shared parts. SWIM_ERR_INVALID with
 * one line in err for what cannot be (a missing firmware, a program for
 * another chip, robot or table, settings a kind refuses, a board made for
 * another robot), SWIM_ERR_IO for a live robot that could not be reached,
 * SWIM_ERR_NOMEM. */
swim_status swim_runner_make(const swim_scenario *sc, const swim_plant_maker *m,
                             const swim_ctrl_config *cc, const swim_runner_hooks *hooks,
                             swim_runner *out, swim_error *err);

/* A live robot's configuration: [link], [drive], [tracker], [tank], the
 * identity its board must have (the scenario's robot and servo, and its
 * table when [controller] table names one), the reference stream, the
 * start heading ([initial], for a tracker without theta). SWIM_ERR_INVALID
 * and err for what is missing ([link] port, [tracker] source) or wrong (a
 * table). */
swim_status swim_run_live_config(const swim_scenario *sc, swim_live_config *c,
                                 swim_error *err);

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
