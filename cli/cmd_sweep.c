/* swim sweep: one scenario key over a range, one row of gait figures per
 * value (the paper's Fig. 4). Points run in parallel (OpenMP). */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_common.h"
#include "swim_plot.h"

static const char *const help =
    "usage: swim sweep SCENARIO -p section.key --from A --to B --steps N\n"
    "                  [-s section.key=value]... [-o sweep.csv] [--svg plot.svg]\n\n"
    "Runs the scenario's gait once for each of N evenly spaced values of the\n"
    "key (A and B included) and writes one CSV row per value:\n"
    "  value                     the swept key, in the key's own unit\n"
    "  mean_forward_speed        m/s along the cycle-mean heading, second half of the run\n"
    "  max_forward_speed         m/s, largest velocity along the previous cycle's mean\n"
    "                            heading, same window\n"
    "  theta_amplitude           rad, half the peak-to-peak rocking of theta, last cycle\n"
    "  heading_change_per_cycle  rad, change of the cycle-mean heading, last cycle\n"
    "  period                    s, of the last cycle\n\n"
    "  -p, --param S.K   the key to sweep (any scenario key)\n"
    "      --from A, --to B, --steps N   the values (N >= 2, or 1 with A = B)\n"
    "  -s, --set S.K=V   override a scenario key (repeatable)\n"
    "  -o, --output F    CSV file (default: standard output)\n"
    "      --svg F       plot every column against the value\n"
    "  -h, --help        this text\n\n"
    "Every value is checked before any is run; the gait needs at least 2 cycles.\n";

typedef struct {
    long steady_from;       /* first cycle of the measuring window */
    double t0, x0, y0;
    double heading_sum;
    long steady_cycles;
    double max_forward;
    swim_cycle last, prev;
} figures;

static int on_cycle(void *user, const swim_cycle *c)
{
    figures *f = user;
    f->prev = f->last;
    f->last = *c;
    if (c->index == f->steady_from) {
        f->t0 = c->t_start;
        f->x0 = c->state_start[SWIM_S_X];
        f->y0 = c->state_start[SWIM_S_Y];
    }
    if (c->index >= f->steady_from) {
        f->heading_sum += c->theta_mean;
        f->steady_cycles++;
    }
    return 0;
}

static void on_sample(void *user, const swim_sample *s)
{
    figures *f = user;
    if (f->last.index + 1 < f->steady_from)
        return;
    /* forward = along the mean heading of the cycle before (a turning gait
     * moves it by one cycle's change, a straight one not at all) */
    double h = f->last.theta_mean;
    double v, lateral;
    swim_to_heading_frame(h, s->vx, s->vy, &v, &lateral);
    if (v > f->max_forward)
        f->max_forward = v;
}

typedef struct {
    double value;
    double row[5];
    swim_status status;
    double t_fail;
} point;

static void run_point(const swim_scenario *sc, point *p)
{
    long n = swim_gait_total_cycles(&sc->gait);
    figures f;
    memset(&f, 0, sizeof f);
    f.steady_from = n - (n / 2 > 1 ? n / 2 : 1);
    f.last.index = -1;
    f.max_forward = -INFINITY;
    swim_observer obs = {.on_sample = on_sample, .on_cycle = on_cycle, .user = &f};
    swim_sim sim;
    p->status = swim_sim_init(&sim, &sc->robot, sc->servo.amplitude, &sc->sim,
                              sc->initial);
    if (p->status == SWIM_OK)
        p->status = swim_sim_gait(&sim, &sc->gait, &obs);
    swim_sim_free(&sim);
    p->t_fail = swim_sim_time(&sim);
    if (p->status != SWIM_OK)
        return;
    double hm = f.heading_sum / f.steady_cycles;
    double dx = f.last.state_end[SWIM_S_X] - f.x0;
    double dy = f.last.state_end[SWIM_S_Y] - f.y0;
    double forward, lateral;
    swim_to_heading_frame(hm, dx, dy, &forward, &lateral);
    p->row[0] = forward / (f.last.t_end - f.t0);
    p->row[1] = f.max_forward;
    p->row[2] = 0.5 * (f.last.theta_max - f.last.theta_min);
    p->row[3] = f.last.theta_mean - f.prev.theta_mean;
    p->row[4] = f.last.t_end - f.last.t_start;
}

static const char *const columns[] = {
    "mean_forward_speed", "max_forward_speed", "theta_amplitude",
    "heading_change_per_cycle", "period",
};

