/* The tracker's poses: sources, the line format, the tank's frame, the
 * drive's clock, and what the drive asks of them. */
#include "swim_pose_feed.h"

#include <arpa/inet.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <netinet/in.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include "swim_geom.h"
#include "swim_number.h"
#include "swim_quantile.h"

#define RING 8192               /* poses kept: minutes at a tracker's rates */
#define AGE_BINS 10001          /* 1 ms bins of the age, up to 10 s */
#define LINE_MAX_LEN 512

typedef enum { LIVE_UDP, LIVE_STREAM, REPLAY } feed_kind;

struct swim_pose_feed {
    swim_tracker_settings set;
    const swim_clock *clock;
    swim_pose_hooks hooks;
    feed_kind kind;
    int fd, own_fd;
    char line[LINE_MAX_LEN];
    size_t line_len;
    int overlong;
    /* a replay: its poses, as read, and the next due */
    double (*rows)[4];
    int *row_n;
    long n_rows, next_row;
    double t_first;
    /* the poses kept */
    swim_pose_sample ring[RING];
    long count;                 /* ever taken (the ring holds the last RING) */
    double offset;              /* clock = tracker: drive time less tracker time */
    int have_offset;
    double theta_prev;          /* for unwrapping */
    long bad_lines, out_of_order;
    char first_bad[160];
    long ages[AGE_BINS];
    double age_sum, age_max, age_min, longest_gap, first_t;
};

int swim_pose_line_parse(const char *line, double v[5], int *n)
{
    while (*line == ' ' || *line == '\t')
        line++;
    if (*line == '\0' || *line == '#' || *line == '\r' || *line == '\n' ||
        strncmp(line, "t,", 2) == 0) /* nothing, a comment, the header */
        return 0;
    char copy[LINE_MAX_LEN];
    size_t len = strcspn(line, "\r\n");
    if (len >= sizeof copy)
        return -1;
    memcpy(copy, line, len);
    copy[len] = '\0';
    int k = swim_parse_doubles(copy, ',', v, 5);
    if (k < 3)
        return -1;
    *n = k;
    return 1;
}

/* The first line that was not a pose, kept as text (a byte that is not
 * printable ASCII as \xHH: a tracker's line may hold anything). */
static void note_bad(swim_pose_feed *f, const char *line)
{
    if (f->bad_lines++)
        return;
    size_t n = 0, size = sizeof f->first_bad;
    const unsigned char *p = (const unsigned char *)line;
    for (int k = 0; p[k] && p[k] != '\r' && p[k] != '\n' && k < 120 && n + 5 < size; k++)
        if (p[k] >= 0x20 && p[k] < 0x7f)
            f->first_bad[n++] = (char)p[k];
        else
            n += (size_t)snprintf(f->first_bad + n, size - n, "\\x%02x", p[k]);
    f->first_bad[n] = '\0';
}

static long kept(const swim_pose_feed *f);
static swim_pose_sample *at_mut(swim_pose_feed *f, long k);

/* A pose as the tracker gave it, onto the tank's frame and the drive's
 * clock, kept (one whose time is not after the last one's is dropped). */
