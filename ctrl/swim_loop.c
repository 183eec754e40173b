#include "swim_loop.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "swim_rng.h"

static const char *const kind_names[] = {"open", "pid", "mpc", "table"};

int swim_ctrl_kind_parse(const char *name, swim_ctrl_kind *k)
{
    for (int i = 0; i < 4; i++)
        if (strcmp(name, kind_names[i]) == 0) {
            *k = (swim_ctrl_kind)i;
            return 1;
        }
    return 0;
}

const char *swim_ctrl_kind_name(swim_ctrl_kind k)
{
    return (unsigned)k < 4 ? kind_names[k] : "?";
}

static double now_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e6 + ts.tv_nsec * 1e-3;
}

static double gaussian(swim_rng *r)
{
    double u1 = swim_rng_uniform(r), u2 = swim_rng_uniform(r);
    return sqrt(-2 * log(1 - u1)) * cos(2 * M_PI * u2);
}

/* The open-loop schedule: segment by segment, the last one repeated. */
static void open_gait(const swim_gait *g, double cruise, int k, double *w1, double *w2)
{
    if (!g) {
        *w1 = *w2 = cruise;
        return;
    }
    int i = 0;
    while (i < g->n_segments - 1 && k >= g->segment[i].cycles) {
        k -= g->segment[i].cycles;
        i++;
    }
    *w1 = g->segment[i].omega1;
    *w2 = g->segment[i].omega2;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

swim_status swim_loop_run(const swim_loop_settings *s, const swim_course *course,
                          swim_loop_result *out)
{
    memset(out, 0, sizeof *out);
    swim_sim sim;
    swim_status st = swim_sim_init(&sim, &s->plant, s->amplitude, &s->sim, s->start);
    if (st != SWIM_OK) {
        swim_sim_free(&sim);
        return st;
    }
    swim_mpc *mpc = NULL;
    swim_pid pid;
    if (s->kind == SWIM_CTRL_MPC) {
        mpc = swim_mpc_new(s->map, s->table, &s->mpc);
        if (!mpc) {
            swim_sim_free(&sim);
            return SWIM_ERR_NOMEM;
        }
        swim_mpc_reset(mpc, s->start.x, s->start.y, s->start.theta);
    }
    if (s->kind == SWIM_CTRL_PID)
        swim_pid_init(&pid, &s->pid, s->table);
    swim_rng rng;
    swim_rng_seed(&rng, s->seed);

    int cap = 1024, n_solve = 0;
    double *solve = malloc(sizeof(double) * cap);
    if (!solve) {
        swim_mpc_free(mpc);
        swim_sim_free(&sim);
        return SWIM_ERR_NOMEM;
    }
    double x = s->start.x, y = s->start.y;
    double measured = NAN;  /* no cycle swum yet */
    double sum_h = 0, sum_h_settled = 0, sum_c = 0;
    int settled = 0, hold_left = s->hold_cycles, done = 0;
    double cruise = s->table ? s->table->cruise : 5.0;
    double last_ref = s->start.theta;
    swim_mpc_line last_leg = {x, y, -sin(s->start.theta), cos(s->start.theta)};
    int target = 0;

    for (int k = 0;; k++) {
        double ref;
        swim_mpc_line leg;
        if (!done && course->next(course->user, x, y, measured, &ref, &leg, &target)) {
            done = 1;
            out->completed = 1;
        }
        if (done) {
            if (hold_left-- <= 0)
                break;
            ref = last_ref; /* hold the last leg's heading */
            leg = last_leg;
        }
        last_ref = ref;
        last_leg = leg;
        if (swim_sim_time(&sim) >= s->max_time)
            break;

        double w1, w2, t0 = now_us(), solve_us = 0;
        const char *status = kind_names[s->kind];
        double error = isnan(measured) ? remainder(ref - s->start.theta, 2 * M_PI)
                                       : remainder(ref - measured, 2 * M_PI);
        switch (s->kind) {
        case SWIM_CTRL_OPEN:
            open_gait(s->open_gait, cruise, k, &w1, &w2);
            break;
        case SWIM_CTRL_PID:
            swim_pid_step(&pid, error, &w1, &w2);
            break;
        case SWIM_CTRL_TABLE:
            s->external.decide(s->external.user, error, &w1, &w2);
            break;
        case SWIM_CTRL_MPC: {
            if (!isnan(measured))
                swim_mpc_observe(mpc, measured, x, y);
            swim_mpc_decision d;
            swim_mpc_decide(mpc, ref, &leg, &d);
            w1 = d.omega1;
            w2 = d.omega2;
            status = d.fallback ? "fallback" : "ok";
            break;
        }
        }
        solve_us = now_us() - t0;
        if (done)
            status = "hold";
        if (s->kind == SWIM_CTRL_MPC) {
            if (n_solve == cap) {
                double *grown = realloc(solve, sizeof(double) * cap * 2);
                if (!grown) {
                    st = SWIM_ERR_NOMEM;
                    break;
                }
                solve = grown;
                cap *= 2;
            }
            solve[n_solve++] = solve_us;
        }

        swim_cycle c;
        st = swim_sim_cycle(&sim, w1, w2, &s->observer, &c);
        if (st != SWIM_OK)
            break;
        x = c.state_end[SWIM_S_X];
        y = c.state_end[SWIM_S_Y];
        measured = c.theta_mean + s->heading_bias +
                   (s->heading_noise > 0 ? s->heading_noise * gaussian(&rng) : 0);
        swim_loop_cycle rec;
        rec.k = k;
        rec.t = c.t_end;
        rec.x = x;
        rec.y = y;
        rec.heading_meas = measured;
        rec.heading_ref = ref;
        rec.heading_true = c.theta_mean;
        rec.heading_err = remainder(ref - c.theta_mean, 2 * M_PI);
        rec.cross = -(x - leg.ax) * leg.uy + (y - leg.ay) * leg.ux;
        rec.omega1 = w1;
        rec.omega2 = w2;
        rec.target = target;
        rec.solve_us = solve_us;
        rec.status = status;
        if (!done) {
            double e = rec.heading_err;
            sum_h += e * e;
            out->heading_max = fmax(out->heading_max, fabs(e));
            if (k >= 5) {
                sum_h_settled += e * e;
                settled++;
            }
            sum_c += rec.cross * rec.cross;
            out->cycles++;
        }
        if (s->on_cycle)
            s->on_cycle(s->user, &rec);
    }
    out->status = st;
    out->time = swim_sim_time(&sim);
    out->fallbacks = mpc ? swim_mpc_fallbacks(mpc) : 0;
    if (out->cycles) {
        out->heading_rms = sqrt(sum_h / out->cycles);
        out->cross_rms = sqrt(sum_c / out->cycles);
    }
    out->heading_rms_settled = settled ? sqrt(sum_h_settled / settled) : out->heading_rms;
    if (n_solve) {
        qsort(solve, (size_t)n_solve, sizeof(double), cmp_double);
        out->solve_us_median = n_solve % 2 ? solve[n_solve / 2]
                                           : 0.5 * (solve[n_solve / 2 - 1] + solve[n_solve / 2]);
        out->solve_us_max = solve[n_solve - 1];
    }
    free(solve);
    swim_mpc_free(mpc);
    swim_sim_free(&sim);
    return st;
}
