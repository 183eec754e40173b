/* swim campaign and swim campaign-merge: robustness over randomised
 * variants of a scenario, for every controller kind. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "campaign.h"
#include "cli_common.h"
#include "course.h"
#include "map_cache.h"
#include "swim_checked.h"
#include "swim_table_gen.h"
#include "table_controller.h"

static const char *const help =
    "usage: swim campaign SCENARIO -n N [--seed S] -o campaign.csv [--shard K/M]\n"
    "                     [--map map.csv] [-s section.key=value]...\n"
    "       swim campaign-merge -o campaign.csv SHARD.csv...\n\n"
    "Runs N randomised variants of the scenario (4 to 6 random waypoints, a\n"
    "current up to 30 % of the top speed, the plant's lift, drag and inertia\n"
    "scaled by 0.75 to 1.25, flaps opening in up to 0.2 s, heading noise up to\n"
    "3 deg) with each controller kind (mpc, pid, table, open), in parallel on\n"
    "all cores, and prints the success rate and percentiles for each kind.\n"
    "campaign.csv has one row per variant and kind:\n"
    "  " SWIM_CAMPAIGN_COLUMNS "\n\n"
    "  -n N            variants (1..1000000)\n"
    "      --seed S    the campaign's seed (default 1): variant i depends only on S and i\n"
    "      --shard K/M run the variants i with i mod M = K - 1 only (K = 1..M)\n"
    "      --map F     the cycle-averaged map (default: identified and cached)\n"
    "  -o F            the CSV, written whole or not at all\n"
    "  -h, --help      this text\n\n"
    "Shards run anywhere (a Slurm job array, GNU parallel) and join with\n"
    "swim campaign-merge, which checks that every variant is there once.\n";

#define FIRST "# swimctl campaign, format 1"

typedef struct {
    const swim_scenario *sc;
    const swim_map *map;
    const swim_turn_table *turns;
    const swim_table *table;
} shared;

/* Swims variant v with every kind; rows[k] for kind k. */
static swim_status run_variant(const shared *sh, const swim_variant *v, swim_campaign_row *rows)
{
    const swim_scenario *sc = sh->sc;
    for (int k = 0; k < SWIM_CAMPAIGN_KINDS; k++) {
        swim_route route;
        swim_point start = {sc->initial.x, sc->initial.y};
        swim_route_init(&route, &sc->route, start, v->wp, v->n_wp);
        swim_course course = {swim_course_from_route, &route};
        swim_loop_settings s;
        memset(&s, 0, sizeof s);
        swim_ctrl_kind_parse(swim_campaign_kinds[k], &s.kind);
        s.map = sh->map;
        s.table = sh->turns;
        s.mpc = sc->mpc;
        s.mpc.max_time = 0; /* reproducible: no time budget (the evaluations bound it) */
        s.pid = sc->pid;
        s.plant = sc->plant;
        s.plant.lift_coeff *= v->lift_scale;
        s.plant.drag_coeff *= v->drag_scale;
        s.plant.inertia_total *= v->inertia_scale;
        s.plant.flap_open_time = v->flap_open_time;
        s.amplitude = sc->servo.amplitude;
        s.sim = sc->sim;
        s.sim.sample_dt = 0;
        s.sim.current_x = v->current_x;
        s.sim.current_y = v->current_y;
        s.start = sc->initial;
        s.heading_noise = v->heading_noise;
        s.seed = v->seed;
        double lower = swim_route_length(&route) / sh->turns->top_speed;
        s.max_time = 3 * lower + 60;
        if (s.kind == SWIM_CTRL_TABLE &&
            swim_table_controller_from(sh->table, &s.external) != SWIM_OK)
            return SWIM_ERR_NOMEM;
        swim_loop_result r;
        swim_status st = swim_loop_run(&s, &course, &r);
        if (s.kind == SWIM_CTRL_TABLE)
            swim_cli_table_controller_free(&s.external);
        if (st != SWIM_OK && st != SWIM_ERR_NOMEM)
            r.completed = 0; /* the plant failed: a failed variant, not a failed campaign */
        else if (st == SWIM_ERR_NOMEM)
            return st;
        swim_campaign_row *row = &rows[k];
        row->variant = v->index;
        row->kind = swim_campaign_kinds[k];
        row->seed = v->seed;
        row->completed = r.completed;
        row->waypoints_reached = swim_route_reached(&route);
        row->waypoints_total = v->n_wp;
        row->heading_error_rms_deg = r.heading_rms * 180 / M_PI;
        row->time_s = r.time;
        row->lower_bound_time_s = lower;
    }
    return SWIM_OK;
}

