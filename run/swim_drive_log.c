/* A live drive's poses and gaits, for swim fit. */
#include "swim_drive_log.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

void swim_drive_log_init(swim_drive_log *d, swim_run_sink *sink, const swim_voice *voice)
{
    *d = (swim_drive_log){0};
    d->sink = sink;
    d->voice = voice;
}

void swim_drive_log_sample(void *user, const swim_sample *s)
{
    swim_drive_log *d = user;
    swim_run_sink_sample(d->sink, s);
    if (s->t < 0 || !d->keep)
        return;
    if (d->n_pose == d->cap_pose) {
        long cap = d->cap_pose ? 2 * d->cap_pose : 4096;
        void *p = realloc(d->pose, sizeof *d->pose * (size_t)cap);
        if (!p) {
            d->oom = 1;
            return;
        }
        d->pose = p;
        d->cap_pose = cap;
    }
    double *row = d->pose[d->n_pose++];
    row[0] = s->t;
    row[1] = s->x;
    row[2] = s->y;
    row[3] = s->theta;
    row[4] = d->keep_phi ? s->phi : NAN;
    d->has_phi |= isfinite(row[4]);
}

/* A cycle: its rows, its gait kept (a cycle whose report was lost is given
 * the gait reported after it), its line. */
int swim_drive_log_cycle(void *user, const swim_loop_cycle *c)
{
    swim_drive_log *d = user;
    if (swim_run_sink_cycle(d->sink, c))
        return 1;
    if (!d->keep)
        return 0;
    for (int w = 0; w < c->weight; w++) {
        if (d->n_gait == d->cap_gait) {
            long cap = d->cap_gait ? 2 * d->cap_gait : 1024;
            void *g = realloc(d->gait, sizeof *d->gait * (size_t)cap);
            if (!g) {
                d->oom = 1;
                return 0;
            }
            d->gait = g;
            d->cap_gait = cap;
        }
        d->gait[d->n_gait][0] = c->omega1;
        d->gait[d->n_gait++][1] = c->omega2;
    }
    d->lost += c->weight - 1;
    d->end_t = c->t;
    double period = swim_gait_period(c->omega1, c->omega2);
    if (c->k == 0)
        d->start_t = c->t - period;
    d->gait_s += c->weight * period;
    if (d->voice) {
        char current[80] = "";
        if (c->estimating)
            snprintf(current, sizeof current, ", current (%.3f, %.3f) m/s",
                     c->estimate.current_x, c->estimate.current_y);
        swim_voice_say(d->voice, SWIM_SAY_CYCLE, "cycle %d at %.1f s: waypoint %d, heading "
                       "error %.1f deg, cross-track %.3f m, gait (%.2f, %.2f) rad/s%s", c->k + 1,
                       c->t, c->target + 1, c->heading_err * 180 / M_PI, c->cross, c->omega1,
                       c->omega2, current);
    }
    return 0;
}

void swim_drive_log_span(const swim_drive_log *d, const swim_experiment_facts *x,
                         double *start, double *length)
{
    *start = x->replay ? x->replay->start_at - x->epoch : d->start_t;
    *length = x->replay ? x->replay->t_end : d->gait_s;
}

static void cell(FILE *f, double v, const char *sep)
{
    if (isfinite(v))
        fprintf(f, "%.6f", v);
    fputs(sep, f);
}

void swim_drive_log_write_track(FILE *f, const swim_drive_log *d,
                                const swim_experiment_facts *x)
{
    double start, length;
    swim_drive_log_span(d, x, &start, &length);
    fprintf(f, "# %s: the poses in the tank's frame, t from the start of the board's first "
            "cycle\nt,x,y,theta%s\n", x->command, d->has_phi ? ",phi" : "");
    for (long i = 0; i < d->n_pose; i++) {
        double t = d->pose[i][0] - start;
        if (t < 0 || t > length)
            continue;
        fprintf(f, "%.6f,%.6f,%.6f,", t, d->pose[i][1], d->pose[i][2]);
        cell(f, d->pose[i][3], d->has_phi ? "," : "\n");
        if (d->has_phi)
            cell(f, d->pose[i][4], "\n");
    }
}

