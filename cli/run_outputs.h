/* What swim run and swim drive write of a closed loop: the sink the loop
 * and the plant feed (trajectory and cycle rows, the plot's series, the
 * plant's warnings on stderr), and at the end the summary and the plot,
 * every output committed together (or none), and the one line on stderr. */
#ifndef SWIM_RUN_OUTPUTS_H
#define SWIM_RUN_OUTPUTS_H

#include "cli_common.h"
#include "swim_board_trace.h"
#include "swim_course.h"
#include "swim_runner.h"
#include "swim_trace.h"

/* The per-cycle columns the plot needs. */
enum { SWIM_COL_T, SWIM_COL_HEADING, SWIM_COL_REF, SWIM_COL_W1, SWIM_COL_W2, SWIM_COL_MEAS,
       SWIM_COL_X, SWIM_COL_Y, SWIM_COL_CX, SWIM_COL_CY, SWIM_COL_CROSS, SWIM_NCOL };

/* cycles.csv's columns: the unit in each name (docs/outputs.md). */
#define SWIM_CYCLES_COLUMNS                                                                   \
    "k,t_s,x_m,y_m,heading_true_deg,heading_meas_deg,heading_ref_deg,heading_err_deg,"       \
    "cross_track_m,omega1_rad_s,omega2_rad_s,wp_index,solve_us,status,est_current_x_m_s,"    \
    "est_current_y_m_s,est_turn_scale,est_turn_offset_deg,est_speed_scale,"                  \
    "est_heading_bias_deg,x_meas_m,y_meas_m,current_x_m_s,current_y_m_s"

/* The four outputs every closed loop writes, first among a command's. */
enum { SWIM_OUT_TRAJ, SWIM_OUT_CYCLES, SWIM_OUT_SUMMARY, SWIM_OUT_PLOT, SWIM_NOUT };
extern const char *const swim_run_out_names[SWIM_NOUT];

typedef struct {
    const char *cmd;            /* "run", "drive": its warnings' prefix */
    int tracked;                /* the trajectory is a tracker's (t, x, y, theta only) */
    swim_outfile *traj, *cycles;
    swim_trace *trace;
    swim_board_trace *board;    /* what a board did, for its row of the plot */
    double *col[SWIM_NCOL];
    int n, cap, oom;
    swim_error write_error;     /* why the run was stopped, when a write failed */
} swim_run_sink;

/* 0 when out of memory. */
int swim_run_sink_make(swim_run_sink *k, const char *cmd, int tracked);
void swim_run_sink_free(swim_run_sink *k);
/* Its rows go to out's trajectory and cycles, their headers first. */
void swim_run_sink_begin(swim_run_sink *k, swim_outfile *out);

/* The hooks: a plant's events, the trajectory's samples, the loop's
 * cycles (nonzero: a write failed, the run stops). */
void swim_run_sink_event(void *user, const swim_plant_event *e);
void swim_run_sink_sample(void *user, const swim_sample *s);
int swim_run_sink_cycle(void *user, const swim_loop_cycle *c);

/* The course: the waypoints, or a plan of primitives, from [initial]. */
typedef struct {
    swim_route route;
    int planned;
    swim_course course;
} swim_run_course;

void swim_run_course_of(swim_scenario *sc, swim_run_course *rc);

/* The end of a run: the summary and the plot into out, all n outputs
 * committed together; the exit code (0 completed, 3 not, 1 failed). */
typedef struct {
    const char *cmd;
    const swim_scenario *sc;
    const swim_run_course *rc;
    const swim_runner *run;
    double times[2];            /* nominal, lower bound */
    const swim_loop_result *res;
    double t_wall;
    swim_outfile *out;
    int n_out;
    swim_run_sink *sink;
    const char *dir;
} swim_run_end;

int swim_run_outputs_finish(const swim_run_end *e);

double swim_cli_wall(void);

#endif
