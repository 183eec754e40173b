/* What every subcommand shares: errors, options, scenario loading, folders. */
#include "cli_common.h"

#include <errno.h>
#include <getopt.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

int swim_cli_error(const char *cmd, int code, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "swim %s: ", cmd);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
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
    if (!*dir)
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "-d needs a folder name");
    if (swim_cli_make_dirs(dir) != 0)
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s: cannot make the folder: %s", dir,
                              strerror(errno));
    for (int i = 0; i < n; i++) {
        char path[SWIM_OUTFILE_PATH];
        swim_error err;
        int too_long = (size_t)snprintf(path, sizeof path, "%s/%s", dir, names[i]) >= sizeof path;
        if (too_long || swim_outfile_open(&out[i], path, &err) != SWIM_OK) {
            swim_cli_abort_outputs(out, i);
            if (too_long)
                return swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s: path too long", dir);
            return swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s", err.msg);
        }
    }
    return SWIM_EXIT_OK;
}

void swim_cli_abort_outputs(swim_outfile *out, int n)
{
    for (int i = 0; i < n; i++)
        swim_outfile_abort(&out[i]);
}

int swim_cli_make_dirs(const char *path)
{
    char buf[1024];
    if (snprintf(buf, sizeof buf, "%s", path) >= (int)sizeof buf)
        return -1;
    for (char *p = buf + 1; *p; p++)
        if (*p == '/') {
            *p = '\0';
            if (mkdir(buf, 0755) != 0 && errno != EEXIST)
                return -1;
            *p = '/';
        }
    return mkdir(buf, 0755) != 0 && errno != EEXIST ? -1 : 0;
}

int swim_cli_bad_option(const char *cmd, char **argv, int next)
{
    return swim_cli_error(cmd, SWIM_EXIT_USAGE, "bad option '%s' (see swim %s --help)",
                          argv[next - 1], cmd);
}

void swim_cli_getopt_start(void)
{
    opterr = 0;
    optind = 1;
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
