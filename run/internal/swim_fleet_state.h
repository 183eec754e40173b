/* A fleet's run, shared by its files: the robots and the stepping
 * (swim_fleet.c), the tallies from the plants' truth (swim_fleet_tally.c),
 * the outputs (swim_fleet_out.c). */
#ifndef SWIM_FLEET_STATE_H
#define SWIM_FLEET_STATE_H

#include <pthread.h>

#include "swim_fleet.h"
#include "swim_fleet_guide.h"
#include "swim_tracker_demux.h"
#include "swim_water_field.h"

typedef struct {
    double t, x, y;         /* a cycle's end, the truth */
} swim_fleet_point;

typedef struct swim_fleet_run swim_fleet_run;

/* A point of the field's grid: the estimate, the truth (NAN live), the
 * estimate's sigma per axis. */
typedef struct {
    double x, y, cx, cy, tx, ty, sigma;
} swim_fleet_grid_point;

typedef struct {
    swim_fleet_run *F;
    int i;
    swim_scenario *sc;
    swim_session *s;
    swim_course course;
    char dir[1100];             /* its outputs' folder */
    int begun, active;
    int finished;               /* live: its thread swam and finished it */
    swim_session_end end;       /* live: how */
    pthread_t thread;
    swim_fleet_point *path;     /* every cycle's end */
    long n_path, cap_path;
    double x, y;                /* the truth at the last cycle's end (the start at first) */
    double next_sample;         /* s: the next estimate given to the field */
    long changes_seen;          /* the changes of the current its estimator saw */
    double changed_at;          /* s: the last of them (-INFINITY: none) */
    double slot_sum2, lateral_sum2;
    long slot_n;
} swim_fleet_robot;

struct swim_fleet_run {
    const swim_fleet_options *o;
    swim_scenario *sc0;
    int n;
    swim_fleet_robot *r;
    swim_fleet_guide *guide;
    swim_water_field field;
    int field_ready;
    double next_fit;
    double sep, contact;        /* m: kept, and two radii */
    int stop, oom;
    /* live */
    pthread_mutex_t lock;       /* the guide, the field and the tallies, between threads */
    volatile sig_atomic_t halt; /* every robot's stop: one stopped, or the user */
    pthread_cond_t done;        /* a robot's thread ended (n_done of them, under lock) */
    int n_done;
    swim_tracker_demux *demux;
    swim_tracker_settings *feeds; /* each robot's poses, from the demux */
    double form_sum2, station_sum2, field_sum2;
    long form_n, station_n, field_n;
    swim_fleet_result *res;
    /* the outputs' figures */
    double *sep_t, *sep_d;      /* the least distance over time */
    long n_sep;
    swim_fleet_grid_point *grid; /* the field over the tank at the end */
    long n_grid;
    double grid_h;              /* m between its points */
};

/* The least separation over time and the contacts, from the robots'
 * paths; SWIM_ERR_NOMEM. */
swim_status swim_fleet_tally_separation(swim_fleet_run *F);
/* The field and the true water on a grid over the tank at the end, once
 * (its spacing field_spacing, or wider for a large tank), and their RMS
 * difference into res (NAN when not known; no grid without a fit);
 * SWIM_ERR_NOMEM. */
swim_status swim_fleet_make_grid(swim_fleet_run *F);
/* The tank's extent: every robot's path, widened a little. */
void swim_fleet_extent(const swim_fleet_run *F, double *x0, double *x1, double *y0, double *y1);

/* summary.json, current_field.csv and plot.svg in dir, all or none. */
swim_status swim_fleet_write(swim_fleet_run *F, const char *dir, swim_error *err);

#endif