static int write_csv(const char *cmd, const char *path, const char *scenario, long n,
                     unsigned long seed, const char *shard, const swim_campaign_row *rows,
                     long count)
{
    swim_error err;
    swim_outfile of;
    if (swim_outfile_open(&of, path, &err) != SWIM_OK)
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s", err.msg);
    fprintf(of.f, "%s\n# campaign.scenario = %s\n# campaign.variants = %ld\n"
                  "# campaign.seed = %lu\n# campaign.shard = %s\n%s\n",
            FIRST, scenario, n, seed, shard, SWIM_CAMPAIGN_COLUMNS);
    for (long i = 0; i < count; i++)
        swim_campaign_write_row(of.f, &rows[i]);
    if (swim_outfile_commit(&of, &err) != SWIM_OK)
        return swim_cli_error(cmd, SWIM_EXIT_RUN, "%s", err.msg);
    return SWIM_EXIT_OK;
}

int swim_cmd_campaign(int argc, char **argv)
{
    static const struct option opts[] = {
        {"set", required_argument, 0, 's'},   {"output", required_argument, 0, 'o'},
        {"seed", required_argument, 0, 'r'},  {"shard", required_argument, 0, 'k'},
        {"map", required_argument, 0, 'm'},   {"help", no_argument, 0, 'h'},
        {0, 0, 0, 0},
    };
    const char *cmd = "campaign";
    swim_cli_input in = {0};
    const char *out = NULL, *map_path = NULL;
    long n = 0, seed = 1, shard_k = 1, shard_m = 1;
    int c;
    swim_cli_getopt_start();
    while ((c = getopt_long(argc, argv, "s:o:n:h", opts, NULL)) != -1) {
        switch (c) {
        case 's':
            if (!swim_cli_add_override(cmd, &in, optarg))
                return SWIM_EXIT_USAGE;
            break;
        case 'o': out = optarg; break;
        case 'm': map_path = optarg; break;
        case 'n':
            if (!swim_parse_int(optarg, 1, 1000000, &n))
                return swim_cli_error(cmd, SWIM_EXIT_USAGE, "-n needs a whole number in 1..1000000");
            break;
        case 'r':
            if (!swim_parse_int(optarg, 0, 2147483647L, &seed))
                return swim_cli_error(cmd, SWIM_EXIT_USAGE, "--seed needs a whole number >= 0");
            break;
        case 'k': {
            char a[32], b[32], extra;
            if (sscanf(optarg, "%31[0-9]/%31[0-9]%c", a, b, &extra) != 2 ||
                !swim_parse_int(a, 1, 100000, &shard_k) || !swim_parse_int(b, 1, 100000, &shard_m) ||
                shard_k > shard_m)
                return swim_cli_error(cmd, SWIM_EXIT_USAGE, "--shard needs K/M with 1 <= K <= M");
            break;
        }
        case 'h': fputs(help, stdout); return SWIM_EXIT_OK;
        default:
            return swim_cli_bad_option(cmd, argv, optind);
        }
    }
    if (swim_cli_take_scenario(cmd, argc, argv, &in) != SWIM_EXIT_OK)
        return SWIM_EXIT_USAGE;
    if (n < 1 || !out)
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "-n N and -o campaign.csv are required");
    swim_scenario *sc = malloc(sizeof *sc);
    swim_table *table = malloc(sizeof *table);
    if (!sc || !table) {
        free(sc);
        free(table);
        return swim_cli_error(cmd, SWIM_EXIT_RUN, "out of memory");
    }
    int rc = swim_cli_load(cmd, &in, sc);
    swim_map map;
    int have_map = 0;
    swim_turn_table turns;
    if (rc == SWIM_EXIT_OK && (rc = swim_cli_obtain_map(cmd, sc, map_path, &map)) == SWIM_EXIT_OK)
        have_map = 1;
    if (rc == SWIM_EXIT_OK && (swim_turn_table_build(&turns, &map) != SWIM_OK ||
                               swim_table_generate(&map, &turns, &sc->mpc, 33, 9, table) != SWIM_OK))
        rc = swim_cli_error(cmd, SWIM_EXIT_RUN, "the map's inverse or the table could not be made");
    long mine = (n - (shard_k - 1) + shard_m - 1) / shard_m; /* variants of this shard */
    swim_campaign_row *rows = NULL;
    if (rc == SWIM_EXIT_OK && !(rows = calloc((size_t)mine * SWIM_CAMPAIGN_KINDS, sizeof *rows)))
        rc = swim_cli_error(cmd, SWIM_EXIT_RUN, "out of memory");
    if (rc == SWIM_EXIT_OK) {
        shared sh = {sc, &map, &turns, table};
        swim_point start = {sc->initial.x, sc->initial.y};
        int done = 0, failed = 0, tty = isatty(2);
#pragma omp parallel for schedule(dynamic)
        for (long j = 0; j < mine; j++) {
            swim_variant v;
            swim_variant_draw((unsigned long)seed, (int)(shard_k - 1 + j * shard_m), start,
                              turns.top_speed, &v);
            if (run_variant(&sh, &v, rows + j * SWIM_CAMPAIGN_KINDS) != SWIM_OK) {
#pragma omp atomic
                failed++;
            }
#pragma omp critical(swim_campaign_progress)
            {
                done++;
                if (tty)
                    swim_cli_progress(NULL, "campaign", done, (int)mine);
            }
        }
        if (failed)
            rc = swim_cli_error(cmd, SWIM_EXIT_RUN, "out of memory in %d variants", failed);
    }
    if (rc == SWIM_EXIT_OK) {
        char shard[64];
        snprintf(shard, sizeof shard, "%ld/%ld", shard_k, shard_m);
        rc = write_csv(cmd, out, sc->path, n, (unsigned long)seed, shard, rows,
                       mine * SWIM_CAMPAIGN_KINDS);
    }
    if (rc == SWIM_EXIT_OK) {
        printf("campaign %s: %ld variants (shard %ld/%ld of %ld), seed %ld\n\n", sc->path, mine,
               shard_k, shard_m, n, seed);
        swim_campaign_summary(stdout, rows, (int)(mine * SWIM_CAMPAIGN_KINDS));
    }
    free(rows);
    if (have_map)
        swim_map_free(&map);
    free(sc);
    free(table);
    return rc;
}

