/* The tracker's poses, live: one per datagram or line, "t,x,y[,theta[,phi]]" in
 * the columns and units of swim fit's DATA.csv (s, m, rad; a header line
 * and '#' comments are skipped), from
 *
 *   udp://HOST:PORT   datagrams to that address (one or more lines each)
 *   a FIFO, or -      lines as they come (standard input: a pipe)
 *   a regular file    (or - redirected from one) replayed: each pose when
 *                     its t comes round, from the first
 *
 * put onto the tank's frame ([tracker] units, origin_x, origin_y,
 * rotation_deg) and onto the drive's clock: with clock = unix t is Unix
 * time (a bridge stamps each pose with time.time()) and a pose's age (its
 * latency) is measured; with clock = tracker t is the tracker's own, set
 * onto the drive's clock by the freshest pose seen (ages are then above
 * that pose's). Lines that are not poses are counted, the first kept. */
#ifndef SWIM_POSE_FEED_H
#define SWIM_POSE_FEED_H

#include "swim_clock.h"
#include "swim_drive_settings.h"
#include "swim_status.h"

typedef struct {
    double t;               /* s on the drive's clock: when it was captured */
    double arrived;         /* and when it arrived */
    double x, y;            /* m, in the tank's frame */
    double theta;           /* rad, likewise; NAN when the tracker gives none */
    double phi;             /* rad: the inner body to the outer; NAN when it gives none */
} swim_pose_sample;

typedef struct swim_pose_feed swim_pose_feed;

/* Every pose as it arrives (for the drive's logs). */
typedef struct {
    void (*on_pose)(void *user, const swim_pose_sample *p);
    void *user;
} swim_pose_hooks;

swim_status swim_pose_feed_open(const swim_tracker_settings *s, const swim_clock *clock,
                                const swim_pose_hooks *hooks, swim_pose_feed **out, char *why,
                                size_t why_size);
void swim_pose_feed_close(swim_pose_feed *f);

/* The descriptor to poll (-1 for a replay: it has none), and for a replay
 * the clock time its next pose is due (INFINITY when none is). */
int swim_pose_feed_fd(const swim_pose_feed *f);
double swim_pose_feed_due(const swim_pose_feed *f);
/* Takes what has arrived (or come due) by now: 1 when the source has
 * ended (a replay's last line, an error), else 0. */
int swim_pose_feed_take(swim_pose_feed *f, double now);

/* The last pose (NULL before the first). */
const swim_pose_sample *swim_pose_feed_last(const swim_pose_feed *f);
/* The tracker's noise on a position (m) from the poses of the last
 * window s, the robot at rest: their scatter about their mean (NAN with
 * fewer than two). */
double swim_pose_feed_rest_noise(const swim_pose_feed *f, double window);
/* The position at time t, interpolated between the poses around it, or
 * the last one's moved on at its speed when t is after it (by at most
 * reach s); 0 when no pose serves. */
int swim_pose_feed_position(const swim_pose_feed *f, double t, double reach, double *x,
                            double *y);
/* A robot at rest where the poses of the last window s (the last one's
 * time less window, on) have it in the mean: the tracker's noise averaged
 * away (a start heading 1 deg off is 17 mm off a metre on). Needs a pose. */
void swim_pose_feed_rest(const swim_pose_feed *f, double window, swim_pose_sample *out);
/* The same for a robot that may be drifting (a fleet's, waiting in the
 * water while the others connect): the position of a straight line
 * fitted to the window's poses, at the last one's time, where the mean
 * would lag half the window behind. */
void swim_pose_feed_drifting(const swim_pose_feed *f, double window, swim_pose_sample *out);
/* The time-weighted mean of theta over [t0, t1] (unwrapped); 0 when the
 * tracker gives no theta or no pose falls there. */
int swim_pose_feed_mean_heading(const swim_pose_feed *f, double t0, double t1, double *mean);

typedef struct {
    long poses, bad_lines;
    long out_of_order;          /* poses not after the one before (dropped) */
    double rate_hz;             /* poses a second since the first */
    int age_known;              /* clock = unix: ages are latencies */
    double age_mean, age_p50, age_p95, age_max;     /* s */
    double age_min;             /* s, unclamped: below 0, a stamp from the future */
    double longest_gap;         /* s between two poses */
    char first_bad[160];        /* the first line that was not a pose */
} swim_pose_stats;

void swim_pose_feed_stats(const swim_pose_feed *f, swim_pose_stats *out);
/* The first line that was not a pose ("" when none), kept by the feed. */
const char *swim_pose_feed_first_bad(const swim_pose_feed *f);
/* How fast the last pose says the robot moves: its speed (m/s) from the
 * newest pose at least window s before it, and its turn rate (rad/s, of
 * theta unwrapped) from the newest at least turn_window before; 0 when
 * the feed has no pose so far back. */
int swim_pose_feed_motion(const swim_pose_feed *f, double window, double turn_window,
                          double *speed, double *turn_rate);

/* One line: 1 and v[0..*n) (t, x, y, and theta and phi when given), 0 for
 * a line to skip (empty, a comment, the header), -1 for one that is not a
 * pose. */
int swim_pose_line_parse(const char *line, double v[5], int *n);
/* The tracker's UDP port (s's host and port) bound, non-blocking, into
 * *fd; refused (SWIM_ERR_INVALID, *fd -1) when another has it, with why
 * saying so, else SWIM_ERR_IO. */
swim_status swim_tracker_listen(const swim_tracker_settings *s, int *fd, char *why,
                                size_t size);

#endif
