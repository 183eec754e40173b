/* swim campaign and swim campaign-merge: robustness over randomised
 * variants of a scenario, for every controller kind. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "swim_campaign.h"
#include "swim_campaign_file.h"
#include "cli_common.h"
#include "swim_course.h"
#include "swim_map_cache.h"
#include "swim_run_setup.h"
#include "swim_checked.h"
#include "swim_map_io.h"
#include "swim_version.h"

static const char *const help =
    "usage: swim campaign SCENARIO -n N [--seed S] -o campaign.csv [--shard K/M]\n"
    "                     [--map map.csv] [--svg plot.svg] [-s section.key=value]...\n"
    "       swim campaign SCENARIO --variant I [--seed S] -o variant.ini [-s ...]\n\n"
    "Runs N randomised variants of the scenario (4 to 6 random waypoints, a\n"
    "current up to 30 % of the top speed, the plant's lift, drag and inertia\n"
    "scaled by 0.75 to 1.25, flaps opening in up to 0.2 s, heading noise up to\n"
    "3 deg, and in three variants of four water that changes: a step of the\n"
    "current, a shear or a vortex, a gust) with each controller kind (mpc,\n"
    "pid, table, open), in parallel on all cores, and prints the success rate\n"
    "and percentiles for each kind (the MPC's estimator's current error too).\n"
    "campaign.csv has one row per variant and kind:\n"
    "  " SWIM_CAMPAIGN_COLUMNS "\n\n"
    "  -n N            variants (1..1000000)\n"
    "      --seed S    the campaign's seed (default 1): variant i depends only on S and i\n"
    "      --shard K/M run the variants i with i mod M = K - 1 only (K = 1..M)\n"
    "      --map F     the cycle-averaged map (default: identified and cached)\n"
    "  -o F            the CSV, written whole or not at all\n"
    "      --svg F     a plot: every variant's cross-track RMS and time over the\n"
    "                  nominal, per kind (median, 10 to 90 %), committed with the CSV\n"
    "      --variant I write variant I of the campaign (its seed) as a scenario into\n"
    "                  -o, which swim run swims as the campaign did (-s\n"
    "                  controller.kind=mpc, pid or open)\n"
    "  -q, --quiet     no progress on standard error\n"
    "  -h, --help      this text\n\n"
    "Shards run anywhere (a Slurm job array, GNU parallel) and join with\n"
    "swim campaign-merge.\n";

static const char *const merge_help =
    "usage: swim campaign-merge -o campaign.csv [--svg plot.svg] SHARD.csv...\n\n"
    "Joins the shards of a campaign (swim campaign --shard K/M) into one file,\n"
    "as the whole campaign run at once would have written it, and prints its\n"
    "summary. Every shard must belong to the same campaign (scenario text,\n"
    "overrides, map, version, seed and count, by the fingerprint in each\n"
    "file's header and its checksum; the field that differs is named), every\n"
    "shard 1..M must be given once (the missing ones are named) and every\n"
    "variant be there once.\n\n"
    "  -o F            the merged CSV, written whole or not at all\n"
    "      --svg F     the distributions of cross-track and time per kind\n"
    "  -h, --help      this text\n";

typedef struct {
    swim_cli_input in;
    const char *out, *map_path, *svg;
    long n, seed, shard_k, shard_m;
    long variant;           /* --variant I: that variant as a scenario into -o; -1: none */
    int quiet;
} campaign_args;

static int parse_shard(const char *cmd, const char *text, campaign_args *a)
{
    if (!swim_campaign_shard_parse(text, &a->shard_k, &a->shard_m))
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "--shard needs K/M with 1 <= K <= M");
    return SWIM_EXIT_OK;
}

static int campaign_option(void *user, int opt, const char *arg)
{
    campaign_args *a = user;
    const char *cmd = "campaign";
    switch (opt) {
    case 'q': a->quiet = 1; break;
    case 'n':
        if (!swim_parse_int(arg, 1, 1000000, &a->n))
            return swim_cli_error(cmd, SWIM_EXIT_USAGE, "-n needs a whole number in 1..1000000");
        break;
    case 'r':
        if (!swim_parse_int(arg, 0, 2147483647L, &a->seed))
            return swim_cli_error(cmd, SWIM_EXIT_USAGE, "--seed needs a whole number >= 0");
        break;
    case 'V':
        if (!swim_parse_int(arg, 0, 999999, &a->variant))
            return swim_cli_error(cmd, SWIM_EXIT_USAGE, "--variant needs a whole number in 0..999999");
        break;
    default: /* 'k' */
        return parse_shard(cmd, arg, a);
    }
    return SWIM_EXIT_OK;
}

