/* swim fleet: several robots in one tank, in formation, against the full model. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "cli_common.h"
#include "swim_fleet.h"

static const char *const help =
    "usage: swim fleet SCENARIO [-s section.key=value]... [-d OUTDIR] [--map map.csv]\n\n"
    "Swims a fleet: every [fleet] robot = X Y THETA_DEG, each with its own\n"
    "controller (the scenario's [controller], the MPC with its estimator by\n"
    "default) and its own full model, in one water ([disturbance]). The\n"
    "[waypoints] are the path of the formation's reference point; each wp\n"
    "may name the [formation NAME] the fleet takes from there on (the first\n"
    "must) and hold=T, a time to hold station there. Robots are assigned to\n"
    "slots by the least total squared distance (Hungarian) at every change,\n"
    "and keep [fleet] separation between centres (reciprocal velocity\n"
    "obstacles on the neighbours' wanted velocities).\n"
    "Writes to OUTDIR (default out/fleet):\n"
    "  robot1/ ...       each robot's swim run files (cycles.csv, summary.json, ...)\n"
    "  summary.json      completed, time_s, min_separation_m, contacts,\n"
    "                    formation_error_rms_m, station_error_rms_m,\n"
    "                    current_field_rms_m_s, each robot's crosstrack_rms_m\n"
    "  current_field.csv the fleet's estimate of the current on a grid over\n"
    "                    the tank, the true current, its standard deviation\n"
    "  plot.svg          the paths and formations, the separations over time,\n"
    "                    the estimated current field against the true one\n\n"
    "  -s, --set S.K=V   override a scenario key (repeatable)\n"
    "  -d, --dir D       output folder (made if missing)\n"
    "      --map F       the cycle-averaged map (default: identified and cached)\n"
    "  -h, --help        this text\n\n"
    "Exit 0 when the fleet completed its course, 3 when it did not (max_time,\n"
    "a contact with stop_on_contact), 1 when a robot's model failed, 2 on bad\n"
    "input. docs/fleet.md has the keys and the figures.\n";

typedef struct {
    const char *dir, *map_path;
} fleet_args;

static int parse_options(int argc, char **argv, swim_cli_input *in, fleet_args *a)
{
    static const struct option opts[] = {
        {"set", required_argument, 0, 's'}, {"dir", required_argument, 0, 'd'},
        {"map", required_argument, 0, 'm'}, {"help", no_argument, 0, 'h'},
        {0, 0, 0, 0},
    };
    const swim_cli_text texts[] = {{'d', &a->dir}, {'m', &a->map_path}, {0, NULL}};
    return swim_cli_parse("fleet", argc, argv, "s:d:h", opts, help, texts, NULL, NULL, in);
}

/* The figure in mm (or mm/s, unit), or "-" when not known. */
static const char *mm(double v, const char *unit, char *buf, size_t size)
{
    if (isfinite(v))
        snprintf(buf, size, "%.1f %s", 1000 * v, unit);
    else
        snprintf(buf, size, "-");
    return buf;
}

static void fleet_line(const char *path, const swim_fleet_result *r, const char *dir)
{
    char a[32], b[32], c[32], d[32];
    printf("%s: %s, %d robots in %.1f s; least separation %s (kept %.3g m), %d contact%s%s; "
           "formation error RMS %s, station %s; current field RMS %s; outputs in %s\n",
           path, r->completed ? "completed" : "not completed", r->n, r->time_s,
           mm(r->min_separation_m, "mm", a, sizeof a), r->separation_m, r->contacts,
           r->contacts == 1 ? "" : "s", r->stopped_on_contact ? " (stopped on contact)" : "",
           mm(r->formation_error_rms_m, "mm", b, sizeof b),
           mm(r->station_error_rms_m, "mm", c, sizeof c),
           mm(r->field_rms_robots_m_s, "mm/s", d, sizeof d), dir);
}

int swim_cli_fleet(const char *cmd, const swim_cli_input *in, const swim_fleet_options *o)
{
    swim_fleet_result *r = malloc(sizeof *r);
    if (!r)
        return swim_cli_error(cmd, SWIM_EXIT_RUN, "out of memory");
    char why[1200];
    swim_session_end end = swim_fleet_swim(in->scenario, in->overrides, in->n_overrides, o, r,
                                           why, sizeof why);
    if ((end == SWIM_SESSION_OK || end == SWIM_SESSION_INCOMPLETE) && !o->dry_run)
        fleet_line(in->scenario, r, o->dir);
    free(r);
    return swim_cli_end_exit(cmd, end, why);
}

int swim_cmd_fleet(int argc, char **argv)
{
    const char *cmd = "fleet";
    swim_cli_input in = {0};
    fleet_args a = {"out/fleet", NULL};
    int rc = parse_options(argc, argv, &in, &a);
    if (rc != SWIM_EXIT_OK)
        return rc < 0 ? SWIM_EXIT_OK : rc;
    swim_fleet_options o = {.dir = a.dir, .map_path = a.map_path, .voice = swim_cli_voice(cmd)};
    return swim_cli_fleet(cmd, &in, &o);
}
