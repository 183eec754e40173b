/* summary.json of `swim run`, written with cJSON (README "swim run"). */
#ifndef SWIM_SUMMARY_H
#define SWIM_SUMMARY_H

#include <stdio.h>

#include "swim_estimator.h"
#include "swim_ini.h"
#include "swim_mpc.h"

typedef struct {
    const char *scenario, *controller, *algorithm, *error;  /* error: NULL if none */
    const char *stop_reason;        /* completed, max_time, no_progress, failed */
    double heading_error_rms_deg, heading_error_max_deg, heading_error_rms_settled_deg;
    double crosstrack_rms_m;
    int waypoints_reached, waypoints_total, completed;
    double waypoint_miss_max_m;     /* worst closest approach of a reached waypoint */
    int plan_steps_done, plan_steps_total;  /* a [plan] instead of waypoints */
    double time_s;
    int cycles;
    double nominal_time_s;          /* the polyline at the map's still-water top speed */
    double lower_bound_time_s;      /* no run can be faster (README) */
    double solve_us_median, solve_us_max;
    long fallbacks, rescued;
    const long *nlopt_results;      /* [SWIM_MPC_RESULT_SLOTS], or NULL (no NLopt) */
    const swim_estimate *estimate;  /* the estimator's last, or NULL */
    double wall_s;
    long max_rss_kb;        /* peak resident memory of the process */
    /* kind = firmware: what the board did */
    int firmware;
    unsigned long long firmware_cycles;
    long firmware_ticks, firmware_pulses, frames_sent, frames_received, frames_rejected,
        board_frames_rejected;
    double firmware_mean_error_rms;     /* rad: the board's cycle means, as measured */
    unsigned long firmware_max_tick_cycles, firmware_tick_budget_cycles;
} swim_run_summary;

/* The summary as JSON to f (an output of the run's, committed with the
 * others); path names it in messages. */
swim_status swim_summary_write(FILE *f, const char *path, const swim_run_summary *s,
                               swim_error *err);

#endif
