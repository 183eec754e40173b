/* swim identify: the cycle-averaged map from the full model. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include <unistd.h>

#include "cli_common.h"
#include "swim_map_check.h"
#include "swim_map_io.h"

static const char *const help =
    "usage: swim identify SCENARIO [-s section.key=value]... -o map.csv [--validate]\n"
    "       swim identify SCENARIO [-s ...] --map map.csv --validate\n\n"
    "Finds the periodic steady state of every gait (omega1, omega2) on the [map]\n"
    "grid and writes what one steady cycle does (period, heading change,\n"
    "displacement, ...) with a table of the first cycle after a change of gait.\n"
    "The file records every parameter it was made from; loading it under other\n"
    "robot or servo parameters fails.\n\n"
    "  -s, --set S.K=V    override a scenario key (repeatable)\n"
    "  -o, --output F     write the map to F\n"
    "      --map F        validate an existing map instead of identifying one\n"
    "      --validate     compare the map's one-cycle-ahead predictions with the\n"
    "                     full model on gait sequences (random, small changes,\n"
    "                     jumps between straight and the strongest turns)\n"
    "      --cycles N     cycles per validation sequence (default 300)\n"
    "      --seed S       seed of the random sequences (default 1)\n"
    "  -h, --help         this text\n\n"
    "Exit 1 when a grid point did not converge (the map is not written: it\n"
    "could not be loaded; an existing file stays as it was) or the model fails.\n";

static double wall(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int validate(const char *cmd, const swim_map *map, const swim_scenario *sc,
                    int cycles, unsigned long seed)
{
    fprintf(stderr, "one-cycle-ahead prediction against the full model "
                    "(%d cycles a sequence, from the third); predictor 'map' is the\n"
                    "one the controller uses, 'steady' the steady cycles alone:\n", cycles);
    printf("sequence,predictor,cycles,heading_rms_deg,heading_max_deg,position_rms_m,"
           "position_max_m\n");
    for (int k = 0; k < SWIM_SEQ_COUNT; k++)
        for (int steady = 0; steady < 2; steady++) {
            swim_prediction_error e;
            swim_status st =
                (steady ? swim_map_check_sequence_steady : swim_map_check_sequence)(
                    map, &sc->sim, (swim_sequence_kind)k, cycles, seed + k, &e);
            if (st != SWIM_OK)
                return swim_cli_run_failed(cmd, st, 0);
            printf("%s,%s,%d,%.4f,%.4f,%.5f,%.5f\n", swim_sequence_names[k],
                   steady ? "steady" : "map", e.cycles, e.heading_rms * 180 / M_PI,
                   e.heading_max * 180 / M_PI, e.position_rms, e.position_max);
        }
    return SWIM_EXIT_OK;
}

/* Identifies the map and writes it to out_path (opened first, so that a
 * bad path costs nothing); the map stays in *map for validation. */
