/* swim export: the controller table for the firmware. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_common.h"
#include "swim_map_cache.h"
#include "swim_map_io.h"
#include "swim_table_gen.h"
#include "swim_table_io.h"

static const char *const help =
    "usage: swim export SCENARIO [--map map.csv] -o swim_table.h [--type q15|float]\n"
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
    "      --map F       the cycle-averaged map (must match the scenario; default:\n"
    "                    identified for the scenario and cached, as swim run does)\n"
    "  -o, --output F    the header (.h); the CSV takes the same name, .csv\n"
    "      --type T      q15 or float\n"
    "      --points N    errors, 3 or more\n"
    "      --asymmetries M   1 or 2^k + 1 (N x M <= 1025)\n"
    "  -h, --help        this text\n";

typedef struct {
    swim_cli_input in;
    const char *map_path, *out;
    swim_table_type type;
    long points, asyms;
} export_args;

static int parse_type(const char *cmd, const char *text, swim_table_type *type)
{
    long k = swim_names_index(&swim_table_types, text);
    if (k < 0) {
        char names[40];
        swim_names_list(&swim_table_types, names, sizeof names);
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "--type is %s, not '%s'", names, text);
    }
    *type = (swim_table_type)k;
    return SWIM_EXIT_OK;
}

static int export_option(void *user, int opt, const char *arg)
{
    export_args *a = user;
    const char *cmd = "export";
    switch (opt) {
    case 't': return parse_type(cmd, arg, &a->type);
    case 'n':
        if (!swim_parse_int(arg, 3, SWIM_TABLE_MAX, &a->points))
            return swim_cli_error(cmd, SWIM_EXIT_USAGE, "--points needs a whole number in 3..%d",
                                  SWIM_TABLE_MAX);
        break;
    default: /* 'a' */
        if (!swim_parse_int(arg, 1, SWIM_TABLE_MAX, &a->asyms) ||
            (a->asyms > 1 && ((a->asyms - 1) & (a->asyms - 2)) != 0))
            return swim_cli_error(cmd, SWIM_EXIT_USAGE, "--asymmetries needs 1 or 2^k + 1 "
                                  "(3, 5, 9, 17, ...)");
    }
    return SWIM_EXIT_OK;
}

/* -1 after --help. */
static int parse_options(const char *cmd, int argc, char **argv, export_args *a)
{
    static const struct option opts[] = {
        {"set", required_argument, 0, 's'},  {"map", required_argument, 0, 'm'},
        {"output", required_argument, 0, 'o'}, {"type", required_argument, 0, 't'},
        {"points", required_argument, 0, 'n'}, {"asymmetries", required_argument, 0, 'a'},
        {"help", no_argument, 0, 'h'},
        {0, 0, 0, 0},
    };
    const swim_cli_text texts[] = {{'m', &a->map_path}, {'o', &a->out}, {0, NULL}};
    int rc = swim_cli_parse(cmd, argc, argv, "s:o:h", opts, help, texts, export_option, a,
                            &a->in);
    if (rc != SWIM_EXIT_OK)
        return rc;
    if (a->points * a->asyms > SWIM_TABLE_MAX)
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "--points x --asymmetries = %ld is more than %d",
                              a->points * a->asyms, SWIM_TABLE_MAX);
    size_t len = a->out ? strlen(a->out) : 0;
    if (len < 3 || strcmp(a->out + len - 2, ".h") != 0 || len > 900)
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "-o needs a header name ending in .h");
    return SWIM_EXIT_OK;
}

/* The table of the scenario's MPC on the map, as the board stores it. */
static int make_table(const char *cmd, const export_args *a, const swim_scenario *sc,
                      const swim_map *map, swim_table *t, swim_table_values *v)
{
    swim_turn_table turns;
    if (swim_turn_table_build(&turns, map) != SWIM_OK)
        return swim_cli_error(cmd, SWIM_EXIT_RUN, "the map's inverse could not be built");
    swim_status st = swim_table_generate(map, &turns, &swim_scenario_mpc(sc)->mpc, (int)a->points,
                                         (int)a->asyms, t);
    if (st != SWIM_OK)
        return swim_cli_run_failed(cmd, st, 0);
    int bad;
    double value, top = sc->servo.max_rate / sc->servo.amplitude;
    if (swim_table_quantise(t, a->type, map->grid.omega_min, top, v, &bad, &value) != SWIM_OK)
        return swim_cli_error(cmd, SWIM_EXIT_RUN,
                              "entry %d (%g rad/s) leaves the servo's range %g..%g rad/s", bad,
                              value, map->grid.omega_min, top);
    return SWIM_EXIT_OK;
}