static void keep(swim_pose_feed *f, const double v[5], int n, double now, double capture)
{
    const swim_tracker_settings *s = &f->set;
    double scale = s->units == SWIM_UNITS_MM ? 1e-3 : 1.0, c = cos(s->rotation),
           sn = sin(s->rotation);
    swim_pose_sample p;
    p.t = capture;
    p.arrived = now;
    p.x = s->origin_x + scale * (c * v[1] - sn * v[2]);
    p.y = s->origin_y + scale * (sn * v[1] + c * v[2]);
    p.theta = NAN;
    if (n >= 4) { /* unwrapped onto the last, so that a mean across +-pi is right */
        double th = v[3] + s->rotation;
        p.theta = f->count ? f->theta_prev + swim_wrap_angle(th - f->theta_prev) : th;
        f->theta_prev = p.theta;
    }
    p.phi = n >= 5 ? v[4] : NAN; /* the bodies' angle to each other: no frame turns it */
    const swim_pose_sample *last = swim_pose_feed_last(f);
    if (last && !(p.t > last->t)) { /* a datagram overtaken by a newer one */
        f->out_of_order++;
        return;
    }
    if (last)
        f->longest_gap = fmax(f->longest_gap, p.t - last->t);
    else
        f->first_t = p.t;
    f->ring[f->count % RING] = p;
    f->count++;
    f->age_min = f->count > 1 ? fmin(f->age_min, now - capture) : now - capture;
    double age = fmax(0, now - capture);
    f->ages[age < 10 ? (long)(age * 1000) : AGE_BINS - 1]++;
    f->age_sum += age;
    f->age_max = fmax(f->age_max, age);
    if (f->hooks.on_pose)
        f->hooks.on_pose(f->hooks.user, &p);
}

/* A live line at now: its t onto the drive's clock. */
static void live_line(swim_pose_feed *f, const char *line, double now)
{
    double v[5];
    int n, r = swim_pose_line_parse(line, v, &n);
    if (r < 0)
        note_bad(f, line);
    if (r <= 0)
        return;
    double capture;
    if (f->set.clock == SWIM_CLOCK_UNIX) {
        capture = swim_clock_of_unix(f->clock, v[0]);
    } else {
        /* the freshest pose yet sets the clock: what came before it moves
         * back with it (two poses in one datagram are not both fresh) */
        double offset = now - v[0];
        if (f->have_offset && offset < f->offset)
            for (long k = 0; k < kept(f); k++)
                at_mut(f, k)->t -= f->offset - offset;
        if (f->have_offset && offset < f->offset)
            f->first_t -= f->offset - offset;
        if (!f->have_offset || offset < f->offset)
            f->offset = offset;
        f->have_offset = 1;
        capture = v[0] + f->offset;
    }
    keep(f, v, n, now, capture);
}

/* Bytes of a stream, cut into lines. */
static void stream_bytes(swim_pose_feed *f, const char *buf, size_t n, double now)
{
    for (size_t i = 0; i < n; i++) {
        if (buf[i] == '\n') {
            f->line[f->line_len] = '\0';
            if (f->overlong)
                note_bad(f, f->line);
            else
                live_line(f, f->line, now);
            f->line_len = 0;
            f->overlong = 0;
        } else if (f->line_len + 1 < sizeof f->line) {
            f->line[f->line_len++] = buf[i];
        } else {
            f->overlong = 1;
        }
    }
}

/* A datagram: one or more lines (the last needs no newline). */
static void datagram(swim_pose_feed *f, char *buf, size_t n, double now)
{
    buf[n] = '\0';
    for (char *line = buf, *next; line && *line; line = next) {
        next = strchr(line, '\n');
        if (next)
            *next++ = '\0';
        live_line(f, line, now);
    }
}

swim_status swim_tracker_listen(const swim_tracker_settings *s, int *fd, char *why,
                                size_t size)
{
    /* no SO_REUSEADDR: a second drive on the same tracker port is refused,
     * not handed half of the poses */
    *fd = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    struct sockaddr_in a = {0};
    a.sin_family = AF_INET;
    a.sin_port = htons((uint16_t)s->port);
    inet_pton(AF_INET, s->host, &a.sin_addr);
    if (*fd < 0 || bind(*fd, (struct sockaddr *)&a, sizeof a) != 0) {
        int in_use = errno == EADDRINUSE;
        snprintf(why, size, "[tracker] source udp://%s:%d: cannot listen there: %s%s", s->host,
                 s->port, strerror(errno),
                 in_use ? " (another swim drive, or the tracker's own program, has it)" : "");
        if (*fd >= 0)
            close(*fd);
        *fd = -1;
        return in_use ? SWIM_ERR_INVALID : SWIM_ERR_IO;
    }
    return SWIM_OK;
}

