/* Campaign files: identity header, rows, checksum. */
#include "swim_campaign_file.h"

#include <inttypes.h>
#include <stdlib.h>
#include <string.h>

#include "swim_checked.h"
#include "swim_number.h"
#include "swim_version.h"

#define FIRST "# swimctl campaign, format 4" /* 4: the current error column */

swim_status swim_campaign_config(const char *scenario, const char *const *overrides,
                                 int n_overrides, unsigned long long map_checksum,
                                 char config[17], swim_error *err)
{
    uint64_t h = SWIM_FNV1A64_INIT;
    if (strcmp(scenario, "-") != 0) {
        char *text;
        size_t size;
        swim_status st = swim_read_file(scenario, &text, &size, err);
        if (st != SWIM_OK)
            return st;
        h = swim_fnv1a64_more(h, text, size);
        free(text);
    }
    for (int i = 0; i < n_overrides; i++) {
        h = swim_fnv1a64_more(h, "\n-s ", 4);
        h = swim_fnv1a64_more(h, overrides[i], strlen(overrides[i]));
    }
    char tail[128];
    int n = snprintf(tail, sizeof tail, "\nmap %016llx\n%s", map_checksum, swim_version());
    h = swim_fnv1a64_more(h, tail, (size_t)n);
    snprintf(config, 17, "%016" PRIx64, h);
    return SWIM_OK;
}

void swim_campaign_file_write(FILE *f, const swim_campaign_id *id, const swim_campaign_row *rows,
                              long n)
{
    char *text = NULL;
    size_t size = 0;
    FILE *mem = open_memstream(&text, &size);
    if (!mem) {
        fputs("out of memory\n", f); /* no checksum line: the file will be refused */
        return;
    }
    fprintf(mem, "%s\n# campaign.scenario = %s\n# campaign.config = %s\n"
                 "# campaign.version = %s\n# campaign.variants = %ld\n# campaign.seed = %ld\n",
            FIRST, id->scenario, id->config, id->version, id->variants, id->seed);
    if (id->shard_m > 0)
        fprintf(mem, "# campaign.shard = %ld/%ld\n", id->shard_k, id->shard_m);
    else
        fprintf(mem, "# campaign.shard = all\n");
    fprintf(mem, "%s\n", SWIM_CAMPAIGN_COLUMNS);
    for (long i = 0; i < n; i++)
        swim_campaign_write_row(mem, &rows[i]);
    if (fclose(mem) != 0 || !text) {
        free(text);
        fputs("out of memory\n", f);
        return;
    }
    swim_checked_write_to(f, text, size);
    free(text);
}

/* A header value that must be there. */
static const char *value_of(const swim_checked_reader *cr, const char *key, swim_error *err)
{
    const swim_header_kv *h = swim_header_find(cr->header, cr->n_header, key);
    if (!h)
        swim_error_at(err, cr->name, 0, "not a complete campaign file: the header has no %s", key);
    return h ? h->value : NULL;
}

static swim_status read_id(const swim_checked_reader *cr, swim_campaign_id *id, swim_error *err)
{
    const char *sc, *cf, *ve, *va, *se, *sh;
    if (!(sc = value_of(cr, "campaign.scenario", err)) || !(cf = value_of(cr, "campaign.config", err)) ||
        !(ve = value_of(cr, "campaign.version", err)) || !(va = value_of(cr, "campaign.variants", err)) ||
        !(se = value_of(cr, "campaign.seed", err)) || !(sh = value_of(cr, "campaign.shard", err)))
        return SWIM_ERR_INVALID;
    memset(id, 0, sizeof *id);
    if (strlen(sc) >= sizeof id->scenario || strlen(cf) != 16 || strspn(cf, "0123456789abcdef") != 16 ||
        strlen(ve) >= sizeof id->version)
        return swim_error_at(err, cr->name, 0, "the header's scenario, config or version is malformed");
    snprintf(id->scenario, sizeof id->scenario, "%s", sc);
    memcpy(id->config, cf, 17);
    snprintf(id->version, sizeof id->version, "%s", ve);
    if (!swim_parse_int(va, 1, SWIM_CAMPAIGN_MAX_VARIANTS, &id->variants))
        return swim_error_at(err, cr->name, 0, "campaign.variants '%s' is not a whole number in 1..%ld",
                             va, SWIM_CAMPAIGN_MAX_VARIANTS);
    if (!swim_parse_int(se, 0, 0x7fffffffL, &id->seed))
        return swim_error_at(err, cr->name, 0, "campaign.seed '%s' is not a whole number >= 0", se);
    if (strcmp(sh, "all") != 0 && !swim_campaign_shard_parse(sh, &id->shard_k, &id->shard_m))
        return swim_error_at(err, cr->name, 0, "campaign.shard '%s' is not K/M or all", sh);
    if (strcmp(cr->columns, SWIM_CAMPAIGN_COLUMNS) != 0)
        return swim_error_at(err, cr->name, cr->columns_line, "expected the column line");
    return SWIM_OK;
}

int swim_campaign_shard_parse(const char *text, long *k, long *m)
{
    return swim_parse_int_pair(text, '/', 1, 100000, k, m) && *k <= *m;
}

static swim_status grow(swim_campaign_row **rows, long count, long *cap)
{
    if (count < *cap)
        return SWIM_OK;
    long nc = *cap ? 2 * *cap : 1024;
    swim_campaign_row *r = realloc(*rows, sizeof **rows * (size_t)nc);
    if (!r)
        return SWIM_ERR_NOMEM;
    *rows = r;
    *cap = nc;
    return SWIM_OK;
}

swim_status swim_campaign_file_read(const char *path, swim_campaign_id *id,
                                    swim_campaign_row **rows, long *count, long *cap,
                                    swim_error *err)
{
    char *text;
    size_t size;
    swim_status st = swim_read_file(path, &text, &size, err);
    if (st != SWIM_OK)
        return st;
    st = swim_campaign_file_parse(path, text, size, id, rows, count, cap, err);
    free(text);
    return st;
}

swim_status swim_campaign_file_parse(const char *path, const char *text, size_t size,
                                     swim_campaign_id *id, swim_campaign_row **rows, long *count,
                                     long *cap, swim_error *err)
{
    swim_checked_reader cr;
    swim_status st = swim_checked_open(&cr, path, text, size, FIRST, "campaign", 1, err);
    if (st != SWIM_OK)
        return st;
    st = read_id(&cr, id, err);
    int line;
    for (char *ln; st == SWIM_OK && (ln = swim_checked_row(&cr, &line));) {
        if ((st = grow(rows, *count, cap)) != SWIM_OK) {
            swim_error_at(err, path, line, "out of memory");
            break;
        }
        swim_campaign_row *r = &(*rows)[*count];
        char why[100];
        if (!swim_campaign_parse_row(ln, r, why, sizeof why))
            st = swim_error_at(err, path, line, "malformed row: %s", why);
        else if (r->variant >= id->variants)
            st = swim_error_at(err, path, line, "malformed row: variant %d of a campaign of %ld",
                               r->variant, id->variants);
        else if (id->shard_m > 0 && r->variant % id->shard_m != id->shard_k - 1)
            st = swim_error_at(err, path, line, "malformed row: variant %d is not of shard %ld/%ld",
                               r->variant, id->shard_k, id->shard_m);
        else
            (*count)++;
    }
    swim_checked_close(&cr);
    return st;
}
