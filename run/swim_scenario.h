/* A scenario: the typed contents of a scenario file after overrides, every
 * value checked, assembled from the parts' own sections (swim_section.h):
 * each part exports the keys of the settings it owns (the model [robot],
 * [servo], [gait], [sim], [initial], [map] and the water of
 * [disturbance]; the planner [waypoints] and [plan]; the controller kinds
 * their keys of [controller] and [estimator]; the loop [run], the sensors
 * the rest of [disturbance], the host's session [controller] reference_hz;
 * the board [faults] and link_corruption; the drive [link], [drive],
 * [tracker] and [tank]; the virtual tank its [tracker] keys), and the
 * reader hands each entry to them. What no one part can check (a gait
 * against the servo, a map against it, a course's waypoints against its
 * start, the trajectory's size) is checked here, named at the key given
 * last. docs/scenarios.md; `swim help keys` lists every key. */
#ifndef SWIM_SCENARIO_H
#define SWIM_SCENARIO_H

#include "swim_board_session.h"
#include "swim_drive_settings.h"
#include "swim_faults.h"
#include "swim_formation.h"
#include "swim_ini.h"
#include "swim_loop.h"
#include "swim_number.h"
#include "swim_plan.h"
#include "swim_plant_sensed.h"
#include "swim_route.h"
#include "swim_section.h"
#include "swim_tank_settings.h"

/* What [controller] kind names: a controller on the full model, or a
 * plant whose own program decides (firmware: the board in the loop). */
typedef struct {
    const char *name;
    const swim_controller_type *controller;     /* NULL: the plant decides */
    const char *plant;                          /* "model" or "board" */
} swim_run_kind;
extern const swim_names swim_run_kinds;

#define SWIM_SCENARIO_GIVEN 160

typedef struct {
    char path[1024];
    char preset[32];
    swim_robot robot;
    swim_servo servo;
    swim_gait_keys gait_keys;       /* [gait] as given */
    swim_gait gait;                 /* and the gait it makes */
    int gait_given;                 /* the file has a [gait] section */
    swim_sim_settings sim;          /* [sim], and the water of [disturbance] */
    swim_pose initial;
    swim_map_grid map_grid;         /* [map] */
    swim_steady_settings steady;    /* [map] solver settings */

    /* closed loop: [controller], [waypoints], [plan], [plant], [disturbance], [run] */
    const swim_run_kind *kind;
    const swim_controller_type *controller;     /* kind's; NULL when the board decides */
    swim_ctrl_settings ctrl;                    /* every kind's, [controller] and [estimator] */
    char table_path[1024];          /* relative to the scenario's folder when the file gives it */
    char firmware_path[1024];       /* kind = firmware: the ELF, likewise */
    /* where the scenario named them ("file:line" or "-s controller.table"),
     * for an error about the file they name; the scenario's path if unnamed */
    char table_where[SWIM_ORIGIN_MAX], firmware_where[SWIM_ORIGIN_MAX];
    swim_link_damage damage;        /* kind = firmware: the link's bytes damaged */
    swim_host_settings host;        /* the host's reference stream */
    swim_waypoints waypoints;       /* [waypoints] */
    swim_plan plan;                 /* [plan]: primitives instead of waypoints */
    swim_robot plant_keys;          /* [plant] as given (the keys it names over [robot]) */
    swim_robot plant;               /* the simulated robot: [robot] + [plant] */
    int plant_differs;
    swim_robot_changes plant_changes; /* [plant] change: its keys that step in time */
    swim_loop_settings run;         /* [run] */
    swim_sensor_settings sensor;    /* the simulated sensors of [disturbance] */
    swim_faults faults;             /* [faults]: what happens to the board in the loop */

    /* a live robot (swim drive) and the virtual tank (swim tank) */
    swim_link_settings link;        /* [link] */
    swim_drive_settings drive;      /* [drive] */
    swim_tracker_settings tracker;  /* [tracker]: the drive's */
    swim_tank_tracker tank_tracker; /* [tracker]: the virtual tank's */
    swim_tank_settings tank;        /* [tank]: the geofence */

    /* a fleet (swim fleet): [fleet] and every [formation NAME] */
    swim_fleet_settings fleet;

    /* the keys the file and the overrides gave, "section.key", each once */
    char given[SWIM_SCENARIO_GIVEN][48];
    int n_given;
} swim_scenario;

/* The keys the scenario gives in section (only those of the table keys,
 * or only key, when not NULL), listed in buf ("a, b"); their count. */
int swim_scenario_given(const swim_scenario *sc, const char *section,
                        const swim_key_table *keys, const char *key, char *buf, size_t size);

/* The settings of a controller kind, as the scenario gives them. */
const void *swim_scenario_ctrl_settings(const swim_scenario *sc, const swim_controller_type *t);
/* kind = mpc's (export tabulates its decisions whatever the kind). */
const swim_ctrl_mpc_settings *swim_scenario_mpc(const swim_scenario *sc);
/* The robot its map is identified for: [robot]'s, or the plant's for the
 * oracle (kind = mpc with [estimator] truth = true). */
const swim_robot *swim_scenario_map_robot(const swim_scenario *sc);

/* Reads path, applies the overrides ("section.key=value") in order, checks
 * everything. On failure err holds one line naming file:line (or the -s
 * override), section and key. */
swim_status swim_scenario_load(const char *path, const char *const *overrides,
                               int n_overrides, swim_scenario *sc,
                               swim_error *err);

/* The same from entries already read (tests, fuzzing). */
swim_status swim_scenario_from_ini(const swim_ini *ini, swim_scenario *sc,
                                   swim_error *err);

/* Keys that may appear more than once (gait.segment, waypoints.wp, plan.step,
 * disturbance.current_change: the parts say). */
int swim_scenario_key_repeatable(const char *section, const char *key);

/* Every key a scenario may hold (of one section, or all for NULL), in the
 * sections' order, at most max; the count, or -1 out of memory. */
int swim_scenario_key_docs(const char *section, swim_key_doc *out, int max);
/* 1 when a scenario may have the section. */
int swim_scenario_section_known(const char *section);

#endif