static int write_csv(FILE *f, const point *pts, int n)
{
    fputs("value", f);
    for (int j = 0; j < 5; j++)
        fprintf(f, ",%s", columns[j]);
    fputc('\n', f);
    for (int i = 0; i < n; i++) {
        fprintf(f, "%.10g", pts[i].value);
        for (int j = 0; j < 5; j++)
            fprintf(f, ",%.10g", pts[i].row[j]);
        fputc('\n', f);
    }
    return ferror(f) ? -1 : 0;
}

/* The swept key with its unit, as its table gives it: the plot's x axis. */
static void key_with_unit(const char *param, char *buf, size_t size)
{
    char section[64];
    const char *dot = strchr(param, '.');
    snprintf(buf, size, "%s", param);
    if (!dot || (size_t)(dot - param) >= sizeof section)
        return;
    snprintf(section, sizeof section, "%.*s", (int)(dot - param), param);
    swim_key_doc docs[256];
    int n = swim_scenario_key_docs(section, docs, 256);
    for (int i = 0; i < n; i++)
        if (strcmp(docs[i].key, dot + 1) == 0 && docs[i].unit[0])
            snprintf(buf, size, "%s (%s)", param,
                     strcmp(docs[i].unit, "1") == 0 ? "dimensionless" : docs[i].unit);
}

static int write_svg(FILE *f, const char *param, const point *pts, int n)
{
    double *buf = malloc(sizeof(double) * n * 6);
    if (!buf)
        return -1;
    const double *series[5];
    for (int i = 0; i < n; i++) {
        buf[i] = pts[i].value;
        for (int j = 0; j < 5; j++)
            buf[(j + 1) * n + i] = pts[i].row[j];
    }
    for (int j = 0; j < 5; j++)
        series[j] = buf + (j + 1) * n;
    static const char *const labels[] = {
        "mean fwd speed (m/s)", "max fwd speed (m/s)", "theta ampl. (rad)",
        "heading chg (rad/cyc)", "period (s)",
    };
    char title[1200];
    snprintf(title, sizeof title, "swim sweep %s", param);
    char xlabel[300];
    key_with_unit(param, xlabel, sizeof xlabel);
    swim_plot_sweep(f, title, xlabel, buf, n, series, labels, 5);
    free(buf);
    return 0;
}

typedef struct {
    swim_cli_input in;
    const char *param, *out_path, *svg_path;
    double from, to;
    long steps;
} sweep_args;

/* -1 after --help. */
static int parse_options(const char *cmd, int argc, char **argv, sweep_args *a)
{
    static const struct option opts[] = {
        {"set", required_argument, 0, 's'},   {"param", required_argument, 0, 'p'},
        {"from", required_argument, 0, 'f'},  {"to", required_argument, 0, 't'},
        {"steps", required_argument, 0, 'n'}, {"output", required_argument, 0, 'o'},
        {"svg", required_argument, 0, 'g'},   {"help", no_argument, 0, 'h'},
        {0, 0, 0, 0},
    };
    /* the numbers are checked once all are in */
    const char *from_s = NULL, *to_s = NULL, *steps_s = NULL;
    const swim_cli_text texts[] = {{'p', &a->param},    {'f', &from_s},       {'t', &to_s},
                                   {'n', &steps_s},     {'o', &a->out_path},  {'g', &a->svg_path},
                                   {0, NULL}};
    int rc = swim_cli_parse(cmd, argc, argv, "s:p:o:h", opts, help, texts, NULL, NULL, &a->in);
    if (rc != SWIM_EXIT_OK)
        return rc;
    if (!a->param || !strchr(a->param, '.') || strchr(a->param, '='))
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "-p section.key is required");
    if (!from_s || !swim_parse_double(from_s, &a->from))
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "--from needs a finite number");
    if (!to_s || !swim_parse_double(to_s, &a->to))
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "--to needs a finite number");
    if (!steps_s || !swim_parse_int(steps_s, 1, 10000, &a->steps))
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "--steps needs a whole number in 1..10000");
    if (a->steps == 1 && a->from != a->to)
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "--steps 1 needs --from = --to");
    if (a->in.n_overrides >= SWIM_CLI_MAX_OVERRIDES)
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "too many -s overrides");
    return SWIM_EXIT_OK;
}