/* ---- merge -------------------------------------------------------------- */

typedef struct {
    char scenario[300];
    long variants;
    unsigned long seed;
} campaign_id;

static int read_shard(const char *cmd, const char *path, campaign_id *id, swim_campaign_row **rows,
                      char (**kinds)[16], long *count, long *cap)
{
    char *text;
    size_t size;
    swim_error err;
    if (swim_read_file(path, &text, &size, &err) != SWIM_OK)
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s", err.msg);
    int line = 0, rc = SWIM_EXIT_OK, columns = 0;
    campaign_id mine = {{0}, -1, 0};
    char *cursor = text;
    for (char *ln; rc == SWIM_EXIT_OK && (ln = swim_next_line(&cursor));) {
        line++;
        if (line == 1) {
            if (strcmp(ln, FIRST) != 0)
                rc = swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s:1: not a swimctl campaign", path);
            continue;
        }
        if (*ln == '\0')
            continue;
        if (!columns && ln[0] == '#') {
            swim_header_kv kv;
            if (!swim_header_parse(ln, &kv))
                rc = swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s:%d: malformed header line", path, line);
            else if (strcmp(kv.key, "campaign.scenario") == 0)
                snprintf(mine.scenario, sizeof mine.scenario, "%s", kv.value);
            else if (strcmp(kv.key, "campaign.variants") == 0)
                mine.variants = strtol(kv.value, NULL, 10);
            else if (strcmp(kv.key, "campaign.seed") == 0)
                mine.seed = strtoul(kv.value, NULL, 10);
            continue;
        }
        if (!columns) {
            columns = 1;
            if (strcmp(ln, SWIM_CAMPAIGN_COLUMNS) != 0)
                rc = swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s:%d: expected the column line", path, line);
            else if (id->variants < 0)
                *id = mine;
            else if (strcmp(id->scenario, mine.scenario) || id->variants != mine.variants ||
                     id->seed != mine.seed)
                rc = swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s: another campaign (scenario, "
                                    "variants or seed differ from the first file)", path);
            continue;
        }
        if (*count == *cap) {
            long nc = *cap ? 2 * *cap : 1024;
            swim_campaign_row *r = realloc(*rows, sizeof **rows * nc);
            char(*k)[16] = realloc(*kinds, sizeof **kinds * nc);
            if (r)
                *rows = r;
            if (k)
                *kinds = k;
            if (!r || !k) {
                rc = swim_cli_error(cmd, SWIM_EXIT_RUN, "out of memory");
                break;
            }
            *cap = nc;
        }
        if (!swim_campaign_parse_row(ln, &(*rows)[*count], (*kinds)[*count], 16) ||
            (*rows)[*count].variant >= mine.variants)
            rc = swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s:%d: malformed row", path, line);
        else
            (*count)++;
    }
    if (rc == SWIM_EXIT_OK && !columns)
        rc = swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s: not a complete campaign file", path);
    free(text);
    return rc;
}

