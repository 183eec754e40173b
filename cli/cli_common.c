/* What every subcommand shares: errors, options, scenario loading, folders. */
#include "cli_common.h"

#include <errno.h>
#include <getopt.h>
#include <stdarg.h>
#include <stdio.h>
#include <libgen.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "swim_map_cache.h"

/* Text from a user's file or argument on the terminal: a control byte
 * (ESC, BEL, a newline in a -s value) shown as an escape, never sent, so
 * the message stays one line and the terminal untouched. */
void swim_cli_put_safe(FILE *f, const char *text)
{
    for (const unsigned char *p = (const unsigned char *)text; *p; p++) {
        if (*p == '\n')
            fputs("\\n", f);
        else if (*p == '\t')
            fputs("\\t", f);
        else if (*p < 0x20 || *p == 0x7f)
            fprintf(f, "\\x%02x", *p);
        else
            fputc(*p, f);
    }
}

int swim_cli_error(const char *cmd, int code, const char *fmt, ...)
{
    char text[4096];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    fprintf(stderr, "swim %s: ", cmd);
    swim_cli_put_safe(stderr, text);
    fputc('\n', stderr);
    return code;
}

int swim_cli_add_override(const char *cmd, swim_cli_input *in, const char *assignment)
{
    if (in->n_overrides >= SWIM_CLI_MAX_OVERRIDES) {
        swim_cli_error(cmd, SWIM_EXIT_USAGE, "too many -s overrides");
        return 0;
    }
    in->overrides[in->n_overrides++] = assignment;
    return 1;
}

int swim_cli_load(const char *cmd, const swim_cli_input *in, swim_scenario *sc)
{
    swim_error err;
    if (swim_scenario_load(in->scenario, in->overrides, in->n_overrides, sc,
                           &err) != SWIM_OK)
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s", err.msg);
    return SWIM_EXIT_OK;
}

int swim_cli_on_scenario(const char *cmd, const swim_cli_input *in,
                         int (*fn)(const char *cmd, swim_scenario *sc, void *user), void *user)
{
    swim_scenario *sc = malloc(sizeof *sc);
    if (!sc)
        return swim_cli_error(cmd, SWIM_EXIT_RUN, "out of memory");
    int rc = swim_cli_load(cmd, in, sc);
    if (rc == SWIM_EXIT_OK)
        rc = fn(cmd, sc, user);
    free(sc);
    return rc;
}

static void say_note(void *user, const char *text)
{
    fprintf(stderr, "swim %s: %s\n", (const char *)user, text);
}

int swim_cli_obtain_map(const char *cmd, const swim_scenario *sc, const char *map_path,
                        swim_map *map)
{
    swim_map_cache_hooks hooks = {say_note, isatty(2) ? swim_cli_progress : NULL, (void *)cmd};
    swim_error err;
    swim_status st = swim_map_obtain(sc, map_path, &hooks, map, &err);
    if (st == SWIM_OK)
        return SWIM_EXIT_OK;
    if (st == SWIM_ERR_INVALID)
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s", err.msg);
    if (st == SWIM_ERR_STEP_UNDERFLOW || st == SWIM_ERR_NONFINITE || st == SWIM_ERR_CHATTER)
        return swim_cli_run_failed(cmd, st, 0);
    return swim_cli_error(cmd, SWIM_EXIT_RUN, "%s", err.msg);
}

static void say(void *user, swim_say_kind kind, const char *text)
{
    if (kind == SWIM_SAY_DONE)
        fprintf(stderr, "%s\n", text);
    else
        fprintf(stderr, "swim %s: %s%s\n", (const char *)user,
                kind == SWIM_SAY_WARNING ? "warning: " : "", text);
}

swim_voice swim_cli_voice(const char *cmd)
{
    return (swim_voice){say, isatty(2) ? swim_cli_progress : NULL, (void *)cmd};
}

int swim_cli_end_exit(const char *cmd, swim_session_end end, const char *why)
{
    switch (end) {
    case SWIM_SESSION_OK:
        return SWIM_EXIT_OK;
    case SWIM_SESSION_INCOMPLETE:
        return SWIM_EXIT_INCOMPLETE;
    case SWIM_SESSION_REFUSED:
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s", why);
    default:
        return swim_cli_error(cmd, SWIM_EXIT_RUN, "%s", why);
    }
}

int swim_cli_session_exit(const char *cmd, swim_session_end end, const swim_session *s)
{
    return swim_cli_end_exit(cmd, end, swim_session_why(s));
}

int swim_cli_run_failed(const char *cmd, swim_status st, double t)
{
    return swim_cli_error(cmd, SWIM_EXIT_RUN, "integration failed at t = %.6g s: %s",
                          t, swim_status_string(st));
}

void swim_cli_progress(void *user, const char *stage, int done, int total)
{
    (void)user;
    int width = 40, filled = (int)((long)width * done / total);
    fprintf(stderr, "\r%-10s [%.*s%*s] %d/%d", stage, filled,
            "########################################", width - filled, "", done, total);
    if (done == total)
        fputc('\n', stderr);
}

int swim_cli_open_outputs(const char *cmd, const char *dir, const char *const *names, int n,
                          swim_outfile *out)
{
    swim_error err;
    if (swim_outfiles_open(dir, names, n, out, &err) != SWIM_OK)
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s", err.msg);
    return SWIM_EXIT_OK;
}