/* Every value is loaded (and so checked) before any is run. */
static int load_values(const char *cmd, const sweep_args *a, point *pts, swim_scenario *sc,
                       char (*assign)[300])
{
    long n = a->steps;
    for (long i = 0; i < n; i++) {
        pts[i].value = n == 1 ? a->from : a->from + (a->to - a->from) * (double)i / (double)(n - 1);
        snprintf(assign[i], sizeof assign[i], "%s=%.17g", a->param, pts[i].value);
        swim_cli_input one = a->in;
        one.overrides[one.n_overrides++] = assign[i];
        int rc = swim_cli_load(cmd, &one, &sc[i]);
        if (rc != SWIM_EXIT_OK)
            return rc;
        if (swim_gait_total_cycles(&sc[i].gait) < 2)
            return swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s: the gait needs at least 2 cycles",
                                  a->in.scenario);
    }
    return SWIM_EXIT_OK;
}

/* The CSV (or standard output) and the plot, opened before the work. */
static int open_outputs(const char *cmd, const sweep_args *a, swim_outfile *out, int *n_out)
{
    swim_error err;
    *n_out = 0;
    int rc = swim_cli_distinct_outputs(cmd, a->out_path ? a->out_path : "-", a->svg_path);
    if (rc != SWIM_EXIT_OK)
        return rc;
    if (swim_outfile_open(&out[0], a->out_path ? a->out_path : "-", &err) != SWIM_OK)
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s", err.msg);
    *n_out = 1;
    if (a->svg_path) {
        if (swim_outfile_open(&out[1], a->svg_path, &err) != SWIM_OK) {
            swim_outfile_abort(&out[0]);
            *n_out = 0;
            return swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s", err.msg);
        }
        *n_out = 2;
    }
    return SWIM_EXIT_OK;
}

static int write_outputs(const char *cmd, const sweep_args *a, const point *pts,
                         swim_outfile *out, int n_out)
{
    swim_error err;
    int n = (int)a->steps;
    swim_outfile *all[2] = {&out[0], &out[1]};
    if (write_csv(out[0].f, pts, n) != 0 || (n_out > 1 && write_svg(out[1].f, a->param, pts, n) != 0)) {
        for (int i = 0; i < n_out; i++)
            swim_outfile_abort(all[i]);
        return swim_cli_error(cmd, SWIM_EXIT_RUN, "%s: write failed (no output changed)",
                              a->out_path ? a->out_path : "standard output");
    }
    if (swim_outfile_commit_all(all, n_out, &err) != SWIM_OK)
        return swim_cli_error(cmd, SWIM_EXIT_RUN, "%s (no output changed)", err.msg);
    return SWIM_EXIT_OK;
}

int swim_cmd_sweep(int argc, char **argv)
{
    const char *cmd = "sweep";
    sweep_args a = {0};
    int rc = parse_options(cmd, argc, argv, &a);
    if (rc != SWIM_EXIT_OK)
        return rc < 0 ? SWIM_EXIT_OK : rc;
    long n = a.steps;
    point *pts = calloc((size_t)n, sizeof *pts);
    swim_scenario *sc = malloc(sizeof *sc * (size_t)n);
    char(*assign)[300] = malloc(sizeof *assign * (size_t)n);
    if (!pts || !sc || !assign)
        rc = swim_cli_error(cmd, SWIM_EXIT_RUN, "out of memory");
    if (rc == SWIM_EXIT_OK)
        rc = load_values(cmd, &a, pts, sc, assign);
    swim_outfile out[2];
    int n_out = 0;
    if (rc == SWIM_EXIT_OK)
        rc = open_outputs(cmd, &a, out, &n_out);
    if (rc == SWIM_EXIT_OK) {
#pragma omp parallel for schedule(dynamic)
        for (long i = 0; i < n; i++)
            run_point(&sc[i], &pts[i]);
        for (long i = 0; i < n && rc == SWIM_EXIT_OK; i++)
            if (pts[i].status != SWIM_OK)
                rc = swim_cli_error(cmd, SWIM_EXIT_RUN, "%s = %g: integration failed at t = %.6g s: %s",
                                    a.param, pts[i].value, pts[i].t_fail,
                                    swim_status_string(pts[i].status));
    }
    if (rc == SWIM_EXIT_OK)
        rc = write_outputs(cmd, &a, pts, out, n_out);
    else
        for (int i = 0; i < n_out; i++)
            swim_outfile_abort(&out[i]);
    free(pts);
    free(sc);
    free(assign);
    return rc;
}