static int kind_index(const char *k)
{
    for (int i = 0; i < SWIM_CAMPAIGN_KINDS; i++)
        if (strcmp(k, swim_campaign_kinds[i]) == 0)
            return i;
    return SWIM_CAMPAIGN_KINDS;
}

/* The order a campaign writes: by variant, then kind as swim_campaign_kinds. */
static int by_variant_kind(const void *a, const void *b)
{
    const swim_campaign_row *x = a, *y = b;
    if (x->variant != y->variant)
        return x->variant < y->variant ? -1 : 1;
    return kind_index(x->kind) - kind_index(y->kind);
}

int swim_cmd_campaign_merge(int argc, char **argv)
{
    const char *cmd = "campaign-merge", *out = NULL;
    int c;
    swim_cli_getopt_start();
    static const struct option opts[] = {
        {"output", required_argument, 0, 'o'}, {"help", no_argument, 0, 'h'}, {0, 0, 0, 0},
    };
    while ((c = getopt_long(argc, argv, "o:h", opts, NULL)) != -1) {
        switch (c) {
        case 'o': out = optarg; break;
        case 'h': fputs(help, stdout); return SWIM_EXIT_OK;
        default:
            return swim_cli_bad_option(cmd, argv, optind);
        }
    }
    if (!out || optind >= argc)
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "usage: swim campaign-merge -o OUT.csv SHARD.csv...");
    campaign_id id = {{0}, -1, 0};
    swim_campaign_row *rows = NULL;
    char(*kinds)[16] = NULL;
    long count = 0, cap = 0;
    int rc = SWIM_EXIT_OK;
    for (int i = optind; i < argc && rc == SWIM_EXIT_OK; i++)
        rc = read_shard(cmd, argv[i], &id, &rows, &kinds, &count, &cap);
    if (rc == SWIM_EXIT_OK) {
        /* rows point into kinds[], which the sort does not move */
        for (long i = 0; i < count; i++)
            rows[i].kind = kinds[i];
        qsort(rows, (size_t)count, sizeof *rows, by_variant_kind);
        long want = id.variants * SWIM_CAMPAIGN_KINDS;
        for (long i = 1; i < count && rc == SWIM_EXIT_OK; i++)
            if (rows[i].variant == rows[i - 1].variant && !strcmp(rows[i].kind, rows[i - 1].kind))
                rc = swim_cli_error(cmd, SWIM_EXIT_USAGE, "variant %d (%s) is in more than one shard",
                                    rows[i].variant, rows[i].kind);
        if (rc == SWIM_EXIT_OK && count != want)
            rc = swim_cli_error(cmd, SWIM_EXIT_USAGE, "%ld of %ld rows: shards are missing",
                                count, want);
    }
    if (rc == SWIM_EXIT_OK)
        rc = write_csv(cmd, out, id.scenario, id.variants, id.seed, "all", rows, count);
    if (rc == SWIM_EXIT_OK) {
        printf("campaign %s: %ld variants, seed %lu (merged)\n\n", id.scenario, id.variants, id.seed);
        swim_campaign_summary(stdout, rows, (int)count);
    }
    free(rows);
    free(kinds);
    return rc;
}