static swim_status open_udp(swim_pose_feed *f, char *why, size_t size)
{
    swim_status st = swim_tracker_listen(&f->set, &f->fd, why, size);
    if (st != SWIM_OK)
        return st;
    f->kind = LIVE_UDP;
    f->own_fd = 1;
    return SWIM_OK;
}

/* A replay's lines, read whole at the start (a bad line there is the
 * user's file: refused with its line number). */
static swim_status read_replay(swim_pose_feed *f, FILE *in, const char *name, char *why,
                               size_t size)
{
    char line[LINE_MAX_LEN];
    long cap = 0, lineno = 0;
    while (fgets(line, sizeof line, in)) {
        lineno++;
        double v[5];
        int n, r = swim_pose_line_parse(line, v, &n);
        if (r < 0 || (!strchr(line, '\n') && !feof(in))) {
            snprintf(why, size, "%s:%ld: not a pose 't,x,y[,theta]': %.80s", name, lineno, line);
            return SWIM_ERR_INVALID;
        }
        if (r == 0)
            continue;
        if (f->n_rows && !(v[0] > f->rows[f->n_rows - 1][0])) {
            snprintf(why, size, "%s:%ld: t = %g is not after the row before's", name, lineno,
                     v[0]);
            return SWIM_ERR_INVALID;
        }
        if (f->n_rows == cap) {
            cap = cap ? 2 * cap : 1024;
            void *rows = realloc(f->rows, sizeof *f->rows * (size_t)cap);
            void *ns = realloc(f->row_n, sizeof *f->row_n * (size_t)cap);
            if (!rows || !ns) {
                free(rows ? rows : f->rows);
                free(ns ? ns : f->row_n);
                f->rows = NULL;
                f->row_n = NULL;
                return SWIM_ERR_NOMEM;
            }
            f->rows = rows;
            f->row_n = ns;
        }
        memcpy(f->rows[f->n_rows], v, sizeof v);
        f->row_n[f->n_rows++] = n;
    }
    if (ferror(in)) {
        snprintf(why, size, "%s: %s", name, strerror(errno));
        return SWIM_ERR_IO;
    }
    f->kind = REPLAY;
    f->t_first = f->n_rows ? f->rows[0][0] : 0;
    return SWIM_OK;
}

/* A path or standard input: a regular file is replayed, anything else
 * (a FIFO, a pipe) is read live. */
static swim_status open_path(swim_pose_feed *f, char *why, size_t size)
{
    int is_stdin = f->set.kind == SWIM_SOURCE_STDIN;
    const char *name = is_stdin ? "standard input" : f->set.path;
    struct stat st;
    if (is_stdin ? fstat(0, &st) != 0 : stat(f->set.path, &st) != 0) {
        snprintf(why, size, "[tracker] source %s: %s", name, strerror(errno));
        return SWIM_ERR_IO;
    }
    if (S_ISREG(st.st_mode)) {
        FILE *in = is_stdin ? stdin : fopen(f->set.path, "r");
        if (!in) {
            snprintf(why, size, "[tracker] source %s: %s", name, strerror(errno));
            return SWIM_ERR_IO;
        }
        swim_status s = read_replay(f, in, name, why, size);
        if (!is_stdin)
            fclose(in);
        return s;
    }
    if (is_stdin) {
        f->fd = 0;
        fcntl(0, F_SETFL, fcntl(0, F_GETFL) | O_NONBLOCK);
    } else {
        /* read and write: a FIFO without a writer would read as ended and
         * poll as hung up; with this end a writer too it waits for one */
        f->fd = open(f->set.path, (S_ISFIFO(st.st_mode) ? O_RDWR : O_RDONLY) | O_NONBLOCK |
                                      O_CLOEXEC);
        if (f->fd < 0) {
            snprintf(why, size, "[tracker] source %s: %s", name, strerror(errno));
            return SWIM_ERR_IO;
        }
        f->own_fd = 1;
    }
    f->kind = LIVE_STREAM;
    return SWIM_OK;
}

