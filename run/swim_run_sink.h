/* What a closed loop's outputs take from it as it runs: the trajectory's
 * and the cycles' rows (to trajectory.csv and cycles.csv), the series the
 * plot needs, a board's trace, and the plant's warnings (said through the
 * voice as they come). A failed write stops the run (swim_run_sink_cycle
 * returns nonzero), and running out of memory for the series is kept. */
#ifndef SWIM_RUN_SINK_H
#define SWIM_RUN_SINK_H

#include "swim_board_trace.h"
#include "swim_loop.h"
#include "swim_outfile.h"
#include "swim_trace.h"
#include "swim_voice.h"

/* The per-cycle columns the plot needs. */
enum { SWIM_COL_T, SWIM_COL_HEADING, SWIM_COL_REF, SWIM_COL_W1, SWIM_COL_W2, SWIM_COL_MEAS,
       SWIM_COL_X, SWIM_COL_Y, SWIM_COL_CX, SWIM_COL_CY, SWIM_COL_CROSS,
       SWIM_COL_EST_CX, SWIM_COL_EST_CY, SWIM_NCOL };

/* cycles.csv's columns: the unit in each name (docs/outputs.md). */
#define SWIM_CYCLES_COLUMNS                                                                   \
    "k,t_s,x_m,y_m,heading_true_deg,heading_meas_deg,heading_ref_deg,heading_err_deg,"       \
    "cross_track_m,omega1_rad_s,omega2_rad_s,wp_index,solve_us,status,est_current_x_m_s,"    \
    "est_current_y_m_s,est_turn_scale,est_turn_offset_deg,est_speed_scale,"                  \
    "est_heading_bias_deg,x_meas_m,y_meas_m,current_x_m_s,current_y_m_s"

typedef struct {
    const swim_voice *voice;    /* the plant's warnings (may be NULL) */
    int tracked;                /* the trajectory is a tracker's (t, x, y, theta only) */
    swim_outfile *traj, *cycles;
    swim_trace *trace;
    swim_board_trace *board;    /* what a board did, for its row of the plot */
    double *col[SWIM_NCOL];
    int n, cap, oom;
    swim_error write_error;     /* why the run was stopped, when a write failed */
} swim_run_sink;

/* 0 when out of memory. */
int swim_run_sink_make(swim_run_sink *k, const swim_voice *voice, int tracked);
void swim_run_sink_free(swim_run_sink *k);
/* Its rows go to traj and cycles, their headers first. */
void swim_run_sink_begin(swim_run_sink *k, swim_outfile *traj, swim_outfile *cycles);

/* The hooks: a plant's events, the trajectory's samples, the loop's
 * cycles (nonzero: a write failed, the run stops). */
void swim_run_sink_event(void *user, const swim_plant_event *e);
void swim_run_sink_sample(void *user, const swim_sample *s);
int swim_run_sink_cycle(void *user, const swim_loop_cycle *c);

#endif