/* -1 after --help. */
static int parse_options(const char *cmd, int argc, char **argv, campaign_args *a)
{
    static const struct option opts[] = {
        {"set", required_argument, 0, 's'},   {"output", required_argument, 0, 'o'},
        {"seed", required_argument, 0, 'r'},  {"shard", required_argument, 0, 'k'},
        {"map", required_argument, 0, 'm'},   {"help", no_argument, 0, 'h'},
        {"quiet", no_argument, 0, 'q'},       {"svg", required_argument, 0, 'g'},
        {"variant", required_argument, 0, 'V'}, {0, 0, 0, 0},
    };
    const swim_cli_text texts[] = {{'o', &a->out}, {'m', &a->map_path}, {'g', &a->svg},
                                   {0, NULL}};
    int rc = swim_cli_parse(cmd, argc, argv, "s:o:n:qh", opts, help, texts, campaign_option, a,
                            &a->in);
    if (rc != SWIM_EXIT_OK)
        return rc;
    if (a->variant >= 0) {
        if (!a->out)
            return swim_cli_error(cmd, SWIM_EXIT_USAGE, "--variant I needs -o variant.ini");
        if (strcmp(a->in.scenario, "-") == 0)
            return swim_cli_error(cmd, SWIM_EXIT_USAGE, "--variant needs the scenario as a file "
                                  "(its text is copied), not standard input");
        if (a->svg)
            return swim_cli_error(cmd, SWIM_EXIT_USAGE, "--variant writes a scenario, no plot");
        return SWIM_EXIT_OK;
    }
    if (a->n < 1 || !a->out)
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "-n N and -o campaign.csv are required");
    return swim_cli_distinct_outputs(cmd, a->out, a->svg);
}

/* A bar on a terminal, a line every tenth into a log. */
static void say_progress(void *user, long done, long count)
{
    if (((const campaign_args *)user)->quiet)
        return;
    long step = count >= 10 ? count / 10 : 1;
    if (isatty(2))
        swim_cli_progress(NULL, "campaign", (int)done, (int)count);
    else if (done % step == 0 || done == count)
        fprintf(stderr, "swim campaign: %ld/%ld variants swum\n", done, count);
}

/* The variants of this shard; rows[j * kinds + k]. */
static int run_variants(const char *cmd, const campaign_args *a, const swim_campaign_parts *sh,
                        long mine, swim_campaign_row *rows)
{
    long failed = swim_campaign_swim_shard(sh, (unsigned long)a->seed, a->shard_k - 1,
                                           a->shard_m, mine, rows, say_progress, (void *)a);
    if (failed)
        return swim_cli_error(cmd, SWIM_EXIT_RUN, "out of memory in %ld variants", failed);
    return SWIM_EXIT_OK;
}

/* With the scenario loaded: the map, its inverse, the table, the variants. */
/* The campaign's identity: what makes its variants what they are. */
static int campaign_identity(const char *cmd, const campaign_args *a, const swim_scenario *sc,
                             const swim_map *map, swim_campaign_id *id)
{
    swim_error err;
    memset(id, 0, sizeof *id);
    snprintf(id->scenario, sizeof id->scenario, "%s", sc->path);
    snprintf(id->version, sizeof id->version, "%s", swim_version());
    id->variants = a->n;
    id->seed = a->seed;
    id->shard_k = a->shard_k;
    id->shard_m = a->shard_m;
    if (swim_campaign_config(a->in.scenario, a->in.overrides, a->in.n_overrides,
                             swim_map_checksum(map), id->config, &err) != SWIM_OK)
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s", err.msg);
    return SWIM_EXIT_OK;
}

/* The CSV, and the plot when asked, committed together. */
static int commit_with_plot(const char *cmd, swim_outfile *out, swim_outfile *svg,
                            const swim_campaign_row *rows, long n, const char *scenario)
{
    swim_error err;
    char title[1200];
    snprintf(title, sizeof title, "swim campaign %s: %ld variants", scenario,
             n / SWIM_CAMPAIGN_KINDS);
    if (svg && swim_campaign_plot(svg->f, rows, (int)n, title) != SWIM_OK)
        return swim_cli_error(cmd, SWIM_EXIT_RUN, "out of memory drawing %s", svg->path);
    swim_outfile *all[2] = {out, svg};
    if (swim_outfile_commit_all(all, svg ? 2 : 1, &err) != SWIM_OK)
        return swim_cli_error(cmd, SWIM_EXIT_RUN, "%s", err.msg);
    return SWIM_EXIT_OK;
}