swim_status swim_pose_feed_open(const swim_tracker_settings *s, const swim_clock *clock,
                                const swim_pose_hooks *hooks, swim_pose_feed **out, char *why,
                                size_t size)
{
    *out = NULL;
    if (s->kind == SWIM_SOURCE_NONE) {
        snprintf(why, size, "[tracker] source is not given: udp://HOST:PORT, a FIFO, a file "
                 "to replay or -");
        return SWIM_ERR_INVALID;
    }
    swim_pose_feed *f = calloc(1, sizeof *f);
    if (!f)
        return SWIM_ERR_NOMEM;
    f->set = *s;
    f->clock = clock;
    if (hooks)
        f->hooks = *hooks;
    f->fd = -1;
    swim_status st = SWIM_OK;
    if (s->kind == SWIM_SOURCE_FD) { /* the caller's: lines as they come, not ours to close */
        f->fd = s->fd;
        f->kind = LIVE_STREAM;
    } else {
        st = s->kind == SWIM_SOURCE_UDP ? open_udp(f, why, size) : open_path(f, why, size);
    }
    if (st != SWIM_OK) {
        swim_pose_feed_close(f);
        return st;
    }
    *out = f;
    return SWIM_OK;
}

void swim_pose_feed_close(swim_pose_feed *f)
{
    if (!f)
        return;
    if (f->own_fd && f->fd >= 0)
        close(f->fd);
    free(f->rows);
    free(f->row_n);
    free(f);
}

int swim_pose_feed_fd(const swim_pose_feed *f)
{
    return f->kind == REPLAY ? -1 : f->fd;
}

double swim_pose_feed_due(const swim_pose_feed *f)
{
    return f->kind == REPLAY && f->next_row < f->n_rows ? f->rows[f->next_row][0] - f->t_first
                                                        : INFINITY;
}

int swim_pose_feed_take(swim_pose_feed *f, double now)
{
    if (f->kind == REPLAY) {
        for (; f->next_row < f->n_rows && swim_pose_feed_due(f) <= now; f->next_row++) {
            double due = swim_pose_feed_due(f);
            keep(f, f->rows[f->next_row], f->row_n[f->next_row], due, due);
        }
        return f->next_row >= f->n_rows;
    }
    char buf[4096];
    for (int rounds = 0; rounds < 256; rounds++) { /* bounded: a flood cannot hold the loop */
        ssize_t n = f->kind == LIVE_UDP ? recv(f->fd, buf, sizeof buf - 1, 0)
                                        : read(f->fd, buf, sizeof buf - 1);
        if (n > 0) {
            if (f->kind == LIVE_UDP)
                datagram(f, buf, (size_t)n, now);
            else
                stream_bytes(f, buf, (size_t)n, now);
            continue;
        }
        if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR))
            return 0;
        return f->kind == LIVE_STREAM; /* a pipe's writer gone, or an error */
    }
    return 0;
}

const swim_pose_sample *swim_pose_feed_last(const swim_pose_feed *f)
{
    return f->count ? &f->ring[(f->count - 1) % RING] : NULL;
}

/* The k-th pose kept from the oldest still in the ring. */
static const swim_pose_sample *at(const swim_pose_feed *f, long k)
{
    long first = f->count > RING ? f->count - RING : 0;
    return &f->ring[(first + k) % RING];
}

static long kept(const swim_pose_feed *f)
{
    return f->count > RING ? RING : f->count;
}

static swim_pose_sample *at_mut(swim_pose_feed *f, long k)
{
    long first = f->count > RING ? f->count - RING : 0;
    return &f->ring[(first + k) % RING];
}