void swim_drive_log_write_servo(FILE *f, const swim_servo_replay *p)
{
    fputs("# the pulses the board sent its servo, replayed from its cycles: each rose at t (s, "
          "from its first cycle's start), lasted width_us and commands phi (rad)\n"
          "t,width_us,phi\n", f);
    for (long k = 0; k < p->n; k++)
        fprintf(f, "%.6f,%.3f,%.9f\n", p->pulse[k].t, p->pulse[k].width * 1e6,
                p->pulse[k].command);
}

/* [record]: the pulses' file and what may make them inexact. */
static void write_record(FILE *f, const swim_servo_replay *p, double latency)
{
    fprintf(f, "\n[record]\npulses = servo.csv\nduration = %.6f\nmax_width_us = %.1f\n"
            "cycles = %ld\nswitched = %ld\nlost = %ld\npulses_late = %ld\n",
            p->t_end, p->max_width * 1e6, p->cycles, p->switched, p->lost, p->missed);
    if (isfinite(latency))
        fprintf(f, "tracker_latency = %.4f\n", latency);
    fprintf(f, "clock_rate = %.7f\n", p->rate);
    int any = 0;
    for (long k = 0; k < p->cycles; k++)
        if (p->inexact[k]) {
            fprintf(f, "%s%ld", any ? " " : "inexact = ", k + 1);
            any = 1;
        }
    if (any)
        fputc('\n', f);
}

long swim_drive_log_mixed(const swim_scenario *sc, const swim_live_found *found,
                          const swim_drive_log *d)
{
    long mixed = 0;
    if (sc->drive.mode == SWIM_DRIVE_GAIT && found->decide == SWIM_DECIDE_AT_START)
        for (long i = 1; i < d->n_gait; i++)
            mixed += d->gait[i][0] != d->gait[i - 1][0];
    return mixed;
}

void swim_drive_log_write_experiment(FILE *f, const swim_scenario *sc, const swim_drive_log *d,
                                     const swim_experiment_facts *x)
{
    const swim_servo_replay *p = x->replay;
    fprintf(f, "; %s %s: from rest at its start, the gaits the board reported, cycle by cycle,\n"
            "; and %s (track.csv beside this file is its DATA.csv)\n", x->command, sc->path,
            p ? "every pulse it sent its servo (servo.csv, [record])"
              : "no record of its pulses: swim fit swims ideal lobes");
    if (p && p->switched)
        fprintf(f, "; %ld cycles began with the gait before theirs (a GAIT in their grace):\n"
                "; servo.csv has their pulses as the board sent them\n", p->switched);
    if (!p && x->guessed_mixed)
        fprintf(f, "; %ld cycles began with the gait before theirs, which came a tick or two\n"
                "; into them (decide = at_start): their first lobes mix the two, so swim fit\n"
                "; sees them only roughly; drive with decide = ahead for an exact record\n",
                x->guessed_mixed);
    if (d->lost)
        fprintf(f, "; %ld cycles' reports were lost: each has the gait reported after it\n",
                d->lost);
    fprintf(f, "[initial]\nx = %.6f\ny = %.6f\nheading_deg = %.4f\n\n[gait]\n", x->start.x,
            x->start.y, x->start.theta * 180 / M_PI);
    for (long i = 0; i < d->n_gait;) {
        long j = i;
        while (j < d->n_gait && d->gait[j][0] == d->gait[i][0] && d->gait[j][1] == d->gait[i][1])
            j++;
        fprintf(f, "segment = %.6f %.6f %ld\n", d->gait[i][0], d->gait[i][1], j - i);
        i = j;
    }
    if (p)
        write_record(f, p, x->latency);
}

void swim_drive_log_free(swim_drive_log *d)
{
    free(d->pose);
    free(d->gait);
}