/* With the scenario loaded and the output open: the map, its inverse, the
 * table, the variants. */
static int run_campaign(const char *cmd, const campaign_args *a, const swim_scenario *sc,
                        swim_table_values *values, swim_outfile *out, swim_outfile *svg)
{
    swim_map map;
    int rc = swim_cli_obtain_map(cmd, sc, a->map_path, &map);
    if (rc != SWIM_EXIT_OK)
        return rc;
    swim_turn_table turns;
    swim_campaign_id id;
    if ((rc = campaign_identity(cmd, a, sc, &map, &id)) == SWIM_EXIT_OK &&
        swim_turn_table_build(&turns, &map) != SWIM_OK)
        rc = swim_cli_error(cmd, SWIM_EXIT_RUN, "the map's inverse could not be made");
    if (rc == SWIM_EXIT_OK && swim_campaign_table(sc, &map, &turns, values) != SWIM_OK)
        rc = swim_cli_error(cmd, SWIM_EXIT_RUN, "the controller table could not be made");
    /* variants of this shard: i = K - 1, K - 1 + M, ... below N (none when K > N) */
    long mine = a->shard_k > a->n ? 0 : (a->n - a->shard_k) / a->shard_m + 1;
    swim_campaign_row *rows = NULL;
    if (rc == SWIM_EXIT_OK && mine > 0 &&
        !(rows = calloc((size_t)mine * SWIM_CAMPAIGN_KINDS, sizeof *rows)))
        rc = swim_cli_error(cmd, SWIM_EXIT_RUN, "out of memory");
    swim_campaign_parts sh = {sc, &map, &turns, values};
    if (rc == SWIM_EXIT_OK && mine > 0)
        rc = run_variants(cmd, a, &sh, mine, rows);
    if (rc == SWIM_EXIT_OK) {
        swim_campaign_file_write(out->f, &id, rows, mine * SWIM_CAMPAIGN_KINDS);
        rc = commit_with_plot(cmd, out, svg, rows, mine * SWIM_CAMPAIGN_KINDS, sc->path);
    }
    if (rc == SWIM_EXIT_OK) {
        printf("campaign %s: %ld variants (shard %ld/%ld of %ld), seed %ld\n\n", sc->path, mine,
               a->shard_k, a->shard_m, a->n, a->seed);
        swim_campaign_summary(stdout, rows, (int)(mine * SWIM_CAMPAIGN_KINDS));
    }
    free(rows);
    swim_map_free(&map);
    return rc;
}

/* --variant I: the variant as a scenario (the map gives the top speed its
 * draw and its time limit take). */
static int write_variant(const char *cmd, const campaign_args *a, const swim_scenario *sc)
{
    swim_map map;
    int rc = swim_cli_obtain_map(cmd, sc, a->map_path, &map);
    if (rc != SWIM_EXIT_OK)
        return rc;
    swim_turn_table turns;
    char *text = NULL;
    size_t size;
    swim_error err;
    swim_outfile out;
    if (swim_turn_table_build(&turns, &map) != SWIM_OK)
        rc = swim_cli_error(cmd, SWIM_EXIT_RUN, "the map's inverse could not be made");
    else if (swim_read_file(a->in.scenario, &text, &size, &err) != SWIM_OK)
        rc = swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s", err.msg);
    else if (swim_outfile_open(&out, a->out, &err) != SWIM_OK)
        rc = swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s", err.msg);
    if (rc == SWIM_EXIT_OK) {
        swim_point start = {sc->initial.x, sc->initial.y};
        swim_variant v;
        swim_variant_draw((unsigned long)a->seed, (int)a->variant, start, turns.top_speed, &v);
        swim_route route;
        double nominal = 0;
        if (swim_route_init(&route, &sc->waypoints.settings, start, v.wp, v.n_wp) == SWIM_OK)
            nominal = swim_route_length(&route) / turns.top_speed;
        char origin[1400];
        snprintf(origin, sizeof origin, "variant %ld of the campaign of %s, seed %ld (%s)",
                 a->variant, sc->path, a->seed, swim_version());
        swim_variant_write_scenario(out.f, text, a->in.overrides, a->in.n_overrides, sc, &v,
                                    nominal, origin);
        if (swim_outfile_commit(&out, &err) != SWIM_OK)
            rc = swim_cli_error(cmd, SWIM_EXIT_RUN, "%s", err.msg);
        else
            fprintf(stderr, "swim campaign: variant %ld written to %s (swim run %s -s "
                            "controller.kind=pid swims it as the campaign did)\n",
                    a->variant, a->out, a->out);
    }
    free(text);
    swim_map_free(&map);
    return rc;
}