/* The first pose kept whose t is at or after t (kept() when none is). */
static long first_at_or_after(const swim_pose_feed *f, double t)
{
    long lo = 0, hi = kept(f);
    while (lo < hi) {
        long mid = (lo + hi) / 2;
        if (at(f, mid)->t < t)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo;
}

int swim_pose_feed_position(const swim_pose_feed *f, double t, double reach, double *x,
                            double *y)
{
    long n = kept(f), k = first_at_or_after(f, t);
    if (n == 0 || (k == 0 && at(f, 0)->t > t))
        return 0;
    if (k < n && (k == 0 || at(f, k)->t == t)) {
        *x = at(f, k)->x;
        *y = at(f, k)->y;
        return 1;
    }
    if (k < n) { /* between k - 1 and k */
        const swim_pose_sample *a = at(f, k - 1), *b = at(f, k);
        double u = (t - a->t) / (b->t - a->t);
        *x = a->x + u * (b->x - a->x);
        *y = a->y + u * (b->y - a->y);
        return 1;
    }
    const swim_pose_sample *b = at(f, n - 1);
    if (t - b->t > reach)
        return 0;
    *x = b->x;
    *y = b->y;
    if (n >= 2) { /* after the last: moved on at the speed of the last stretch */
        const swim_pose_sample *a = at(f, n - 2);
        double dt = b->t - a->t;
        if (dt > 0 && dt < 1) {
            *x += (b->x - a->x) / dt * (t - b->t);
            *y += (b->y - a->y) / dt * (t - b->t);
        }
    }
    return 1;
}

/* theta at t between poses a and b (both with theta). */
static double theta_between(const swim_pose_sample *a, const swim_pose_sample *b, double t)
{
    return a->theta + (b->theta - a->theta) * (t - a->t) / (b->t - a->t);
}

int swim_pose_feed_mean_heading(const swim_pose_feed *f, double t0, double t1, double *mean)
{
    long n = kept(f), k = first_at_or_after(f, t0);
    if (n < 2 || !(t1 > t0) || isnan(at(f, n - 1)->theta))
        return 0;
    if (k > 0)
        k--; /* the pose before t0, for the interpolation there */
    double area = 0, span = 0;
    for (; k + 1 < n; k++) {
        const swim_pose_sample *a = at(f, k), *b = at(f, k + 1);
        if (isnan(a->theta) || isnan(b->theta))
            continue;
        double lo = fmax(a->t, t0), hi = fmin(b->t, t1);
        if (hi <= lo) {
            if (a->t >= t1)
                break;
            continue;
        }
        area += 0.5 * (theta_between(a, b, lo) + theta_between(a, b, hi)) * (hi - lo);
        span += hi - lo;
    }
    if (span < 0.5 * (t1 - t0)) /* too little of the cycle seen */
        return 0;
    *mean = swim_wrap_angle(area / span);
    return 1;
}

void swim_pose_feed_rest(const swim_pose_feed *f, double window, swim_pose_sample *out)
{
    long n = kept(f);
    const swim_pose_sample *last = at(f, n - 1);
    *out = *last;
    double sx = 0, sy = 0, st = 0;
    long m = 0, mt = 0;
    for (long k = n - 1; k >= 0 && at(f, k)->t >= last->t - window; k--) {
        const swim_pose_sample *p = at(f, k);
        sx += p->x;
        sy += p->y;
        m++;
        if (!isnan(p->theta) && !isnan(last->theta)) {
            st += swim_wrap_angle(p->theta - last->theta);
            mt++;
        }
    }
    out->x = sx / (double)m;
    out->y = sy / (double)m;
    if (mt)
        out->theta = swim_wrap_angle(last->theta + st / (double)mt);
}

void swim_pose_feed_drifting(const swim_pose_feed *f, double window, swim_pose_sample *out)
{
    swim_pose_feed_rest(f, window, out); /* theta, and the means' fallback */
    long n = kept(f);
    const swim_pose_sample *last = at(f, n - 1);
    double st = 0, sx = 0, sy = 0, stt = 0, stx = 0, sty = 0;
    long m = 0;
    for (long k = n - 1; k >= 0 && at(f, k)->t >= last->t - window; k--) {
        const swim_pose_sample *p = at(f, k);
        double t = p->t - last->t;
        st += t, sx += p->x, sy += p->y, stt += t * t, stx += t * p->x, sty += t * p->y;
        m++;
    }
    double d = m * stt - st * st;
    if (m < 3 || !(d > 0))
        return;
    /* the least-squares line's value at the last pose's time (t = 0) */
    out->x = (sx * stt - st * stx) / d;
    out->y = (sy * stt - st * sty) / d;
}

double swim_pose_feed_rest_noise(const swim_pose_feed *f, double window)
{
    long n = kept(f), m = 0;
    if (n < 2)
        return NAN;
    double *x = malloc(2 * (size_t)n * sizeof *x);
    if (!x)
        return NAN;
    double *y = x + n, t_last = at(f, n - 1)->t;
    for (long k = n - 1; k >= 0 && at(f, k)->t >= t_last - window; k--, m++) {
        x[m] = at(f, k)->x;
        y[m] = at(f, k)->y;
    }
    double sigma = swim_rest_scatter(x, y, m);
    free(x);
    return sigma;
}

/* The i-th smallest age, to its millisecond bin's middle. */
static double age_nth(const void *user, long i)
{
    const swim_pose_feed *f = user;
    long seen = 0;
    for (long b = 0; b < AGE_BINS; b++)
        if ((seen += f->ages[b]) > i)
            return (b + 0.5) * 1e-3;
    return (AGE_BINS - 0.5) * 1e-3;
}

/* The ages' q-quantile (swim_quantile.h's), from their bins. */
static double age_quantile(const swim_pose_feed *f, double q)
{
    return swim_quantile_nth(age_nth, f, f->count, q);
}

const char *swim_pose_feed_first_bad(const swim_pose_feed *f)
{
    return f->first_bad;
}

/* The newest pose kept at least window before the last (NULL: none). */
static const swim_pose_sample *before_last(const swim_pose_feed *f, double window)
{
    const swim_pose_sample *last = swim_pose_feed_last(f);
    long k = last ? first_at_or_after(f, last->t - window) : 0;
    if (!last || k == 0)
        return NULL;
    return at(f, k - 1);
}

int swim_pose_feed_motion(const swim_pose_feed *f, double window, double turn_window,
                          double *speed, double *turn_rate)
{
    const swim_pose_sample *last = swim_pose_feed_last(f);
    const swim_pose_sample *a = before_last(f, window), *b = before_last(f, turn_window);
    *speed = a ? hypot(last->x - a->x, last->y - a->y) / (last->t - a->t) : 0;
    *turn_rate = b && !isnan(b->theta) && !isnan(last->theta)
                     ? fabs(last->theta - b->theta) / (last->t - b->t)
                     : 0;
    return a != NULL || b != NULL;
}

void swim_pose_feed_stats(const swim_pose_feed *f, swim_pose_stats *out)
{
    memset(out, 0, sizeof *out);
    out->poses = f->count;
    out->bad_lines = f->bad_lines;
    out->out_of_order = f->out_of_order;
    snprintf(out->first_bad, sizeof out->first_bad, "%s", f->first_bad);
    const swim_pose_sample *last = swim_pose_feed_last(f);
    if (last && f->count > 1 && last->t > f->first_t)
        out->rate_hz = (double)(f->count - 1) / (last->t - f->first_t);
    out->age_known = f->set.clock == SWIM_CLOCK_UNIX && f->kind != REPLAY;
    if (f->count) {
        out->age_mean = f->age_sum / (double)f->count;
        out->age_p50 = age_quantile(f, 0.5);
        out->age_p95 = age_quantile(f, 0.95);
        out->age_max = f->age_max;
        out->age_min = f->age_min;
    }
    out->longest_gap = f->longest_gap;
}
