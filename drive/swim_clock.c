/* The drive's scaled clock. */
#include "swim_clock.h"

#include <time.h>

static double seconds(clockid_t id)
{
    struct timespec ts;
    clock_gettime(id, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void swim_clock_start(swim_clock *c, double scale)
{
    c->mono0 = seconds(CLOCK_MONOTONIC);
    c->unix0 = seconds(CLOCK_REALTIME);
    c->scale = scale;
}

double swim_clock_now(const swim_clock *c)
{
    return (seconds(CLOCK_MONOTONIC) - c->mono0) * c->scale;
}

double swim_clock_of_unix(const swim_clock *c, double unix_s)
{
    return (unix_s - c->unix0) * c->scale;
}

double swim_clock_unix_now(void)
{
    return seconds(CLOCK_REALTIME);
}

double swim_clock_wall_span(const swim_clock *c, double span)
{
    return span / c->scale;
}