int swim_cli_check_outputs(const char *cmd, const char *dir, const char *const *names, int n)
{
    swim_error err;
    if (swim_outfiles_check(dir, names, n, &err) != SWIM_OK)
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s", err.msg);
    return SWIM_EXIT_OK;
}

void swim_cli_abort_outputs(swim_outfile *out, int n)
{
    swim_outfiles_abort(out, n);
}

int swim_cli_bad_option(const char *cmd, char **argv, int next)
{
    return swim_cli_error(cmd, SWIM_EXIT_USAGE, "bad option '%s' (see swim %s --help)",
                          argv[next - 1], cmd);
}

/* -s section.key without "=value": the value that followed it, if one
 * did, read as the scenario file would otherwise be. */
static int override_without_value(const char *cmd, int argc, char **argv, const char *key)
{
    if (optind < argc && argv[optind][0] != '-' && !strstr(argv[optind], ".ini"))
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "-s %s %s: an override is one word, "
                              "section.key=value: write -s %s=%s", key, argv[optind], key,
                              argv[optind]);
    return swim_cli_error(cmd, SWIM_EXIT_USAGE, "-s %s: no '=': an override is "
                          "section.key=value", key);
}

/* A bad option; -o where this command writes into a folder (-d), or -d
 * where it writes one file (-o), says so. */
static int bad_option_here(const char *cmd, char **argv, int next, const char *shortopts)
{
    const char *opt = argv[next - 1];
    int o = strcmp(opt, "-o") == 0 || strncmp(opt, "--output", 8) == 0;
    int d = strcmp(opt, "-d") == 0 || strncmp(opt, "--dir", 5) == 0;
    if (o && strstr(shortopts, "d:") && !strstr(shortopts, "o:"))
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "bad option '%s': swim %s writes its outputs "
                              "into a folder, -d DIR (see swim %s --help)", opt, cmd, cmd);
    if (d && strstr(shortopts, "o:") && !strstr(shortopts, "d:"))
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "bad option '%s': swim %s writes one file, "
                              "-o FILE (see swim %s --help)", opt, cmd, cmd);
    return swim_cli_bad_option(cmd, argv, next);
}

/* The text option opt of the list, or NULL. */
static const swim_cli_text *text_option(const swim_cli_text *texts, int opt)
{
    for (; texts && texts->opt; texts++)
        if (texts->opt == opt)
            return texts;
    return NULL;
}

int swim_cli_parse(const char *cmd, int argc, char **argv, const char *shortopts,
                   const struct option *longopts, const char *help, const swim_cli_text *texts,
                   swim_cli_option_fn own, void *user, swim_cli_input *in)
{
    int c;
    opterr = 0; /* errors are ours to print */
    optind = 1;
    while ((c = getopt_long(argc, argv, shortopts, longopts, NULL)) != -1) {
        int rc = SWIM_EXIT_OK;
        const swim_cli_text *t = text_option(texts, c);
        if (t)
            *t->value = optarg;
        else if (c == 's' && in && !strchr(optarg, '='))
            return override_without_value(cmd, argc, argv, optarg);
        else if (c == 's' && in)
            rc = swim_cli_add_override(cmd, in, optarg) ? SWIM_EXIT_OK : SWIM_EXIT_USAGE;
        else if (c == 'h') {
            fputs(help, stdout);
            return -1;
        } else if (c == '?' || c == ':' || !own)
            return bad_option_here(cmd, argv, optind, shortopts);
        else
            rc = own(user, c, optarg);
        if (rc != SWIM_EXIT_OK)
            return rc;
    }
    return in ? swim_cli_take_scenario(cmd, argc, argv, in) : SWIM_EXIT_OK;
}

int swim_cli_take_scenario(const char *cmd, int argc, char **argv, swim_cli_input *in)
{
    if (optind != argc - 1)
        return swim_cli_error(cmd, SWIM_EXIT_USAGE,
                              "expected one %s file (see swim %s --help)",
                              strcmp(cmd, "fit") == 0 ? "FIT.ini" : "SCENARIO", cmd);
    in->scenario = argv[optind];
    return SWIM_EXIT_OK;
}

/* The folder of path made absolute (realpath), with the last part after it. */
static int canonical(const char *path, char *out, size_t size)
{
    char copy[PATH_MAX], base_copy[PATH_MAX], dir[PATH_MAX];
    if (strlen(path) >= sizeof copy)
        return 0;
    strcpy(copy, path);
    strcpy(base_copy, path);
    if (!realpath(dirname(copy), dir))
        return 0;
    return (size_t)snprintf(out, size, "%s/%s", dir, basename(base_copy)) < size;
}

static int same_file(const char *a, const char *b)
{
    int sa = strcmp(a, "-") == 0, sb = strcmp(b, "-") == 0;
    if (sa || sb)
        return sa && sb;
    struct stat x, y;
    if (stat(a, &x) == 0 && stat(b, &y) == 0)
        return x.st_dev == y.st_dev && x.st_ino == y.st_ino;
    char ca[PATH_MAX + 256], cb[PATH_MAX + 256];
    if (canonical(a, ca, sizeof ca) && canonical(b, cb, sizeof cb))
        return strcmp(ca, cb) == 0;
    return strcmp(a, b) == 0;
}

int swim_cli_distinct_outputs(const char *cmd, const char *out, const char *svg)
{
    if (svg && same_file(out, svg))
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "-o and --svg name the same file (%s): one "
                              "of them would be lost", svg);
    return SWIM_EXIT_OK;
}
