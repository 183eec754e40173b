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
    "usage: swim fit FIT.ini [-s section.key=value]... [-d OUTDIR] [--suggest]\n\n"
    "Fits robot keys to tracked experiments: weighted least squares of the full\n"
    "model's trajectory, at the track's instants, against the track (GSL's\n"
    "Levenberg-Marquardt, several starts, each by continuation over the tracks).\n\n"
    "FIT.ini has [robot] and [servo] as a scenario (the start values and the\n"
    "fixed ones), optionally [sim], and [fit]:\n"
    "  free = KEY KEY ...          robot keys to fit (default lift_coeff\n"
    "                              drag_coeff inertia_total); max_rate (the\n"
    "                              servo's, also servo_rate), phi_offset,\n"
    "                              current_x, current_y; start_pose (each\n"
    "                              experiment's start: start_x_1, start_y_1,\n"
    "                              start_heading_1, ...); and time_offset\n"
    "                              (the tracker's clock, one for every\n"
    "                              experiment) or time_offset_each (one each:\n"
    "                              time_offset_1, _2, ...)\n"
    "  bound = KEY LO HI           repeatable (default: the key's valid range;\n"
    "                              a time offset's -0.5 0.5 s)\n"
    "  time_offset = 0             s: the pose stamped t was taken at gait time\n"
    "                              t + time_offset (a clock behind the servo's:\n"
    "                              > 0; stamps taken on arrival: < 0); fixed, or\n"
    "                              the start of the free ones\n"
    "  experiment = SCEN.ini DATA.csv   repeatable, at least one; paths relative\n"
    "                              to FIT.ini. SCEN.ini gives [gait], [initial] and\n"
    "                              [disturbance] current_x, current_y, and a\n"
    "                              board's [record] (servo.csv: its pulses, which\n"
    "                              drive the model through the servo model);\n"
    "                              DATA.csv a header naming t,x,y[,theta][,phi]\n"
    "                              and one row a sample (s, m, rad; an empty cell\n"
    "                              is a missing sample; t < 0: at rest at the start;\n"
    "                              a phi column drives the model's phi)\n"
    "  position_sigma = 0.002      m, the tracker's noise: the weights\n"
    "  heading_sigma_deg = 1\n"
    "  starts = 4, stages = 3, max_iterations = 100, seed = 1, fd_step = 1e-4\n\n"
    "Writes to OUTDIR (default out/fit):\n"
    "  robot.ini   a [robot] section with every key, the fitted ones estimated\n"
    "              (NOT TRUSTED on its first line when the model misfits)\n"
    "  fit.json    parameters (value, stderr, initial, bound), correlation,\n"
    "              residual_rms, evaluations, converged, time_s, warnings\n"
    "  fit.svg     the table of estimates, the chi-square and the warnings;\n"
    "              measured and fitted paths, heading, residuals with sigma bands\n"
    "  suggest.csv with --suggest: the candidate experiments, best first\n\n"
    "Warnings: a key at its bound (held there for the others' errors), a key\n"
    "the data do not see, keys seen only together (rank), a key known to worse\n"
    "than 25 %, a chi-square beyond its 0.1 % quantile (naming the experiment\n"
    "and channel that misfit most), residuals correlated in time.\n\n"
    "  -s, --set S.K=V   override a key of FIT.ini (repeatable)\n"
    "  -d, --dir D       output folder (made if missing)\n"
    "      --suggest     after the fit, rank candidate experiments (gaits the\n"
    "                    servo allows at 6, 12 and 24 cycles) by how far each\n"
    "                    would shrink the determinant of the covariance; the\n"
    "                    table on standard output and in suggest.csv\n"
    "  -h, --help        this text\n\n"
    "Exit 0 when the outputs are written (warnings are printed and in\n"
    "fit.json), 2 on bad input (positions that would make the robot swim\n"
    "metres a second among it: mm or cm read as m), 1 when the fit could not\n"
    "be done (sigmas below what a tracker resolves, a chi-square that is not\n"
    "finite, no start accepted): then nothing is written.\n";