int swim_cmd_campaign(int argc, char **argv)
{
    const char *cmd = "campaign";
    campaign_args a = {.seed = 1, .shard_k = 1, .shard_m = 1, .variant = -1};
    int rc = parse_options(cmd, argc, argv, &a);
    if (rc != SWIM_EXIT_OK)
        return rc < 0 ? SWIM_EXIT_OK : rc;
    swim_scenario *sc = malloc(sizeof *sc);
    swim_table_values *values = malloc(sizeof *values);
    if (!sc || !values)
        rc = swim_cli_error(cmd, SWIM_EXIT_RUN, "out of memory");
    swim_outfile out, svg;
    swim_error err;
    if (rc == SWIM_EXIT_OK && (rc = swim_cli_load(cmd, &a.in, sc)) == SWIM_EXIT_OK &&
        a.variant >= 0) {
        rc = write_variant(cmd, &a, sc);
    } else if (rc == SWIM_EXIT_OK) {
        if (swim_outfile_open(&out, a.out, &err) != SWIM_OK)
            rc = swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s", err.msg);
        else if (a.svg && swim_outfile_open(&svg, a.svg, &err) != SWIM_OK) {
            swim_outfile_abort(&out);
            rc = swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s", err.msg);
        } else if ((rc = run_campaign(cmd, &a, sc, values, &out, a.svg ? &svg : NULL)) !=
                   SWIM_EXIT_OK) {
            swim_outfile_abort(&out);
            if (a.svg)
                swim_outfile_abort(&svg);
        }
    }
    free(sc);
    free(values);
    return rc;
}

/* ---- merge -------------------------------------------------------------- */

/* The same campaign as the first file, and a shard not seen before. */
static int same_campaign(const char *cmd, const char *path, const swim_campaign_id *first,
                         const swim_campaign_id *id, unsigned char *seen)
{
    char a[1100], b[1100];
    const char *what = NULL;
    if (strcmp(first->scenario, id->scenario))
        what = "campaign.scenario", snprintf(a, sizeof a, "%s", id->scenario),
        snprintf(b, sizeof b, "%s", first->scenario);
    else if (strcmp(first->config, id->config))
        what = "campaign.config (the scenario's text, the overrides or the map)",
        snprintf(a, sizeof a, "%s", id->config), snprintf(b, sizeof b, "%s", first->config);
    else if (strcmp(first->version, id->version))
        what = "campaign.version", snprintf(a, sizeof a, "%s", id->version),
        snprintf(b, sizeof b, "%s", first->version);
    else if (first->variants != id->variants)
        what = "campaign.variants", snprintf(a, sizeof a, "%ld", id->variants),
        snprintf(b, sizeof b, "%ld", first->variants);
    else if (first->seed != id->seed)
        what = "campaign.seed", snprintf(a, sizeof a, "%ld", id->seed),
        snprintf(b, sizeof b, "%ld", first->seed);
    else if (first->shard_m != id->shard_m)
        what = "the shard count", snprintf(a, sizeof a, "%ld", id->shard_m),
        snprintf(b, sizeof b, "%ld", first->shard_m);
    if (what)
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s: another campaign: its %s is %s, the "
                              "first file's %s", path, what, a, b);
    if (id->shard_m == 0)
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s: a merged campaign, not a shard", path);
    if (seen[id->shard_k - 1])
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s: shard %ld/%ld is given twice", path,
                              id->shard_k, id->shard_m);
    seen[id->shard_k - 1] = 1;
    return SWIM_EXIT_OK;
}

/* The order a campaign writes: by variant, then kind as swim_campaign_kinds. */
static int by_variant_kind(const void *a, const void *b)
{
    const swim_campaign_row *x = a, *y = b;
    if (x->variant != y->variant)
        return x->variant < y->variant ? -1 : 1;
    return x->kind - y->kind;
}

