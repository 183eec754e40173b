/* summary.json of `swim run`, written with cJSON (docs/closed-loop.md): the
 * loop's figures, then what the controller kind and the plant report of
 * themselves (swim_report.h). */
#ifndef SWIM_SUMMARY_H
#define SWIM_SUMMARY_H

#include <stdio.h>

#include "swim_ini.h"
#include "swim_report.h"

typedef struct {
    const char *scenario, *controller, *error;  /* error: NULL if none */
    const char *plant;              /* model, board */
    const char *stop_reason;        /* completed, max_time, no_progress, failed */
    double heading_error_rms_deg, heading_error_max_deg, heading_error_rms_settled_deg;
    double crosstrack_rms_m;
    double course_error_rms_deg;    /* the course over ground from the reference (NAN: none) */
    double crab_angle_mean_deg;     /* the heading less the course over ground, mean */
    int waypoints_reached, waypoints_total, completed;
    double waypoint_miss_max_m;     /* worst closest approach of a reached waypoint */
    int plan_steps_done, plan_steps_total;  /* a [plan] instead of waypoints */
    double time_s;
    int cycles;
    double nominal_time_s;          /* the polyline at the map's still-water top speed */
    double lower_bound_time_s;      /* no run can be faster (README) */
    const swim_report *controller_report;   /* may be NULL */
    const swim_report *plant_report;        /* may be NULL */
    double wall_s;
    long max_rss_kb;        /* peak resident memory of the process */
} swim_run_summary;

/* A report's figures into the JSON object o (groups as objects). */
void swim_summary_add_report(void *cjson_object, const swim_report *r);

/* A report alone as a JSON object to f, with the version first (the
 * virtual tank's summary). */
swim_status swim_summary_write_report(FILE *f, const char *path, const swim_report *r,
                                      swim_error *err);

/* The summary as JSON to f (an output of the run's, committed with the
 * others); path names it in messages. */
swim_status swim_summary_write(FILE *f, const char *path, const swim_run_summary *s,
                               swim_error *err);

#endif
