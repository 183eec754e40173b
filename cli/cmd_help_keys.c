/* swim help keys [SECTION] [--markdown]: every key a scenario may hold,
 * from the key tables themselves (docs/scenario-keys.md is this, in
 * Markdown, and a test keeps the two the same). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_common.h"

#define MAX_KEYS 600

static void text_row(const swim_key_doc *d)
{
    printf("  %-22s %-12s %-8s %-18s %-12s %s%s%s%s\n", d->key, d->type,
           d->unit[0] ? d->unit : "-", d->range[0] ? d->range : "-",
           d->fallback[0] ? d->fallback : "-", d->kind ? "kind = " : "", d->kind ? d->kind : "",
           d->kind ? ": " : "", d->meaning);
}

/* A Markdown cell: its pipes escaped. */
static void cell(const char *text)
{
    fputs("| ", stdout);
    for (const char *p = text; *p; p++) {
        if (*p == '|')
            fputc('\\', stdout);
        fputc(*p, stdout);
    }
    fputc(' ', stdout);
}

static void markdown_row(const swim_key_doc *d)
{
    char key[80];
    snprintf(key, sizeof key, "`%s`", d->key);
    cell(key);
    cell(d->type);
    cell(d->unit);
    cell(d->range);
    cell(d->fallback);
    char meaning[400];
    snprintf(meaning, sizeof meaning, "%s%s%s%s", d->kind ? "kind = " : "", d->kind ? d->kind : "",
             d->kind ? ": " : "", d->meaning);
    cell(meaning);
    puts("|");
}

int swim_help_keys(int argc, char **argv)
{
    const char *section = NULL;
    int markdown = 0;
    for (int i = 0; i < argc; i++) {
        if (strcmp(argv[i], "--markdown") == 0)
            markdown = 1;
        else if (!section && argv[i][0] != '-')
            section = argv[i];
        else
            return swim_cli_error("help keys", SWIM_EXIT_USAGE,
                                  "usage: swim help keys [SECTION] [--markdown] ('%s'?)", argv[i]);
    }
    if (section && !swim_scenario_section_known(section))
        return swim_cli_error("help keys", SWIM_EXIT_USAGE,
                              "no section [%s] in a scenario (swim help keys lists them all)",
                              section);
    swim_key_doc *docs = malloc(sizeof *docs * MAX_KEYS);
    int n = docs ? swim_scenario_key_docs(section, docs, MAX_KEYS) : -1;
    if (n < 0) {
        free(docs);
        return swim_cli_error("help keys", SWIM_EXIT_RUN, "out of memory");
    }
    if (markdown)
        puts("# Scenario keys\n\n"
             "Every key a scenario may hold, section by section, made by `swim help keys\n"
             "--markdown` from the key tables themselves (`make test` checks that this\n"
             "file is what the program says). A number is in the unit its unit column\n"
             "names; a range in brackets includes its end, in parentheses\n"
             "excludes it. A key may be given on the command line as `-s section.key=value`.");
    else
        puts("Every key a scenario may hold (section, then: key, type, unit, range, default,\n"
             "meaning). -s section.key=value sets one on the command line.");
    const char *last = "";
    for (int i = 0; i < n; i++) {
        if (strcmp(docs[i].section, last) != 0) {
            last = docs[i].section;
            if (markdown)
                printf("\n## [%s]\n\n| key | type | unit | range | default | meaning |\n"
                       "|---|---|---|---|---|---|\n", last);
            else
                printf("\n[%s]\n", last);
        }
        if (markdown)
            markdown_row(&docs[i]);
        else
            text_row(&docs[i]);
    }
    free(docs);
    return SWIM_EXIT_OK;
}