/* Every variant once with every kind; rows sorted. */
static int complete(const char *cmd, swim_campaign_row *rows, long count, long variants)
{
    if (count > 0)
        qsort(rows, (size_t)count, sizeof *rows, by_variant_kind);
    for (long i = 1; i < count; i++)
        if (rows[i].variant == rows[i - 1].variant && rows[i].kind == rows[i - 1].kind)
            return swim_cli_error(cmd, SWIM_EXIT_USAGE, "variant %d (%s) is in more than one shard",
                                  rows[i].variant, swim_campaign_kind(rows[i].kind)->name);
    long want = variants * SWIM_CAMPAIGN_KINDS;
    if (count != want)
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "%ld of %ld rows: shards are missing", count,
                              want);
    return SWIM_EXIT_OK;
}

/* The shards of m not given, as "2, 5/6". */
static void missing_shards(const unsigned char *seen, long m, char *out, size_t size)
{
    out[0] = '\0';
    for (long k = 0; k < m; k++)
        if (!seen[k] && strlen(out) + 24 < size)
            snprintf(out + strlen(out), size - strlen(out), "%s%ld", out[0] ? ", " : "", k + 1);
    snprintf(out + strlen(out), size - strlen(out), "/%ld", m);
}

int swim_cmd_campaign_merge(int argc, char **argv)
{
    const char *cmd = "campaign-merge", *out_path = NULL, *svg_path = NULL;
    static const struct option opts[] = {
        {"output", required_argument, 0, 'o'}, {"svg", required_argument, 0, 'g'},
        {"help", no_argument, 0, 'h'}, {0, 0, 0, 0},
    };
    const swim_cli_text texts[] = {{'o', &out_path}, {'g', &svg_path}, {0, NULL}};
    int rc = swim_cli_parse(cmd, argc, argv, "o:g:h", opts, merge_help, texts, NULL, NULL, NULL);
    if (rc != SWIM_EXIT_OK)
        return rc < 0 ? SWIM_EXIT_OK : rc;
    if (!out_path || optind >= argc)
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "usage: swim campaign-merge -o OUT.csv SHARD.csv...");
    if ((rc = swim_cli_distinct_outputs(cmd, out_path, svg_path)) != SWIM_EXIT_OK)
        return rc;
    swim_outfile out, svg;
    swim_error err;
    if (swim_outfile_open(&out, out_path, &err) != SWIM_OK)
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s", err.msg);
    if (svg_path && swim_outfile_open(&svg, svg_path, &err) != SWIM_OK) {
        swim_outfile_abort(&out);
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s", err.msg);
    }
    swim_campaign_id first, id;
    swim_campaign_row *rows = NULL;
    unsigned char *seen = NULL;
    long count = 0, cap = 0;
    rc = SWIM_EXIT_OK;
    for (int i = optind; i < argc && rc == SWIM_EXIT_OK; i++) {
        if (swim_campaign_file_read(argv[i], &id, &rows, &count, &cap, &err) != SWIM_OK) {
            rc = swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s", err.msg);
            break;
        }
        if (i == optind) {
            first = id;
            if (id.shard_m > 0 && !(seen = calloc((size_t)id.shard_m, 1)))
                rc = swim_cli_error(cmd, SWIM_EXIT_RUN, "out of memory");
        }
        if (rc == SWIM_EXIT_OK)
            rc = same_campaign(cmd, argv[i], &first, &id, seen);
    }
    if (rc == SWIM_EXIT_OK && seen) {
        long given = 0;
        for (long k = 0; k < first.shard_m; k++)
            given += seen[k];
        if (given < first.shard_m) {
            char which[400];
            missing_shards(seen, first.shard_m, which, sizeof which);
            rc = swim_cli_error(cmd, SWIM_EXIT_USAGE, "shard %s %s missing (%ld of %ld given)",
                                which, first.shard_m - given > 1 ? "are" : "is", given,
                                first.shard_m);
        }
    }
    if (rc == SWIM_EXIT_OK)
        rc = complete(cmd, rows, count, first.variants);
    if (rc == SWIM_EXIT_OK) {
        first.shard_k = first.shard_m = 0;
        swim_campaign_file_write(out.f, &first, rows, count);
        rc = commit_with_plot(cmd, &out, svg_path ? &svg : NULL, rows, count, first.scenario);
    }
    if (rc == SWIM_EXIT_OK) {
        printf("campaign %s: %ld variants, seed %ld (merged)\n\n", first.scenario, first.variants,
               first.seed);
        swim_campaign_summary(stdout, rows, (int)count);
    } else {
        swim_outfile_abort(&out);
        if (svg_path)
            swim_outfile_abort(&svg);
    }
    free(rows);
    free(seen);
    return rc;
}
