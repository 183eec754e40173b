/* swim simulate: the full model, open loop, through the scenario's gait. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "cli_common.h"
#include "swim_csv.h"
#include "swim_plot.h"

static const char *const help =
    "usage: swim simulate SCENARIO [-s section.key=value]... [-o trajectory.csv]\n"
    "                     [--svg plot.svg]\n\n"
    "Runs the full model from rest through the scenario's [gait] and writes the\n"
    "trajectory CSV (t,x,y,theta,theta_dot,phi,phi_dot,vx,vy,open_flap; SI units,\n"
    "radians; one row per [sim] sample_dt and a last row at the final time).\n\n"
    "  -s, --set S.K=V   override a scenario key (repeatable)\n"
    "  -o, --output F    write the CSV to F (default: standard output)\n"
    "      --svg F       write a plot: path with heading arrows, x, y, theta, phi(t)\n"
    "  -h, --help        this text\n\n"
    "A summary goes to standard error. Outputs are written whole or not at all.\n";

/* Where the run's samples and cycles go: the CSV, the plot's trace, and
 * the last two cycles for the summary. */
typedef struct {
    swim_outfile *csv;
    swim_trace *trace;
    swim_cycle last, prev;
    long cycles;
    swim_error write_error;
} sink;

static void on_sample(void *user, const swim_sample *s)
{
    sink *k = user;
    swim_csv_trajectory_row(k->csv->f, s);
    swim_trace_add(k->trace, s);
}

/* A failed write (a full disk, a size limit) stops the run. */
static int on_cycle(void *user, const swim_cycle *c)
{
    sink *k = user;
    k->prev = k->last;
    k->last = *c;
    k->cycles++;
    return !swim_outfile_ok(k->csv, &k->write_error);
}

static double wall_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static void summary(const swim_sim *sim, const swim_cycle *last,
                    const swim_cycle *prev, double wall)
{
    double st[SWIM_S_COUNT];
    swim_sim_state_si(sim, st);
    fprintf(stderr,
            "simulated %ld cycles, %.4g s: x = %.6g m, y = %.6g m, theta = %.4f deg\n",
            sim->counts.cycles, swim_sim_time(sim), st[SWIM_S_X], st[SWIM_S_Y],
            st[SWIM_S_THETA] * 180 / M_PI);
    if (prev) {
        double turn = last->theta_mean - prev->theta_mean;
        double dx = last->state_end[SWIM_S_X] - last->state_start[SWIM_S_X];
        double dy = last->state_end[SWIM_S_Y] - last->state_start[SWIM_S_Y];
        double d = sqrt(dx * dx + dy * dy);
        fprintf(stderr,
                "last cycle: mean heading %.4f deg, change %.4f deg/cycle, "
                "displacement %.4g m",
                last->theta_mean * 180 / M_PI, turn * 180 / M_PI, d);
        if (fabs(turn) > 1e-3) /* straight gaits have no radius to speak of */
            fprintf(stderr, " (turn radius %.4g m)", d / fabs(turn));
        fputc('\n', stderr);
    }
    fprintf(stderr,
            "integrator %s: %ld steps (%ld rejected), %ld rhs evaluations, %ld flap "
            "switches, %.3f s wall\n",
            swim_ode_type_name(sim->set.integrator), sim->counts.ode.steps, sim->counts.ode.rejected,
            sim->counts.ode.rhs_evals, sim->counts.events, wall);
}

typedef struct {
    const char *out_path, *svg_path;
} simulate_args;

/* Every output opened before the work (a bad path costs nothing): the CSV
 * and, if asked, the plot; their count. */
static int open_outputs(const char *cmd, const simulate_args *a, swim_outfile *all[2], int *n)
{
    swim_error err;
    *n = 1;
    int rc = swim_cli_distinct_outputs(cmd, a->out_path ? a->out_path : "-", a->svg_path);
    if (rc != SWIM_EXIT_OK)
        return rc;
    if (swim_outfile_open(all[0], a->out_path ? a->out_path : "-", &err) != SWIM_OK)
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s", err.msg);
    if (a->svg_path) {
        if (swim_outfile_open(all[1], a->svg_path, &err) != SWIM_OK) {
            swim_outfile_abort(all[0]);
            return swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s", err.msg);
        }
        *n = 2;
    }
    return SWIM_EXIT_OK;
}