enum { OUT_ROBOT, OUT_JSON, OUT_SVG, OUT_SUGGEST, NOUT };
static const char *const out_names[NOUT] = {"robot.ini", "fit.json", "fit.svg", "suggest.csv"};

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
                       const char *dir, int suggest)
{
    fprintf(stderr, "fit: %d experiment%s, %ld values, %s after %d iteration%s (best of %d "
                    "start%s), %.3g s\n",
            cfg->n_exp, cfg->n_exp == 1 ? "" : "s", r->n_obs,
            r->converged ? "converged" : "NOT converged", r->iterations,
            r->iterations == 1 ? "" : "s", cfg->set.starts, cfg->set.starts == 1 ? "" : "s", t);
    for (int j = 0; j < cfg->set.n_free; j++)
        fprintf(stderr, "  %-18s %.6g +- %.3g (start %.6g)\n", swim_fit_name(&cfg->set, j), r->value[j],
                r->stderr_[j], r->initial[j]);
    fprintf(stderr, "residual rms: position %.4g m", r->rms_position_m);
    if (isfinite(r->rms_heading_deg))
        fprintf(stderr, ", heading %.4g deg", r->rms_heading_deg);
    fprintf(stderr, " (reduced chi-square %.3g)\n", r->chi2_reduced);
    for (int i = 0; i < r->n_warnings; i++)
        fprintf(stderr, "warning: %s\n", r->warning[i]);
    fprintf(stderr, "wrote %s/robot.ini, fit.json, fit.svg%s\n", dir,
            suggest ? ", suggest.csv" : "");
}

/* The fitted model along every experiment, for the figure. */
static swim_status predictions(const swim_fit_config *cfg, const swim_fit_result *r,
                               swim_sample **model)
{
    for (int e = 0; e < cfg->n_exp; e++) {
        model[e] = malloc(sizeof **model * (size_t)cfg->exp[e].track.n);
        if (!model[e])
            return SWIM_ERR_NOMEM;
        swim_fit_extras ex;
        swim_fit_result_extras(&cfg->set, r, &ex);
        swim_pose start = swim_fit_start_with(&cfg->set, r->value, &cfg->exp[e].start, e);
        swim_status st = swim_fit_predict_with(&r->robot, cfg->servo.amplitude, &cfg->set.sim,
                                               &ex, &cfg->exp[e], &start,
                                               swim_fit_result_offset(&cfg->set, r, e), model[e]);
        if (st != SWIM_OK)
            return st;
    }
    return SWIM_OK;
}

/* The candidates on standard output, best first, and into suggest.csv. */
static void write_suggestions(FILE *csv, const swim_fit_config *cfg, const swim_fit_result *r,
                              const swim_fit_candidate *c, int n)
{
    const swim_fit_settings *set = &cfg->set;
    printf("Candidate experiments for the next swim (from rest, still water; tracked as the "
           "data were),\nranked by det(covariance with it) / det(covariance now):\n\n");
    printf("rank  omega1  omega2  cycles  time (s)  det ratio  stderr x");
    for (int j = 0; j < set->n_free; j++)
        if (r->held[j] == SWIM_FIT_ESTIMATED)
            printf("  %14.14s", swim_fit_name(set, j));
    printf("\n");
    fputs("rank,omega1,omega2,cycles,duration_s,det_ratio,stderr_shrink", csv);
    for (int j = 0; j < set->n_free; j++)
        fprintf(csv, ",stderr_%s", swim_fit_name(set, j));
    fputc('\n', csv);
    printf("now                                                   ");
    for (int j = 0; j < set->n_free; j++)
        if (r->held[j] == SWIM_FIT_ESTIMATED)
            printf("  %14.4g", r->stderr_[j]);
    printf("\n");
    for (int i = 0; i < n; i++) {
        printf("%4d  %6.3g  %6.3g  %6d  %8.1f  %9.3g  %8.3f", i + 1, c[i].omega1, c[i].omega2,
               c[i].cycles, c[i].duration_s, c[i].det_ratio, c[i].stderr_shrink);
        fprintf(csv, "%d,%.6g,%.6g,%d,%.6g,%.6g,%.6g", i + 1, c[i].omega1, c[i].omega2,
                c[i].cycles, c[i].duration_s, c[i].det_ratio, c[i].stderr_shrink);
        for (int j = 0; j < set->n_free; j++) {
            if (r->held[j] == SWIM_FIT_ESTIMATED)
                printf("  %14.4g", c[i].stderr_[j]);
            if (isfinite(c[i].stderr_[j]))
                fprintf(csv, ",%.6g", c[i].stderr_[j]);
            else
                fputc(',', csv);
        }
        printf("\n");
        fputc('\n', csv);
    }
    if (n > 0)
        printf("\nThe best as an experiment's scenario:\n[gait]\nomega1 = %g\nomega2 = %g\n"
               "cycles = %d\n", c[0].omega1, c[0].omega2, c[0].cycles);
}