static int identify_and_write(const char *cmd, const swim_scenario *sc, const char *out_path,
                              swim_map *map)
{
    swim_error err;
    swim_outfile out;
    if (swim_outfile_open(&out, out_path, &err) != SWIM_OK)
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s", err.msg);
    double t0 = wall();
    swim_status st = swim_map_build(map, &sc->robot, sc->servo.amplitude, sc->servo.max_rate,
                                    &sc->map_grid, &sc->steady,
                                    isatty(2) ? swim_cli_progress : NULL, NULL);
    double t = wall() - t0;
    if (st != SWIM_OK) {
        swim_outfile_abort(&out);
        return swim_cli_run_failed(cmd, st, 0);
    }
    int n = map->n, total = n * n, conv = swim_map_converged_count(map);
    long cyc = 0;
    int most = 0;
    double worst = 0;
    for (int k = 0; k < total; k++) {
        cyc += map->point[k].cycles;
        most = map->point[k].cycles > most ? map->point[k].cycles : most;
        worst = fmax(worst, map->point[k].residual);
    }
    fprintf(stderr,
            "map %dx%d (omega %.4g..%.4g rad/s), %s: %d/%d converged, %.2f cycles a "
            "point (most %d), largest residual %.2g, %d h0 nodes, %.2f s\n",
            n, n, sc->map_grid.omega_min, sc->map_grid.omega_max,
            swim_steady_method_name(sc->steady.method), conv, total,
            (double)cyc / total, most, worst, sc->map_grid.h0_points, t);
    /* a map with unconverged points cannot be loaded: it replaces nothing */
    if (conv < total) {
        swim_outfile_abort(&out);
        swim_map_free(map);
        return swim_cli_error(cmd, SWIM_EXIT_RUN,
                              "%d points did not converge within %d cycles; %s not written",
                              total - conv, sc->steady.max_cycles, out_path);
    }
    if (swim_map_write_to(&out, map, &err) != SWIM_OK || swim_outfile_commit(&out, &err) != SWIM_OK) {
        swim_outfile_abort(&out);
        swim_map_free(map);
        return swim_cli_error(cmd, SWIM_EXIT_RUN, "%s", err.msg);
    }
    return SWIM_EXIT_OK;
}

typedef struct {
    const char *out_path, *map_path;
    int validate;
    long cycles, seed;
} identify_args;

static int identify_option(void *user, int opt, const char *arg)
{
    identify_args *a = user;
    const char *cmd = "identify";
    switch (opt) {
    case 'v': a->validate = 1; break;
    case 'c':
        if (!swim_parse_int(arg, 3, 1000000, &a->cycles))
            return swim_cli_error(cmd, SWIM_EXIT_USAGE, "--cycles needs a whole number in 3..1000000");
        break;
    default: /* 'r' */
        if (!swim_parse_int(arg, 0, 2147483647L, &a->seed))
            return swim_cli_error(cmd, SWIM_EXIT_USAGE, "--seed needs a whole number >= 0");
    }
    return SWIM_EXIT_OK;
}

int swim_cmd_identify(int argc, char **argv)
{
    static const struct option opts[] = {
        {"set", required_argument, 0, 's'},  {"output", required_argument, 0, 'o'},
        {"map", required_argument, 0, 'm'},  {"validate", no_argument, 0, 'v'},
        {"cycles", required_argument, 0, 'c'}, {"seed", required_argument, 0, 'r'},
        {"help", no_argument, 0, 'h'},       {0, 0, 0, 0},
    };
    const char *cmd = "identify";
    swim_cli_input in = {0};
    identify_args a = {NULL, NULL, 0, 300, 1};
    const swim_cli_text texts[] = {{'o', &a.out_path}, {'m', &a.map_path}, {0, NULL}};
    int rc = swim_cli_parse(cmd, argc, argv, "s:o:h", opts, help, texts, identify_option, &a, &in);
    if (rc != SWIM_EXIT_OK)
        return rc < 0 ? SWIM_EXIT_OK : rc;
    if (!a.out_path && !a.map_path)
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "-o map.csv is required");
    if (a.map_path && (a.out_path || !a.validate))
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "--map is for --validate, without -o");
    swim_scenario sc;
    if ((rc = swim_cli_load(cmd, &in, &sc)) != SWIM_EXIT_OK)
        return rc;
    swim_map map;
    swim_error err;
    if (a.map_path) {
        swim_status st = swim_map_load(a.map_path, &sc.robot, &sc.servo, &map, &err);
        if (st != SWIM_OK)
            return swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s", err.msg);
        rc = validate(cmd, &map, &sc, (int)a.cycles, (unsigned long)a.seed);
        swim_map_free(&map);
        return rc;
    }
    if ((rc = identify_and_write(cmd, &sc, a.out_path, &map)) != SWIM_EXIT_OK)
        return rc;
    if (a.validate)
        rc = validate(cmd, &map, &sc, (int)a.cycles, (unsigned long)a.seed);
    swim_map_free(&map);
    return rc;
}
