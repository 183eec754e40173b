#include "cli_common.h"

#include <stdarg.h>
#include <stdio.h>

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

int swim_cli_add_override(swim_cli_input *in, const char *assignment)
{
    if (in->n_overrides >= SWIM_CLI_MAX_OVERRIDES)
        return 0;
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
