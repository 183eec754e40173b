/* The drive's clock: seconds since it started, running time_scale times
 * the wall's (a virtual tank run N times faster than real time runs the
 * drive's clock N times faster too), and Unix times put on it. */
#ifndef SWIM_CLOCK_H
#define SWIM_CLOCK_H

typedef struct {
    double mono0, unix0;    /* the wall's monotonic and Unix clocks at the start, s */
    double scale;
} swim_clock;

void swim_clock_start(swim_clock *c, double scale);
/* s since the start, on the scaled clock. */
double swim_clock_now(const swim_clock *c);
/* A Unix time (s, as time.time() gives it) on the scaled clock. */
double swim_clock_of_unix(const swim_clock *c, double unix_s);
/* The Unix time now, s. */
double swim_clock_unix_now(void);
/* Wall seconds for a span of the scaled clock. */
double swim_clock_wall_span(const swim_clock *c, double span);

#endif
