/* What every subcommand shares: exit codes, error lines, scenario loading
 * with -s overrides, and the atomic output files. */
#ifndef SWIM_CLI_COMMON_H
#define SWIM_CLI_COMMON_H

#include <stdio.h>

#include "swim_fleet.h"
#include "swim_outfile.h"
#include "swim_scenario.h"
#include "swim_session.h"

/* 3: swim run swam but did not complete the course (max_time, no_progress). */
enum { SWIM_EXIT_OK = 0, SWIM_EXIT_RUN = 1, SWIM_EXIT_USAGE = 2, SWIM_EXIT_INCOMPLETE = 3 };

#define SWIM_CLI_MAX_OVERRIDES 256

typedef struct {
    const char *scenario;
    const char *overrides[SWIM_CLI_MAX_OVERRIDES];
    int n_overrides;
} swim_cli_input;

/* swim help keys [SECTION] [--markdown]: the scenario's keys. */
int swim_help_keys(int argc, char **argv);

/* Writes text with its control bytes as escapes (\n, \t, \xHH). */
void swim_cli_put_safe(FILE *f, const char *text);

/* -o and --svg (svg may be NULL): SWIM_EXIT_OK, or the error line and
 * SWIM_EXIT_USAGE when they name one file (the same inode, or the same
 * path in the same folder for files not there yet; "-" is standard
 * output), so that one would be lost. */
int swim_cli_distinct_outputs(const char *cmd, const char *out, const char *svg);

/* Prints "swim CMD: message" on stderr (control bytes escaped: one line,
 * whatever a user's file held); returns the exit code given. */
int swim_cli_error(const char *cmd, int code, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

struct option;

/* One of a command's own options: stores what it means in user, or prints
 * the error line and returns an exit code. */
typedef int (*swim_cli_option_fn)(void *user, int opt, const char *arg);

/* An option whose argument is kept as it is (a path); a list of them ends
 * with opt 0. */
typedef struct {
    int opt;
    const char **value;
} swim_cli_text;

/* A command's options with getopt_long (longopts: the command's table):
 * -s/--set into in's overrides, -h/--help prints help and returns -1, an
 * unknown option is refused (exit 2), those in texts keep their argument,
 * the command's others go to own (may be NULL); then, when in is given,
 * the one SCENARIO argument into it. SWIM_EXIT_OK, -1 after --help, or an
 * exit code. */
int swim_cli_parse(const char *cmd, int argc, char **argv, const char *shortopts,
                   const struct option *longopts, const char *help, const swim_cli_text *texts,
                   swim_cli_option_fn own, void *user, swim_cli_input *in);

/* The one SCENARIO argument left after the options; prints the error and
 * returns SWIM_EXIT_USAGE when there is not exactly one. */
int swim_cli_take_scenario(const char *cmd, int argc, char **argv, swim_cli_input *in);

/* Adds a -s override; when there are too many, prints the error line and
 * returns 0. */
int swim_cli_add_override(const char *cmd, swim_cli_input *in, const char *assignment);

/* A command on its scenario: loaded with its overrides into a scenario of
 * its own (freed after), then fn(cmd, scenario, user); fn's exit code, or
 * the loading's (its error line printed). */
int swim_cli_on_scenario(const char *cmd, const swim_cli_input *in,
                         int (*fn)(const char *cmd, swim_scenario *sc, void *user), void *user);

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
/* Whether those outputs could be opened, changing nothing (no folder made):
 * dir a folder, or missing below a folder that takes new entries; no name
 * in it a folder. Prints the error and returns SWIM_EXIT_USAGE when not. */
int swim_cli_check_outputs(const char *cmd, const char *dir, const char *const *names, int n);


/* "-s" and the error for an unknown option, shared by every command. */
int swim_cli_bad_option(const char *cmd, char **argv, int next);

/* The map of the scenario (swim_map_obtain: given, cached, or identified),
 * its notes and progress on stderr; prints the error line and returns an
 * exit code. */
int swim_cli_obtain_map(const char *cmd, const swim_scenario *sc, const char *map_path,
                        swim_map *map);

/* What a run says, printed for command cmd: notes and a drive's lines a
 * cycle as "swim CMD: text", warnings as "swim CMD: warning: text", the
 * run's last line as it is, the map's progress as a bar on a terminal. */
swim_voice swim_cli_voice(const char *cmd);

/* A session's end as the command's exit code (0 completed, 3 not, 1
 * failed, 2 refused), with its error line for the last three but 3. */
int swim_cli_session_exit(const char *cmd, swim_session_end end, const swim_session *s);
/* The same for an end told by why (a fleet's). */
int swim_cli_end_exit(const char *cmd, swim_session_end end, const char *why);

/* Human-readable integration failure with the time it happened. */
int swim_cli_run_failed(const char *cmd, swim_status st, double t);

typedef int (*swim_cli_command)(int argc, char **argv);
int swim_cmd_simulate(int argc, char **argv);
int swim_cmd_sweep(int argc, char **argv);
int swim_cmd_identify(int argc, char **argv);
int swim_cmd_run(int argc, char **argv);
int swim_cmd_fleet(int argc, char **argv);
/* A fleet swum (swim fleet, or a fleet's swim drive with o->live): its
 * one line at the end (not for a dry run), and the exit code. */
int swim_cli_fleet(const char *cmd, const swim_cli_input *in, const swim_fleet_options *o);
int swim_cmd_export(int argc, char **argv);
int swim_cmd_campaign(int argc, char **argv);
int swim_cmd_campaign_merge(int argc, char **argv);
int swim_cmd_fit(int argc, char **argv);
int swim_cmd_drive(int argc, char **argv);
int swim_cmd_tank(int argc, char **argv);
int swim_cmd_identity(int argc, char **argv);

#endif