/* The gait swum into the outputs, committed together; the exit code. */
static int swim_gait_into(const char *cmd, const swim_scenario *sc, const simulate_args *a,
                          swim_outfile *all[2], int n_out, swim_trace *trace)
{
    swim_csv_trajectory_header(all[0]->f);
    sink k = {.csv = all[0], .trace = trace};
    swim_observer obs = {.on_sample = on_sample, .on_cycle = on_cycle, .user = &k};
    swim_sim sim;
    double t_wall = wall_seconds();
    swim_status st = swim_sim_init(&sim, &sc->robot, sc->servo.amplitude, &sc->sim, sc->initial);
    if (st == SWIM_OK)
        st = swim_sim_gait(&sim, &sc->gait, &obs);
    swim_sim_free(&sim); /* its counts and time stay readable */
    t_wall = wall_seconds() - t_wall;
    if (st != SWIM_OK) {
        for (int i = 0; i < n_out; i++)
            swim_outfile_abort(all[i]);
        if (st == SWIM_ERR_STOPPED)
            return swim_cli_error(cmd, SWIM_EXIT_RUN, "%s", k.write_error.msg);
        return swim_cli_run_failed(cmd, st, swim_sim_time(&sim));
    }
    if (a->svg_path) {
        char title[1200];
        snprintf(title, sizeof title, "swim simulate %s", sc->path);
        swim_plot_trajectory(all[1]->f, trace, title);
    }
    swim_error err;
    if (swim_outfile_commit_all(all, n_out, &err) != SWIM_OK)
        return swim_cli_error(cmd, SWIM_EXIT_RUN, "%s (no output changed)", err.msg);
    summary(&sim, &k.last, k.cycles > 1 ? &k.prev : NULL, t_wall);
    return SWIM_EXIT_OK;
}

int swim_cmd_simulate(int argc, char **argv)
{
    static const struct option opts[] = {
        {"set", required_argument, 0, 's'},
        {"output", required_argument, 0, 'o'},
        {"svg", required_argument, 0, 'g'},
        {"help", no_argument, 0, 'h'},
        {0, 0, 0, 0},
    };
    const char *cmd = "simulate";
    swim_cli_input in = {0};
    simulate_args a = {NULL, NULL};
    const swim_cli_text texts[] = {{'o', &a.out_path}, {'g', &a.svg_path}, {0, NULL}};
    int rc = swim_cli_parse(cmd, argc, argv, "s:o:h", opts, help, texts, NULL, NULL, &in);
    if (rc != SWIM_EXIT_OK)
        return rc < 0 ? SWIM_EXIT_OK : rc;
    swim_scenario sc;
    if ((rc = swim_cli_load(cmd, &in, &sc)) != SWIM_EXIT_OK)
        return rc;
    if (sc.waypoints.n > 0 && !sc.gait_given)
        return swim_cli_error(cmd, SWIM_EXIT_USAGE,
                              "%s has [waypoints] and no [gait]: simulate swims a gait open "
                              "loop; use swim run for the waypoints",
                              sc.path);
    swim_outfile csv_out, svg;
    swim_outfile *all[2] = {&csv_out, &svg};
    int n_out;
    if ((rc = open_outputs(cmd, &a, all, &n_out)) != SWIM_EXIT_OK)
        return rc;
    swim_trace *trace = malloc(sizeof *trace);
    if (!trace) {
        for (int i = 0; i < n_out; i++)
            swim_outfile_abort(all[i]);
        return swim_cli_error(cmd, SWIM_EXIT_RUN, "out of memory");
    }
    swim_trace_init(trace);
    rc = swim_gait_into(cmd, &sc, &a, all, n_out, trace);
    free(trace);
    return rc;
}
