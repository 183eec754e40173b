/* A closed loop's rows and series, as it runs. */
#include "swim_run_sink.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "swim_csv.h"
#include "swim_geom.h"

int swim_run_sink_make(swim_run_sink *k, const swim_voice *voice, int tracked)
{
    *k = (swim_run_sink){0};
    k->voice = voice;
    k->tracked = tracked;
    k->trace = malloc(sizeof(swim_trace));
    k->board = malloc(sizeof(swim_board_trace));
    if (!k->trace || !k->board)
        return 0;
    swim_trace_init(k->trace);
    swim_board_trace_init(k->board);
    return 1;
}

void swim_run_sink_free(swim_run_sink *k)
{
    free(k->trace);
    free(k->board);
    for (int j = 0; j < SWIM_NCOL; j++)
        free(k->col[j]);
}

void swim_run_sink_begin(swim_run_sink *k, swim_outfile *traj, swim_outfile *cycles)
{
    k->traj = traj;
    k->cycles = cycles;
    swim_csv_trajectory_header(k->traj->f);
    fputs(SWIM_CYCLES_COLUMNS "\n", k->cycles->f);
}

/* A plant's warning is said as it comes; the rest is plotted. */
void swim_run_sink_event(void *user, const swim_plant_event *e)
{
    swim_run_sink *k = user;
    if (e->kind == SWIM_EVENT_WARNING)
        swim_voice_say(k->voice, SWIM_SAY_WARNING, "%s", e->text);
    else
        swim_board_trace_add(k->board, e);
}

void swim_run_sink_sample(void *user, const swim_sample *s)
{
    swim_run_sink *k = user;
    if (k->tracked)
        swim_csv_tracked_row(k->traj->f, s);
    else
        swim_csv_trajectory_row(k->traj->f, s);
    swim_trace_add(k->trace, s);
    if (k->board->any && !k->tracked)
        swim_board_trace_servo(k->board, s->t, s->phi);
}

/* A number, or an empty cell for one not known. */
static void num(FILE *f, const char *fmt, double v)
{
    fputc(',', f);
    if (isfinite(v))
        fprintf(f, fmt, v);
}

/* A cycle's row, every angle in degrees, the headings on the true one's
 * branch (so that ref - meas is the error as it looks), the errors
 * wrapped to +-180; a failed write (a full disk, a size limit) stops the
 * run. */
int swim_run_sink_cycle(void *user, const swim_loop_cycle *c)
{
    swim_run_sink *k = user;
    FILE *f = k->cycles->f;
    const double deg = 180 / M_PI;
    double branch = isfinite(c->heading_true) ? c->heading_true : c->heading_meas;
    fprintf(f, "%d,%.10g,%.10g,%.10g", c->k, c->t, c->x, c->y);
    num(f, "%.8g", c->heading_true * deg);
    num(f, "%.8g", (branch + swim_wrap_angle(c->heading_meas - branch)) * deg);
    num(f, "%.8g", (branch + swim_wrap_angle(c->heading_ref - branch)) * deg);
    num(f, "%.8g", c->heading_err * deg);
    num(f, "%.8g", c->cross);
    fprintf(f, ",%.10g,%.10g,%d,%.1f,%s", c->omega1, c->omega2, c->target, c->solve_us,
            c->status);
    const swim_estimate *e = &c->estimate;
    if (c->estimating)
        fprintf(f, ",%.6g,%.6g,%.6g,%.6g,%.6g,%.6g", e->current_x, e->current_y, e->turn_scale,
                e->turn_offset * deg, e->speed_scale, e->heading_bias * deg);
    else
        fputs(",,,,,,", f);
    /* the tracker's pose and the true current: empty when there is none */
    num(f, "%.10g", c->x_meas);
    num(f, "%.10g", c->y_meas);
    num(f, "%.10g", c->current_x);
    num(f, "%.10g", c->current_y);
    fputc('\n', f);
    if (!swim_outfile_ok(k->traj, &k->write_error) || !swim_outfile_ok(k->cycles, &k->write_error))
        return 1;
    if (k->n == k->cap) {
        int cap = k->cap ? 2 * k->cap : 256;
        for (int j = 0; j < SWIM_NCOL; j++) {
            double *grown = realloc(k->col[j], sizeof(double) * cap);
            if (!grown) {
                k->oom = 1;
                return 0;
            }
            k->col[j] = grown;
        }
        k->cap = cap;
    }
    k->col[SWIM_COL_T][k->n] = c->t;
    k->col[SWIM_COL_HEADING][k->n] = c->heading_true;
    k->col[SWIM_COL_REF][k->n] = c->heading_ref;
    k->col[SWIM_COL_W1][k->n] = c->omega1;
    k->col[SWIM_COL_W2][k->n] = c->omega2;
    k->col[SWIM_COL_MEAS][k->n] = c->heading_meas;
    k->col[SWIM_COL_X][k->n] = c->x;
    k->col[SWIM_COL_Y][k->n] = c->y;
    k->col[SWIM_COL_CX][k->n] = c->current_x;
    k->col[SWIM_COL_CY][k->n] = c->current_y;
    k->col[SWIM_COL_CROSS][k->n] = c->cross;
    k->col[SWIM_COL_EST_CX][k->n] = c->estimating ? e->current_x : NAN;
    k->col[SWIM_COL_EST_CY][k->n] = c->estimating ? e->current_y : NAN;
    k->n++;
    if (k->board->any)
        swim_board_trace_cycle(k->board, c->t, c->omega1, c->omega2);
    return 0;
}