/* The header and its CSV twin, opened before the work: both or neither. */
static int open_outputs(const char *cmd, const export_args *a, swim_outfile *out)
{
    char csv[SWIM_OUTFILE_PATH];
    swim_error err;
    if ((size_t)snprintf(csv, sizeof csv, "%.*s.csv", (int)(strlen(a->out) - 2), a->out) >=
        sizeof csv)
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s: path too long", a->out);
    if (swim_outfile_open(&out[0], a->out, &err) != SWIM_OK)
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s", err.msg);
    if (swim_outfile_open(&out[1], csv, &err) != SWIM_OK) {
        swim_outfile_abort(&out[0]);
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s", err.msg);
    }
    return SWIM_EXIT_OK;
}

static int write_table(const char *cmd, const export_args *a, const swim_scenario *sc,
                       const swim_map *map, const swim_table *t, const swim_table_values *v,
                       swim_outfile *out)
{
    char desc[300], csv[SWIM_OUTFILE_PATH];
    const swim_mpc_settings *m = &swim_scenario_mpc(sc)->mpc;
    snprintf(desc, sizeof desc, "mpc %s, horizon %d, weights heading %g cross %g cruise %g "
             "change %g effort %g time %g", nlopt_algorithm_to_string(m->algorithm),
             m->horizon, m->w_heading, m->w_cross, m->w_cruise, m->w_change, m->w_effort,
             m->w_time);
    swim_table_meta meta = {sc->path, a->map_path ? a->map_path : "(the map cache)",
                            swim_map_checksum(map), &sc->robot,
                            sc->servo.amplitude, sc->servo.max_rate, desc};
    snprintf(csv, sizeof csv, "%s", out[1].path);
    swim_error err;
    swim_table_write_header(out[0].f, v, &meta);
    swim_outfile *both[2] = {&out[0], &out[1]};
    if (swim_table_write_csv(out[1].f, v, &meta) != SWIM_OK) {
        swim_outfile_abort(&out[0]);
        swim_outfile_abort(&out[1]);
        return swim_cli_error(cmd, SWIM_EXIT_RUN, "out of memory");
    }
    if (swim_outfile_commit_all(both, 2, &err) != SWIM_OK)
        return swim_cli_error(cmd, SWIM_EXIT_RUN, "%s (no output changed)", err.msg);
    fprintf(stderr, "table of %d x %d points (%s, %ld MPC fallbacks) written to %s and %s\n",
            t->n, t->m, swim_table_type_name(a->type), t->fallbacks, a->out, csv);
    return SWIM_EXIT_OK;
}

int swim_cmd_export(int argc, char **argv)
{
    const char *cmd = "export";
    export_args a = {.type = SWIM_TABLE_Q15, .points = 33, .asyms = 9};
    int rc = parse_options(cmd, argc, argv, &a);
    if (rc != SWIM_EXIT_OK)
        return rc < 0 ? SWIM_EXIT_OK : rc;
    swim_scenario *sc = malloc(sizeof *sc);
    swim_table *t = malloc(sizeof *t);
    swim_table_values *v = malloc(sizeof *v);
    rc = !sc || !t || !v ? swim_cli_error(cmd, SWIM_EXIT_RUN, "out of memory") : SWIM_EXIT_OK;
    if (rc == SWIM_EXIT_OK)
        rc = swim_cli_load(cmd, &a.in, sc);
    swim_outfile out[2];
    int opened = rc == SWIM_EXIT_OK && (rc = open_outputs(cmd, &a, out)) == SWIM_EXIT_OK;
    swim_map map;
    if (rc == SWIM_EXIT_OK && (rc = swim_cli_obtain_map(cmd, sc, a.map_path, &map)) == SWIM_EXIT_OK) {
        if ((rc = make_table(cmd, &a, sc, &map, t, v)) == SWIM_EXIT_OK)
            rc = write_table(cmd, &a, sc, &map, t, v, out);
        swim_map_free(&map);
    }
    if (opened && rc != SWIM_EXIT_OK) {
        swim_outfile_abort(&out[0]);
        swim_outfile_abort(&out[1]);
    }
    free(sc);
    free(t);
    free(v);
    return rc;
}
