/* What every subcommand shares: exit codes, error lines, scenario loading
 * with -s overrides, and the atomic output files. */
#ifndef SWIM_CLI_COMMON_H
#define SWIM_CLI_COMMON_H

#include "swim_outfile.h"
#include "swim_scenario.h"

/* 3: swim run swam but did not complete the course (max_time, no_progress). */
enum { SWIM_EXIT_OK = 0, SWIM_EXIT_RUN = 1, SWIM_EXIT_USAGE = 2, SWIM_EXIT_INCOMPLETE = 3 };

#define SWIM_CLI_MAX_OVERRIDES 256

typedef struct {
    const char *scenario;
    const char *overrides[SWIM_CLI_MAX_OVERRIDES];
    int n_overrides;
} swim_cli_input;

/* Prints "swim CMD: message" on stderr; returns the exit code given. */
int swim_cli_error(const char *cmd, int code, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Resets getopt for a command's own options (errors are ours to print). */
void swim_cli_getopt_start(void);

/* The one SCENARIO argument left after the options; prints the error and
 * returns SWIM_EXIT_USAGE when there is not exactly one. */
int swim_cli_take_scenario(const char *cmd, int argc, char **argv, swim_cli_input *in);

/* Adds a -s override; when there are too many, prints the error line and
 * returns 0. */
int swim_cli_add_override(const char *cmd, swim_cli_input *in, const char *assignment);

/* Loads the scenario with its overrides; on failure prints the error line
 * and returns SWIM_EXIT_USAGE, else SWIM_EXIT_OK. */
int swim_cli_load(const char *cmd, const swim_cli_input *in, swim_scenario *sc);

/* A progress bar on stderr (callers pass it only when stderr is a
 * terminal); its signature is swim_map_progress's. */
void swim_cli_progress(void *user, const char *stage, int done, int total);

/* Opens the outputs names[0..n) in dir (made if missing), all or none;
 * prints the error and returns SWIM_EXIT_USAGE when one cannot be. */
int swim_cli_open_outputs(const char *cmd, const char *dir, const char *const *names, int n,
                          swim_outfile *out);
void swim_cli_abort_outputs(swim_outfile *out, int n);

/* mkdir -p; 0 on success. */
int swim_cli_make_dirs(const char *path);

/* "-s" and the error for an unknown option, shared by every command. */
int swim_cli_bad_option(const char *cmd, char **argv, int next);

/* Human-readable integration failure with the time it happened. */
int swim_cli_run_failed(const char *cmd, swim_status st, double t);

typedef int (*swim_cli_command)(int argc, char **argv);
int swim_cmd_simulate(int argc, char **argv);
int swim_cmd_sweep(int argc, char **argv);
int swim_cmd_identify(int argc, char **argv);
int swim_cmd_run(int argc, char **argv);
int swim_cmd_export(int argc, char **argv);
int swim_cmd_campaign(int argc, char **argv);
int swim_cmd_campaign_merge(int argc, char **argv);
int swim_cmd_fit(int argc, char **argv);

#endif
