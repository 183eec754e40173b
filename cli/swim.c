/* swim: the swimctl command line, git style (swim COMMAND ...). */
#include <errno.h>
#include <stdio.h>
#include <string.h>

#include "cli_common.h"
#include "swim_names.h"
#include "swim_version.h"

typedef struct {
    const char *name;
    swim_cli_command run;
    const char *summary;
} command;

static const command commands[] = {
    {"simulate", swim_cmd_simulate, "run the full model open loop through a gait"},
    {"sweep", swim_cmd_sweep, "vary one scenario key and tabulate gait figures"},
    {"identify", swim_cmd_identify, "the cycle-averaged map of every gait, from the full model"},
    {"run", swim_cmd_run, "a waypoint scenario in closed loop against the full model"},
    {"fleet", swim_cmd_fleet, "several robots in one tank: formations, spacing, the current field"},
    {"export", swim_cmd_export, "the controller table for the firmware (C header and CSV)"},
    {"campaign", swim_cmd_campaign, "robustness over randomised variants, every controller"},
    {"campaign-merge", swim_cmd_campaign_merge, "join the shards of a campaign"},
    {"fit", swim_cmd_fit, "calibrate robot keys from tracked experiments"},
    {"drive", swim_cmd_drive, "swim a real robot: its serial port and a tracker's poses"},
    {"tank", swim_cmd_tank, "a virtual tank to test swim drive: the board in simavr on a pty"},
    {"identity", swim_cmd_identity, "what a board program for the scenario must say it was made for"},
};

static void usage(FILE *f)
{
    fputs("usage: swim COMMAND [ARGS]   (swim COMMAND --help, or swim help COMMAND, for each;\n"
          "                             swim help keys [SECTION] for the scenario's keys)\n"
          "       swim --version\n\n"
          "commands:\n", f);
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        fprintf(f, "  %-15s %s\n", commands[i].name, commands[i].summary);
    fputs("\nexit codes: 0 success, 1 the run failed, 2 bad usage or input (or a refusal),\n"
          "3 the course was not completed (swim run, swim drive, swim tank), 128 + the\n"
          "signal after SIGINT, SIGTERM, SIGHUP or SIGQUIT (swim drive: the robot\n"
          "stopped first)\n", f);
}

/* Whatever went to standard output must have arrived (a full disk behind
 * a redirection, a closed pipe): a command that wrote it fails if not. */
static int finish(int rc)
{
    errno = 0;
    int failed = fflush(stdout) != 0 || ferror(stdout);
    if (failed && (rc == SWIM_EXIT_OK || rc == SWIM_EXIT_INCOMPLETE)) {
        fprintf(stderr, "swim: writing standard output failed: %s\n",
                strerror(errno ? errno : EIO));
        return SWIM_EXIT_RUN;
    }
    return rc;
}

/* A command not known, with the one it most likely was. */
static int unknown_command(const char *name)
{
    char names[400] = "", hint[100];
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        snprintf(names + strlen(names), sizeof names - strlen(names), "%s%s", i ? ", " : "",
                 commands[i].name);
    swim_did_you_mean(name, names, hint, sizeof hint);
    fprintf(stderr, "swim: unknown command '%s'%s (see swim --help)\n", name, hint);
    return SWIM_EXIT_USAGE;
}

int main(int argc, char **argv)
{
    swim_outfile_guard();
    swim_outfile_guard_stdio();
    if (argc < 2) {
        usage(stderr);
        return SWIM_EXIT_USAGE;
    }
    if (strcmp(argv[1], "--version") == 0 || strcmp(argv[1], "-V") == 0) {
        printf("swim %s\n", swim_version());
        return finish(SWIM_EXIT_OK);
    }
    if (strcmp(argv[1], "help") == 0 && argc > 2 &&
        (strcmp(argv[2], "keys") == 0 || strcmp(argv[2], "scenario") == 0))
        return swim_help_keys(argc - 3, argv + 3);
    if (strcmp(argv[1], "help") == 0 && argc > 2) {
        /* swim help COMMAND: that command's --help */
        for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
            if (strcmp(argv[2], commands[i].name) == 0) {
                char *args[] = {argv[2], "--help", NULL};
                return finish(commands[i].run(2, args));
            }
        return unknown_command(argv[2]);
    }
    if (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0 ||
        strcmp(argv[1], "help") == 0) {
        usage(stdout);
        return finish(SWIM_EXIT_OK);
    }
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        if (strcmp(argv[1], commands[i].name) == 0)
            return finish(commands[i].run(argc - 1, argv + 1));
    return unknown_command(argv[1]);
}
