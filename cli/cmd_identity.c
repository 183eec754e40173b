/* swim identity: what a board program made for the scenario must say it
 * was made for, and how that is computed. */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_common.h"
#include "swim_checked.h"
#include "swim_params_file.h"
#include "swim_identity.h"
#include "swim_runner.h"

static const char *const help =
    "usage: swim identity SCENARIO [-s section.key=value]... [--text]\n\n"
    "Prints the identity a board program for the scenario has (make firmware\n"
    "builds it into the program, which says it in its HELLO; swim run, swim\n"
    "tank and swim drive refuse a program or a board whose identity differs),\n"
    "16 hex digits: the high 32 bits are the robot's, the FNV-1a hash (64 bits,\n"
    "its two halves xored) of the [robot] and [servo] keys' canonical text\n"
    "(--text prints it: the lines every output file's header begins with, in a\n"
    "fixed order), the low 32 the table's, the checksum of [controller] table's\n"
    "values folded the same way (0 when the scenario names no table: then only\n"
    "the robot part is checked). With [controller] firmware it says whether\n"
    "that program is the scenario's (exit 2 when not).\n\n"
    "  -s, --set S.K=V   override a scenario key (repeatable)\n"
    "      --text        print the canonical text the robot part hashes\n"
    "  -h, --help        this text\n";

static int own_option(void *user, int opt, const char *arg)
{
    (void)arg;
    if (opt == 't')
        *(int *)user = 1;
    return SWIM_EXIT_OK;
}

static int say_identity(const char *cmd, swim_scenario *sc, void *user)
{
    int text = *(const int *)user;
    uint64_t id;
    int check_table;
    swim_error err;
    swim_status st = swim_runner_identity(sc, &id, &check_table, &err);
    if (st != SWIM_OK)
        return swim_cli_error(cmd, st == SWIM_ERR_NOMEM ? SWIM_EXIT_RUN : SWIM_EXIT_USAGE, "%s",
                              err.msg);
    if (text)
        swim_params_write(stdout, &sc->robot, sc->servo.amplitude, sc->servo.max_rate);
    uint8_t b[8];
    swim_identity_to_bytes(id, b);
    printf("%016llx\n", (unsigned long long)id);
    fprintf(stderr, "swim %s: robot %08x (the [robot] and [servo] keys), table %08x (%s); a "
            "HELLO carries it as %02x %02x %02x %02x %02x %02x %02x %02x\n", cmd,
            (unsigned)swim_identity_robot_part(id), (unsigned)swim_identity_table_part(id),
            check_table ? sc->table_path : "no [controller] table: not checked", b[0], b[1],
            b[2], b[3], b[4], b[5], b[6], b[7]);
    if (sc->firmware_path[0]) {
        if (swim_run_check_program(sc, &err) != SWIM_OK)
            return swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s", err.msg);
        fprintf(stderr, "swim %s: %s is a program for this scenario\n", cmd, sc->firmware_path);
    }
    return SWIM_EXIT_OK;
}

int swim_cmd_identity(int argc, char **argv)
{
    const char *cmd = "identity";
    static const struct option opts[] = {
        {"set", required_argument, 0, 's'},
        {"text", no_argument, 0, 't'},
        {"help", no_argument, 0, 'h'},
        {0, 0, 0, 0},
    };
    swim_cli_input in = {0};
    int text = 0;
    int rc = swim_cli_parse(cmd, argc, argv, "s:h", opts, help, NULL, own_option, &text, &in);
    if (rc != SWIM_EXIT_OK)
        return rc < 0 ? SWIM_EXIT_OK : rc;
    return swim_cli_on_scenario(cmd, &in, say_identity, &text);
}
