/* swim fit: the robot's parameters from tracked experiments. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cli_common.h"
#include "swim_fit_file.h"
#include "swim_fit_plot.h"
#include "swim_fit_report.h"

static const char *const help =
    "usage: swim fit FIT.ini [-s section.key=value]... [-d OUTDIR]\n\n"
    "Fits robot keys to tracked experiments: weighted least squares of the full\n"
    "model's trajectory, at the track's instants, against the track (GSL's\n"
    "Levenberg-Marquardt, several starts, each by continuation over the tracks).\n\n"
    "FIT.ini has [robot] and [servo] as a scenario (the start values and the\n"
    "fixed ones), optionally [sim], and [fit]:\n"
    "  free = KEY KEY ...          robot keys to fit (default lift_coeff\n"
    "                              drag_coeff inertia_total)\n"
    "  bound = KEY LO HI           repeatable (default: the key's valid range)\n"
    "  experiment = SCEN.ini DATA.csv   repeatable, at least one; paths relative\n"
    "                              to FIT.ini. SCEN.ini gives [gait], [initial] and\n"
    "                              [disturbance] current_x, current_y; DATA.csv a\n"
    "                              header naming t,x,y[,theta] and one row a sample\n"
    "                              (s, m, rad; an empty cell is a missing sample)\n"
    "  position_sigma = 0.002      m, the tracker's noise: the weights\n"
    "  heading_sigma_deg = 1\n"
    "  starts = 4, stages = 3, max_iterations = 100, seed = 1, fd_step = 1e-4\n\n"
    "Writes to OUTDIR (default out/fit):\n"
    "  robot.ini   a [robot] section with every key, the fitted ones estimated\n"
    "  fit.json    parameters (value, stderr, initial, bound), correlation,\n"
    "              residual_rms, evaluations, converged, time_s, warnings\n"
    "  fit.svg     measured and fitted paths, heading, residuals\n\n"
    "  -s, --set S.K=V   override a key of FIT.ini (repeatable)\n"
    "  -d, --dir D       output folder (made if missing)\n"
    "  -h, --help        this text\n\n"
    "Exit 0 when the outputs are written (warnings, such as a nearly\n"
    "rank-deficient fit, are printed and in fit.json), 2 on bad input, 1 when the\n"
    "fit could not be done.\n";

enum { OUT_ROBOT, OUT_JSON, OUT_SVG, NOUT };
static const char *const out_names[NOUT] = {"robot.ini", "fit.json", "fit.svg"};

static double wall(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* On a terminal the line is rewritten as the fit goes; in a log, one line
 * per start and stage. */
typedef struct {
    int tty;
    int start, stage, iteration;
    double chi2;
} progress;

static void report_stage(const progress *p, int starts, int stages)
{
    fprintf(stderr, "%sfit: start %d/%d, stage %d/%d: %d iterations, chi-square %.6g%s",
            p->tty ? "\r" : "", p->start, starts, p->stage, stages, p->iteration, p->chi2,
            p->tty ? "   " : "\n");
}

static void on_progress(void *user, int start, int starts, int stage, int stages, int iteration,
                        double chi2)
{
    progress *p = user;
    if (!p->tty && p->start && (start != p->start || stage != p->stage))
        report_stage(p, starts, stages);
    p->start = start;
    p->stage = stage;
    p->iteration = iteration;
    p->chi2 = chi2;
    if (p->tty)
        report_stage(p, starts, stages);
}

static void say_result(const swim_fit_config *cfg, const swim_fit_result *r, double t,
                       const char *dir)
{
    fprintf(stderr, "fit: %d experiments, %ld values, %s after %d iterations (best of %d "
                    "starts), %.3g s\n",
            cfg->n_exp, r->n_obs, r->converged ? "converged" : "NOT converged", r->iterations,
            cfg->set.starts, t);
    for (int j = 0; j < cfg->set.n_free; j++)
        fprintf(stderr, "  %-18s %.6g +- %.3g (start %.6g)\n", cfg->set.key[j]->key, r->value[j],
                r->stderr_[j], r->initial[j]);
    fprintf(stderr, "residual rms: position %.4g m", r->rms_position_m);
    if (isfinite(r->rms_heading_deg))
        fprintf(stderr, ", heading %.4g deg", r->rms_heading_deg);
    fprintf(stderr, " (reduced chi-square %.3g)\n", r->chi2_reduced);
    for (int i = 0; i < r->n_warnings; i++)
        fprintf(stderr, "warning: %s\n", r->warning[i]);
    fprintf(stderr, "wrote %s/robot.ini, fit.json, fit.svg\n", dir);
}

