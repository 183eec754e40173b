/* The live robot, a plant of the closed loop (swim_plant.h): its board on
 * a serial port (link v4: host/swim_host_link.h) and its poses from a
 * tracker (swim_pose_feed.h), on the drive's clock (wall time, or a
 * multiple of it for a virtual tank run faster).
 *
 *   gait mode       the host's controller decides. At each cycle's start
 *                   (swim_plant_live): as soon as the board has reported
 *                   the cycle before and the tracker has the robot at that
 *                   boundary, the gait of the cycle that has begun, as
 *                   GAIT now, which the board takes in the cycle's first
 *                   grace ticks (its HELLO says how many); a cycle ahead
 *                   (swim_plant_live_ahead, lead 1, for a link or tracker
 *                   too slow for that): the gait of the cycle after the
 *                   running one, before the board's next boundary. A GAIT
 *                   that comes too late is a deadline miss: the board
 *                   swims the last gait again;
 *   reference mode  (swim_plant_live_board, decides) the board's table
 *                   steers to the REF the host streams from the course at
 *                   the robot's tracked position.
 *
 * A cycle ends when the board reports it (its CYCLE frame); the position
 * at that boundary comes from the poses around it, the cycle-mean heading
 * from the board's report or the tracker's theta ([drive] heading).
 * Safety (the host's session, swim_board_session.h, and the robot's own):
 * no pose for [tracker] timeout ends the run tracker_lost; poses the robot
 * cannot have swum (too fast, a theta that spins) tracker_implausible; a
 * pose outside [tank] out_of_bounds (a start outside it moves nothing); a
 * signal (the caller's flag) interrupted; a dead link, a board that
 * swims no cycle or says it stopped, link_lost; a cycle still running 2 s
 * after [run] max_time is cut there (max_time). Each ends with STOP,
 * repeated until the board acknowledges it or [drive] stop_wait has
 * passed; so does freeing a robot that was not stopped, and a crash of
 * the process once swim_live_guard_crashes has been called. */
#ifndef SWIM_LIVE_ROBOT_H
#define SWIM_LIVE_ROBOT_H

#include <signal.h>

#include "swim_drive_settings.h"
#include "swim_host_link.h"
#include "swim_map.h"
#include "swim_plant.h"
#include "swim_pose_feed.h"

typedef struct {
    swim_link_settings link;
    swim_drive_settings drive;
    swim_tracker_settings tracker;
    swim_tank_settings tank;
    swim_host_link_settings host;       /* the identity asked for, the link's timeouts */
    double reference_interval;          /* reference mode: s between two REF frames */
    double longest_cycle;               /* reference mode: s of the table's slowest cycle */
    double max_time;                    /* s: [run] max_time */
    double start_heading;               /* rad: the start's, when the tracker gives no theta */
    const volatile sig_atomic_t *interrupted; /* nonzero: the user stopped it (may be NULL) */
    swim_plant_events events;           /* warnings */
    swim_observer samples;              /* the trajectory, one sample a pose */
    swim_pose_hooks poses;              /* every pose, as the tracker gave it onto the tank */
} swim_live_config;

extern const swim_plant_type swim_plant_live, swim_plant_live_ahead, swim_plant_live_board;

/* What connecting found, for --dry-run and the summary. */
typedef struct {
    swim_link_hello hello;
    const char *backend, *backend_why, *description;
    swim_pose start;                    /* where the tracker has the robot, at rest */
    int start_has_theta;
    double rest_noise;                  /* m: the tracker's noise on a position, at rest (NAN:
                                         * fewer than two poses) */
    swim_decide_timing decide;          /* gait mode: at_start or ahead, as chosen */
    const char *decide_why;             /* why, when decide = auto chose ("" otherwise) */
} swim_live_found;

/* Opens the tracker (a port another program listens on is refused before
 * the board is touched), then the serial port, waits for the board's
 * HELLO (its version and identity checked) and the tracker's first pose
 * (its stamps checked against the host's clock when they are Unix time).
 * SWIM_ERR_INVALID and why for what is the user's to fix (a board made
 * for another robot, table or link version, a tracker's port in use, a
 * clock that cannot be Unix time), SWIM_ERR_IO for a port that does not
 * open, a board that says nothing, a silent tracker, or a signal; *out is
 * the plant, unstarted, with found filled. */
swim_status swim_live_connect(const swim_live_config *cfg, swim_plant **out,
                               swim_live_found *found, char *why, size_t why_size);

/* The start measured again from the last second of poses, where a line
 * through them is now: for a fleet's robot that waited while the others
 * connected (the water may have moved it, and may move it still). A no-op
 * for any other plant. */
void swim_live_rest_again(swim_plant *plant);

/* What connecting found, for a plant swim_live_connect made (NULL for
 * any other plant). */
const swim_live_found *swim_live_found_of(const swim_plant *plant);

/* The tracker's figures so far, for a plant swim_live_connect made (0
 * for any other plant). */
int swim_live_pose_stats(const swim_plant *plant, swim_pose_stats *out);

/* --dry-run: the tracker's rate and latency over listen s (nothing moves). */
void swim_live_listen(swim_plant *robot, double listen, swim_pose_stats *out);

/* From now on a crash of the process (SIGABRT, SIGSEGV, SIGBUS, SIGFPE,
 * SIGILL) writes STOP to the connected robot's port before it dies. */
void swim_live_guard_crashes(void);

#endif