static int write_outputs(const char *cmd, const swim_fit_config *cfg, const swim_fit_result *r,
                         double t, const swim_fit_candidate *cand, int n_cand, swim_outfile *out,
                         int nout)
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
        swim_outfile *all[NOUT] = {&out[0], &out[1], &out[2], &out[3]};
        if (nout > OUT_SUGGEST)
            write_suggestions(out[OUT_SUGGEST].f, cfg, r, cand, n_cand);
        if (swim_fit_plot(out[OUT_SVG].f, cfg, r, (const swim_sample *const *)model, title) !=
            SWIM_OK)
            rc = swim_cli_error(cmd, SWIM_EXIT_RUN, "out of memory drawing fit.svg");
        else if (swim_fit_write_json(out[OUT_JSON].f, out[OUT_JSON].path, cfg, r, t, &err) !=
                     SWIM_OK ||
                 swim_outfile_commit_all(all, nout, &err) != SWIM_OK)
            rc = swim_cli_error(cmd, SWIM_EXIT_RUN, "%s (no output changed)", err.msg);
    }
    for (int e = 0; e < cfg->n_exp; e++)
        free(model[e]);
    return rc;
}

enum { OPT_SUGGEST = 1000 };

static int own_option(void *user, int opt, const char *arg)
{
    (void)arg;
    if (opt == OPT_SUGGEST)
        *(int *)user = 1;
    return SWIM_EXIT_OK;
}

static int parse_options(int argc, char **argv, swim_cli_input *in, const char **dir,
                         int *suggest)
{
    static const struct option opts[] = {
        {"set", required_argument, 0, 's'},
        {"dir", required_argument, 0, 'd'},
        {"suggest", no_argument, 0, OPT_SUGGEST},
        {"help", no_argument, 0, 'h'},
        {0, 0, 0, 0},
    };
    const swim_cli_text texts[] = {{'d', dir}, {0, NULL}};
    return swim_cli_parse("fit", argc, argv, "s:d:h", opts, help, texts, own_option, suggest, in);
}

int swim_cmd_fit(int argc, char **argv)
{
    const char *cmd = "fit", *dir = "out/fit";
    swim_cli_input in = {0};
    int suggest = 0;
    int rc = parse_options(argc, argv, &in, &dir, &suggest);
    int nout = suggest ? NOUT : NOUT - 1;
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
    char msg[400] = "";
    if (swim_fit_check_sigmas(&cfg->set, msg, sizeof msg) != SWIM_OK) {
        rc = swim_cli_error(cmd, SWIM_EXIT_RUN, "%s: %s (nothing written)", cfg->path, msg);
        swim_fit_config_free(cfg);
        free(cfg);
        return rc;
    }
    swim_outfile out[NOUT];
    if ((rc = swim_cli_open_outputs(cmd, dir, out_names, nout, out)) != SWIM_EXIT_OK) {
        swim_fit_config_free(cfg);
        free(cfg);
        return rc;
    }
    progress prog = {isatty(STDERR_FILENO), 0, 0, 0, 0};
    swim_fit_result res;
    double t0 = wall();
    swim_status st = swim_fit_run(&cfg->robot, cfg->servo.amplitude, &cfg->set, cfg->exp,
                                  cfg->n_exp, on_progress, &prog, &res, msg, sizeof msg);
    double t = wall() - t0;
    if (prog.start)
        report_stage(&prog, cfg->set.starts, cfg->set.stages);
    if (prog.tty && prog.start)
        fputc('\n', stderr);
    if (st != SWIM_OK) {
        rc = st == SWIM_ERR_INVALID ? swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s: %s", cfg->path, msg)
             : msg[0] ? swim_cli_error(cmd, SWIM_EXIT_RUN, "%s: %s (nothing written)", cfg->path, msg)
                      : swim_cli_error(cmd, SWIM_EXIT_RUN, "%s", swim_status_string(st));
        swim_cli_abort_outputs(out, nout);
    } else {
        swim_fit_candidate *cand = NULL;
        int n_cand = 0;
        if (suggest) {
            cand = malloc(sizeof *cand * (size_t)swim_fit_suggest_count());
            st = cand ? swim_fit_suggest(&res.robot, &cfg->servo, &cfg->set, cfg->exp, cfg->n_exp,
                                         &res, cand, &n_cand, msg, sizeof msg)
                      : SWIM_ERR_NOMEM;
            if (st != SWIM_OK)
                rc = swim_cli_error(cmd, SWIM_EXIT_RUN, "--suggest: %s (nothing written)",
                                    st == SWIM_ERR_NOMEM ? "out of memory" : msg);
        }
        if (rc == SWIM_EXIT_OK)
            rc = write_outputs(cmd, cfg, &res, t, cand, n_cand, out, nout);
        if (rc != SWIM_EXIT_OK)
            swim_cli_abort_outputs(out, nout);
        else
            say_result(cfg, &res, t, dir, suggest);
        free(cand);
    }
    swim_fit_result_free(&res);
    swim_fit_config_free(cfg);
    free(cfg);
    return rc;
}