/* The fitted model along every experiment, for the figure. */
static swim_status predictions(const swim_fit_config *cfg, const swim_fit_result *r,
                               swim_sample **model)
{
    for (int e = 0; e < cfg->n_exp; e++) {
        model[e] = malloc(sizeof **model * (size_t)cfg->exp[e].track.n);
        if (!model[e])
            return SWIM_ERR_NOMEM;
        swim_status st = swim_fit_predict(&r->robot, cfg->servo.amplitude, &cfg->set.sim,
                                          &cfg->exp[e], model[e]);
        if (st != SWIM_OK)
            return st;
    }
    return SWIM_OK;
}

static int write_outputs(const char *cmd, const swim_fit_config *cfg, const swim_fit_result *r,
                         double t, swim_outfile *out)
{
    swim_sample *model[SWIM_FIT_MAX_EXPERIMENTS] = {0};
    swim_status st = predictions(cfg, r, model);
    swim_error err;
    int rc = SWIM_EXIT_OK;
    if (st != SWIM_OK) {
        rc = swim_cli_error(cmd, SWIM_EXIT_RUN, "the fitted robot cannot swim an experiment: %s",
                            swim_status_string(st));
    } else {
        swim_fit_write_robot(out[OUT_ROBOT].f, cfg, r);
        char title[1200];
        snprintf(title, sizeof title, "swim fit %s", cfg->path);
        swim_outfile *all[NOUT] = {&out[0], &out[1], &out[2]};
        if (swim_fit_plot(out[OUT_SVG].f, cfg, (const swim_sample *const *)model, title) !=
            SWIM_OK)
            rc = swim_cli_error(cmd, SWIM_EXIT_RUN, "out of memory drawing fit.svg");
        else if (swim_fit_write_json(out[OUT_JSON].f, out[OUT_JSON].path, cfg, r, t, &err) !=
                     SWIM_OK ||
                 swim_outfile_commit_all(all, NOUT, &err) != SWIM_OK)
            rc = swim_cli_error(cmd, SWIM_EXIT_RUN, "%s (no output changed)", err.msg);
    }
    for (int e = 0; e < cfg->n_exp; e++)
        free(model[e]);
    return rc;
}

static int parse_options(int argc, char **argv, swim_cli_input *in, const char **dir)
{
    static const struct option opts[] = {
        {"set", required_argument, 0, 's'},
        {"dir", required_argument, 0, 'd'},
        {"help", no_argument, 0, 'h'},
        {0, 0, 0, 0},
    };
    const swim_cli_text texts[] = {{'d', dir}, {0, NULL}};
    return swim_cli_parse("fit", argc, argv, "s:d:h", opts, help, texts, NULL, NULL, in);
}

int swim_cmd_fit(int argc, char **argv)
{
    const char *cmd = "fit", *dir = "out/fit";
    swim_cli_input in = {0};
    int rc = parse_options(argc, argv, &in, &dir);
    if (rc != SWIM_EXIT_OK)
        return rc < 0 ? SWIM_EXIT_OK : rc;
    swim_fit_config *cfg = malloc(sizeof *cfg);
    if (!cfg)
        return swim_cli_error(cmd, SWIM_EXIT_RUN, "out of memory");
    swim_error err;
    if (swim_fit_config_load(in.scenario, in.overrides, in.n_overrides, cfg, &err) != SWIM_OK) {
        free(cfg);
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s", err.msg);
    }
    swim_outfile out[NOUT];
    if ((rc = swim_cli_open_outputs(cmd, dir, out_names, NOUT, out)) != SWIM_EXIT_OK) {
        swim_fit_config_free(cfg);
        free(cfg);
        return rc;
    }
    progress prog = {isatty(STDERR_FILENO), 0, 0, 0, 0};
    swim_fit_result res;
    char msg[400] = "";
    double t0 = wall();
    swim_status st = swim_fit_run(&cfg->robot, cfg->servo.amplitude, &cfg->set, cfg->exp,
                                  cfg->n_exp, on_progress, &prog, &res, msg, sizeof msg);
    double t = wall() - t0;
    if (prog.start)
        report_stage(&prog, cfg->set.starts, cfg->set.stages);
    if (prog.tty && prog.start)
        fputc('\n', stderr);
    if (st != SWIM_OK) {
        rc = st == SWIM_ERR_INVALID
                 ? swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s: %s", cfg->path, msg)
                 : swim_cli_error(cmd, SWIM_EXIT_RUN, "%s", swim_status_string(st));
        swim_cli_abort_outputs(out, NOUT);
    } else {
        rc = write_outputs(cmd, cfg, &res, t, out);
        if (rc != SWIM_EXIT_OK)
            swim_cli_abort_outputs(out, NOUT);
        else
            say_result(cfg, &res, t, dir);
    }
    swim_fit_result_free(&res);
    swim_fit_config_free(cfg);
    free(cfg);
    return rc;
}
