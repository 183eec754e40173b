/* A fleet in one tank (swim fleet): N robots, each its own scenario (the
 * fleet's file with the robot's start pose and its plant's keys), its own
 * plant and controller, swum together in one water a cycle at a time (the
 * robot whose next cycle starts first swims it), on the courses the
 * fleet's guide gives them (planner/swim_fleet_guide.h). The robots'
 * estimates of the current, where they were, are fitted into the fleet's
 * field (model/swim_water_field.h), which is shared back with each
 * robot's controller where its own estimate is far less sure.
 *
 * What the fleet swam is tallied from the plants' truth: the least
 * distance between two robots (their cycle ends, between them in a
 * straight line, sampled every 0.1 s), contacts (centres closer than two
 * [robot] radius), each robot's distance from its slot (while a formation
 * is held, and on station), and the field against the true water (at the
 * robots, after field_memory, and on a grid over the tank at the end). */
#ifndef SWIM_FLEET_H
#define SWIM_FLEET_H

#include <signal.h>

#include "swim_session.h"

typedef struct {
    const char *dir;            /* the outputs' folder (robot1 .. robotN in it); NULL: none */
    const char *map_path;       /* NULL: the cached map */
    const volatile sig_atomic_t *interrupted;   /* the user's stop (may be NULL) */
    swim_voice voice;
    /* swim drive: the robots live, each on its [fleet] port, their poses
     * from one tracker ([tracker] source, each line its [tracker] ids
     * first), each robot swum in a thread of its own (a real robot cannot
     * wait for another's turn), the first to stop for any reason but the
     * course's end stopping them all */
    int live;
    int dry_run;                /* live: connect every robot, say what was found, move none */
} swim_fleet_options;

typedef struct {
    int n;
    int completed;              /* the fleet's course: every waypoint, hold and settling */
    int stopped_on_contact;
    double time_s;
    double separation_m;        /* the separation kept, as resolved */
    double min_separation_m;
    int contacts;
    double formation_error_rms_m, station_error_rms_m;
    double field_rms_robots_m_s, field_rms_grid_m_s; /* NAN: no fit, or not simulated */
    int changes;                /* formation changes */
    double wall_s;
    /* each robot's */
    double crosstrack_rms_m[SWIM_FLEET_MAX], slot_rms_m[SWIM_FLEET_MAX];
    char stop[SWIM_FLEET_MAX][24];
} swim_fleet_result;

/* A live fleet's robots each with a tracker id (ids: [tracker] ids, or
 * 1, 2, ...) and a [fleet] port; SWIM_SESSION_REFUSED, saying why (path:
 * the scenario's), when not. */
swim_session_end swim_fleet_live_robots(const swim_scenario *sc, const char *path,
                                        char (*ids)[SWIM_TRACKER_ID_MAX], char *why,
                                        size_t size);

/* Robot i's scenario (0-based): the fleet's file with its overrides,
 * then the robot's start, its [fleet] port (with_port) and plant keys,
 * and its sensor's seed; a plant key refused is named at its line. */
swim_session_end swim_fleet_robot_scenario(const char *path, const char *const *overrides,
                                           int n_overrides, const swim_scenario *fleet, int i,
                                           int with_port, swim_scenario *sc, char *why,
                                           size_t size);

/* Loads path with the overrides, swims the fleet, writes its outputs
 * (each robot's swim run files in DIR/robotK, the fleet's summary.json,
 * current_field.csv and plot.svg in DIR). On an end other than
 * SWIM_SESSION_OK, why holds the one line. */
swim_session_end swim_fleet_swim(const char *path, const char *const *overrides,
                                 int n_overrides, const swim_fleet_options *o,
                                 swim_fleet_result *out, char *why, size_t why_size);

#endif
