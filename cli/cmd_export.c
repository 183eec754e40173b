/* swim export: the controller table for the firmware. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_common.h"
#include "swim_map_io.h"
#include "swim_table_io.h"

static const char *const help =
    "usage: swim export SCENARIO --map map.csv -o swim_table.h [--type q15|float]\n"
    "                   [--points N] [--asymmetries M] [-s section.key=value]...\n\n"
    "Tabulates the MPC's decision (omega1, omega2) with the scenario's\n"
    "[controller] settings over the heading error (N points from -180 to +180\n"
    "deg, default 33) and the asymmetry omega1 - omega2 of the gait just swum\n"
    "(M points over +-8 rad/s, 2^k + 1, default 9; 1 = the error alone), and\n"
    "writes a C99 header of\n"
    "static const tables for the\n"
    "firmware runtime (firmware/swim_fw.h) and the same table as CSV beside it\n"
    "(swim_table.csv). q15 (default) is fixed point for boards without an FPU.\n\n"
    "  -s, --set S.K=V   override a scenario key (repeatable)\n"
    "      --map F       the cycle-averaged map (must match the scenario)\n"
    "  -o, --output F    the header (.h); the CSV takes the same name, .csv\n"
    "      --type T      q15 or float\n"
    "      --points N    errors, 3 or more\n"
    "      --asymmetries M   1 or 2^k + 1 (N x M <= 1025)\n"
    "  -h, --help        this text\n";

int swim_cmd_export(int argc, char **argv)
{
    static const struct option opts[] = {
        {"set", required_argument, 0, 's'},  {"map", required_argument, 0, 'm'},
        {"output", required_argument, 0, 'o'}, {"type", required_argument, 0, 't'},
        {"points", required_argument, 0, 'n'}, {"asymmetries", required_argument, 0, 'a'},
        {"help", no_argument, 0, 'h'},
        {0, 0, 0, 0},
    };
    const char *cmd = "export";
    swim_cli_input in = {0};
    const char *map_path = NULL, *out = NULL, *type = "q15";
    long points = 33, asyms = 9;
    int c;
    swim_cli_getopt_start();
    while ((c = getopt_long(argc, argv, "s:o:h", opts, NULL)) != -1) {
        switch (c) {
        case 's':
            if (!swim_cli_add_override(cmd, &in, optarg))
                return SWIM_EXIT_USAGE;
            break;
        case 'm': map_path = optarg; break;
        case 'o': out = optarg; break;
        case 't': type = optarg; break;
        case 'n':
            if (!swim_parse_int(optarg, 3, SWIM_TABLE_MAX, &points))
                return swim_cli_error(cmd, SWIM_EXIT_USAGE, "--points needs a whole number in 3..%d",
                                      SWIM_TABLE_MAX);
            break;
        case 'a':
            if (!swim_parse_int(optarg, 1, SWIM_TABLE_MAX, &asyms) ||
                (asyms > 1 && ((asyms - 1) & (asyms - 2)) != 0))
                return swim_cli_error(cmd, SWIM_EXIT_USAGE, "--asymmetries needs 1 or 2^k + 1 "
                                      "(3, 5, 9, 17, ...)");
            break;
        case 'h': fputs(help, stdout); return SWIM_EXIT_OK;
        default:
            return swim_cli_bad_option(cmd, argv, optind);
        }
    }
    if (swim_cli_take_scenario(cmd, argc, argv, &in) != SWIM_EXIT_OK)
        return SWIM_EXIT_USAGE;
    if (!map_path)
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "--map map.csv is required");
    if (points * asyms > SWIM_TABLE_MAX)
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "--points x --asymmetries = %ld is more than %d",
                              points * asyms, SWIM_TABLE_MAX);
    size_t len = out ? strlen(out) : 0;
    if (len < 3 || strcmp(out + len - 2, ".h") != 0 || len > 900)
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "-o needs a header name ending in .h");
    swim_table_type ty;
    if (strcmp(type, "q15") == 0)
        ty = SWIM_TABLE_Q15;
    else if (strcmp(type, "float") == 0)
        ty = SWIM_TABLE_FLOAT;
    else
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "--type is q15 or float, not '%s'", type);

    swim_scenario *sc = malloc(sizeof *sc);
    swim_table *t = malloc(sizeof *t);
    int rc = !sc || !t ? swim_cli_error(cmd, SWIM_EXIT_RUN, "out of memory") : SWIM_EXIT_OK;
    if (rc == SWIM_EXIT_OK)
        rc = swim_cli_load(cmd, &in, sc);
    swim_map map;
    swim_error err;
    int have_map = 0;
    if (rc == SWIM_EXIT_OK) {
        if (swim_map_load(map_path, &sc->robot, &sc->servo, &map, &err) != SWIM_OK)
            rc = swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s", err.msg);
        else
            have_map = 1;
    }
    swim_turn_table turns;
    if (rc == SWIM_EXIT_OK && swim_turn_table_build(&turns, &map) != SWIM_OK)
        rc = swim_cli_error(cmd, SWIM_EXIT_RUN, "the map's inverse could not be built");
    if (rc == SWIM_EXIT_OK) {
        swim_status st = swim_table_generate(&map, &turns, &sc->mpc, (int)points, (int)asyms, t);
        if (st != SWIM_OK)
            rc = swim_cli_run_failed(cmd, st, 0);
    }
    /* refuse a table that would leave the servo's limits once quantised */
    double top = sc ? sc->servo.max_rate / sc->servo.amplitude : 0;
    for (int k = 0; rc == SWIM_EXIT_OK && k < t->n * t->m; k++) {
        double w[2] = {t->omega1[k], t->omega2[k]};
        for (int i = 0; i < 2 && rc == SWIM_EXIT_OK; i++) {
            double q = ty == SWIM_TABLE_Q15 ? swim_table_omega_of_q15(swim_table_omega_q15(w[i]))
                                            : (float)w[i];
            if (q > top * (1 + 1e-9)) /* rounding up past the limit: round down instead */
                q = ty == SWIM_TABLE_Q15 ? swim_table_omega_of_q15((int16_t)(swim_table_omega_q15(w[i]) - 1))
                                         : top;
            if (q > top * (1 + 1e-9) || !(q >= map.grid.omega_min - 1e-3))
                rc = swim_cli_error(cmd, SWIM_EXIT_RUN,
                                    "entry %d (%g rad/s) leaves the servo's range %g..%g rad/s",
                                    k, q, map.grid.omega_min, top);
            if (i == 0)
                t->omega1[k] = q;
            else
                t->omega2[k] = q;
        }
    }
    if (rc == SWIM_EXIT_OK) {
        char desc[300], csv[1000];
        snprintf(desc, sizeof desc, "mpc %s, horizon %d, weights heading %g cross %g cruise %g "
                 "change %g effort %g time %g", nlopt_algorithm_to_string(sc->mpc.algorithm),
                 sc->mpc.horizon, sc->mpc.w_heading, sc->mpc.w_cross, sc->mpc.w_cruise,
                 sc->mpc.w_change, sc->mpc.w_effort, sc->mpc.w_time);
        swim_table_meta meta = {ty, sc->path, map_path, swim_map_checksum(&map), &sc->robot,
                                sc->servo.amplitude, sc->servo.max_rate, desc};
        snprintf(csv, sizeof csv, "%.*s.csv", (int)(len - 2), out);
        if (swim_table_write_header(out, t, &meta, &err) != SWIM_OK ||
            swim_table_write_csv(csv, t, &meta, &err) != SWIM_OK)
            rc = swim_cli_error(cmd, SWIM_EXIT_RUN, "%s", err.msg);
        else
            fprintf(stderr, "table of %d x %d points (%s, %ld MPC fallbacks) written to %s and %s\n",
                    t->n, t->m, type, t->fallbacks, out, csv);
    }
    if (have_map)
        swim_map_free(&map);
    free(sc);
    free(t);
    return rc;
}
