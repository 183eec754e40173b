/* The live robot's state, shared by its files: the plant and its
 * connection (swim_live_robot.c), and its I/O, safety and measurements
 * (swim_live_robot_io.c). */
#ifndef SWIM_LIVE_ROBOT_STATE_H
#define SWIM_LIVE_ROBOT_STATE_H

#include <sys/resource.h>

#include "swim_board_session.h"
#include "swim_clock.h"
#include "swim_live_robot.h"
#include "swim_serial.h"

typedef struct {
    swim_live_config cfg;
    swim_clock clock;
    swim_serial *port;
    swim_pose_feed *feed;
    swim_board_session session;     /* the host's, on the port */
    swim_plant_outcome out;         /* the first fault, the warnings */
    swim_live_found found;
    char board_id[64];              /* its identity as text, for the report */
    char timing_why[200];           /* why gait mode decides as it does (decide = auto) */
    double t0;                      /* the clock when the swim started */
    const swim_plant_guide *guide;
    /* the board's cycles */
    swim_link_cycle report;         /* its last CYCLE, and when its cycle ended */
    int fresh;
    int measured;                   /* a cycle was measured (the first tells the tracker's noise) */
    double last_heading;            /* the last cycle's, unwrapped (cycles.csv's branch) */
    double report_at;
    uint16_t expect;                /* the count of the cycle awaited */
    double last_boundary;           /* the clock at the last boundary (the start, first) */
    long late_at_start;             /* the board's late count when the swim began */
    /* the deadlines of gait mode, as the host sees them */
    double *margin;
    long n_margin, cap_margin;
    /* how it ended */
    double interrupted_unix, wall0;
    struct rusage ru0;
    double cpu_share, wall;
} swim_live_robot;

/* ---- swim_live_robot_io.c ----------------------------------------------------- */

void swim_live_fail(swim_live_robot *r, swim_stop_reason reason, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
/* The host's session on the port, its hooks the robot's. */
void swim_live_session_init(swim_live_robot *r);
/* Runs the port and the tracker until done(r), or the clock reaches
 * until; SWIM_ERR_IO when a fault ends the run (while stopping, only the
 * port and the tracker are served). */
swim_status swim_live_pump(swim_live_robot *r, int (*done)(const swim_live_robot *r), double until);
/* The pose hook the feed calls: what cannot be right, the fence, the
 * trajectory, the user's. */
void swim_live_on_pose(void *user, const swim_pose_sample *p);
/* 1 when (x, y) is inside the [tank] fence. */
int swim_live_in_fence(const swim_live_robot *r, double x, double y);

#endif
