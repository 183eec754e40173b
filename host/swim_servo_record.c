/* The servo's record: the CYCLEs kept, replayed by the board's generator. */
#include "swim_servo_record.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "swim_fw.h"

void swim_servo_record_init(swim_servo_record *r, double baud)
{
    memset(r, 0, sizeof *r);
    r->baud = baud > 0 ? baud : 57600;
}

void swim_servo_record_free(swim_servo_record *r)
{
    free(r->cycle);
    r->cycle = NULL;
    r->n = r->cap = 0;
}

void swim_servo_record_hello(swim_servo_record *r, const swim_link_hello *h)
{
    r->hello = *h;
    r->have_hello = 1;
}

void swim_servo_record_cycle(swim_servo_record *r, const swim_link_cycle *c, double first,
                             double t)
{
    if (r->n == r->cap) {
        long cap = r->cap ? 2 * r->cap : 256;
        void *p = realloc(r->cycle, sizeof *r->cycle * (size_t)cap);
        if (!p) {
            r->oom = 1;
            return;
        }
        r->cycle = p;
        r->cap = cap;
    }
    r->cycle[r->n++] = (swim_servo_report){*c, first, t};
}

void swim_servo_replay_free(swim_servo_replay *p)
{
    free(p->pulse);
    free(p->cycle_end);
    free(p->inexact);
    memset(p, 0, sizeof *p);
}

/* One cycle as the board swam it: the gait it began with, the one it
 * switched to at its tick `switched`, and the pulses missed before it. */
typedef struct {
    int16_t begun1, begun2, omega1, omega2;
    uint8_t switched;
    long missed;                /* periods missed since the first cycle began */
    double sent;                /* when it was sent, as its frame says: NAN, its report lost */
} cycle_plan;

/* When a report was sent, at the latest: its first byte's arrival less a
 * byte, or its last's less the whole frame (a port that hands over a
 * frame at once). */
static double sent_by(const swim_servo_record *r, const swim_servo_report *c)
{
    double byte = 10.0 / r->baud;
    return fmin(c->first - byte, c->arrived - (swim_link_cycle_len(&c->report) + 6) * byte);
}

/* The reports from the first to the last before a restart, one entry a
 * cycle (a lost one has the next report's gait). *n: their count. */
static cycle_plan *plan_cycles(const swim_servo_record *r, swim_servo_replay *out, long *n)
{
    long last = 0;
    while (last + 1 < r->n && r->cycle[last + 1].report.cycle > r->cycle[last].report.cycle)
        last++;
    out->restarted = last + 1 < r->n;
    long first_no = r->cycle[0].report.cycle;
    long count = r->cycle[last].report.cycle - first_no + 1;
    cycle_plan *p = calloc((size_t)count, sizeof *p);
    out->inexact = calloc((size_t)count, 1);
    if (!p || !out->inexact) {
        free(p);
        return NULL;
    }
    uint8_t before = r->cycle[0].report.missed;
    long seen = 0;
    for (long k = 0, q = 0; k < count; k++) {
        const swim_link_cycle *c = &r->cycle[q].report;
        int have = c->cycle == first_no + k;
        p[k] = (cycle_plan){c->begun1, c->begun2, have ? c->omega1 : c->begun1,
                            have ? c->omega2 : c->begun2, have ? c->switched : 0, 0,
                            have ? sent_by(r, &r->cycle[q]) : NAN};
        if (!have) {
            out->inexact[k] |= SWIM_REPLAY_LOST;
            out->lost++;
            continue;
        }
        uint8_t step = (uint8_t)(c->missed - before);
        seen += step;
        before = c->missed;
        if (step)
            out->inexact[k] |= SWIM_REPLAY_MISSED;
        p[k].missed = seen - step; /* a guess: the period missed is put at the cycle's start */
        out->switched += c->begun1 != c->omega1 || c->begun2 != c->omega2;
        q++;
    }
    out->missed = seen;
    for (long k = count - 1; k > 0; k--) /* a lost cycle's phase is lost for the one after */
        if (out->inexact[k - 1] & SWIM_REPLAY_LOST)
            out->inexact[k] |= SWIM_REPLAY_LOST;
    *n = count;
    return p;
}

static int push_pulse(swim_servo_replay *out, long *cap, double t, double width, double command)
{
    if (out->n == *cap) {
        long c = *cap ? 2 * *cap : 4096;
        void *q = realloc(out->pulse, sizeof *out->pulse * (size_t)c);
        if (!q)
            return 0;
        out->pulse = q;
        *cap = c;
    }
    out->pulse[out->n++] = (swim_servo_pulse){t, width, command};
    return 1;
}

/* The board's pulse for phi (uno_main.c's servo_pulse): us. */
static int32_t pulse_us(const swim_link_hello *h, int16_t phi)
{
    int32_t us = (int32_t)h->centre_us + (((int32_t)phi * (int32_t)h->us_per_pi) >> 15);
    return us < h->min_us ? h->min_us : us > h->max_us ? h->max_us : us;
}

/* The generator through the planned cycles: a pulse a tick, in board
 * seconds from the first cycle's start. */
static int run_generator(const swim_link_hello *h, const cycle_plan *p, long n, long budget,
                         swim_servo_replay *out)
{
    const double T = 1.0 / h->tick_hz;
    long cap = 0;
    swim_fw fw;
    swim_fw_init(&fw, NULL, h->amplitude, 0, 0); /* gait mode throughout: no table */
    swim_fw_set_gait(&fw, p[0].begun1, p[0].begun2);
    if (!push_pulse(out, &cap, 0, h->centre_us * 1e-6, 0)) /* the last idle one */
        return 0;
    int switched = 0;
    long ended = 0;
    for (long j = 0; ended < n; j++) {
        if (j > budget)
            return -1;
        const cycle_plan *c = &p[ended];
        if (fw.started && !switched && (c->begun1 != c->omega1 || c->begun2 != c->omega2) &&
            fw.cycle_ticks == c->switched) {
            swim_fw_set_gait_now(&fw, c->omega1, c->omega2);
            switched = 1;
        }
        if (fw.started) {
            const cycle_plan *next = ended + 1 < n ? &p[ended + 1] : c;
            swim_fw_set_gait(&fw, next->begun1, next->begun2);
        }
        int16_t phi = swim_fw_tick(&fw, 0);
        double t = (double)(j + 1 + c->missed) * T;
        if (fw.cycles != (uint16_t)ended) { /* this tick began the next cycle */
            out->cycle_end[ended++] = t;
            switched = 0;
            if (ended == n)
                break;
        }
        int32_t us = pulse_us(h, phi);
        double command = (double)(us - h->centre_us) / h->us_per_pi * M_PI;
        if (!push_pulse(out, &cap, t, us * 1e-6, command))
            return 0;
    }
    return 1;
}

/* The owner's clock from the reports' arrivals: a report is late, never
 * early, so the clock is a line under them all, the one closest to them
 * (least total delay): an edge of their lower convex hull, as a linear
 * programme's optimum is a vertex. A resonator is 0.1 % off and an Uno's
 * timer counts TOP + 1; a least-squares line would be tilted by one
 * stalled report. */
static void fit_clock(const swim_servo_record *r, const cycle_plan *p, long n,
                      swim_servo_replay *out)
{
    const double tick = 1.0 / r->hello.tick_hz, *end = out->cycle_end;
    long *hull = malloc(sizeof *hull * (size_t)n), h = 0;
    out->rate = 1;
    for (long k = 0; hull && k < n; k++) { /* the lower hull, x increasing */
        if (!isfinite(p[k].sent))
            continue;
        while (h >= 2) {
            long a = hull[h - 2], b = hull[h - 1];
            double cross = (end[b] - end[a]) * (p[k].sent - p[a].sent) -
                           (p[b].sent - p[a].sent) * (end[k] - end[a]);
            if (cross > 0)
                break;
            h--;
        }
        hull[h++] = k;
    }
    /* an edge's total delay, sum(sent - (sent_a + rate (end - end_a))),
     * from the reports' sums */
    double best = INFINITY, sum_sent = 0, sum_end = 0, count = 0;
    for (long k = 0; k < n; k++)
        if (isfinite(p[k].sent)) {
            sum_sent += p[k].sent;
            sum_end += end[k];
            count++;
        }
    for (long e = 0; n >= 10 && end[n - 1] > 20 && e + 1 < h; e++) {
        long a = hull[e], b = hull[e + 1];
        double rate = (p[b].sent - p[a].sent) / (end[b] - end[a]);
        if (!(fabs(rate - 1) < 0.01)) /* a resonator's error, not another clock's speed */
            continue;
        double sum = sum_sent - count * p[a].sent - rate * (sum_end - count * end[a]);
        if (sum < best) {
            best = sum;
            out->rate = rate;
        }
    }
    free(hull);
    double start = INFINITY;
    for (long k = 0; k < n; k++)
        if (isfinite(p[k].sent))
            start = fmin(start, p[k].sent - out->rate * (end[k] - tick));
    out->start_at = start;
}

/* Before any pulse is made: a cycle that claims more than 10 missed
 * periods, or a gait of no speed, is not what this runtime reports. */
static int plausible(const swim_servo_record *r)
{
    uint8_t missed = r->cycle[0].report.missed;
    for (long k = 0; k < r->n; k++) {
        const swim_link_cycle *c = &r->cycle[k].report;
        if ((uint8_t)(c->missed - missed) > 10 || c->begun1 < 1 || c->begun2 < 1 ||
            c->omega1 < 1 || c->omega2 < 1)
            return 0;
        missed = c->missed;
    }
    return 1;
}

/* The ticks the replay may take: the time the reports took to come, with
 * a minute to spare, and a tenth (a replay longer than that is of reports
 * that do not tell the truth). */
static long tick_budget(const swim_servo_record *r)
{
    double took = r->cycle[r->n - 1].arrived - r->cycle[0].arrived;
    return (long)((fmax(0, took) + 60) * 1.1 * r->hello.tick_hz);
}

swim_status swim_servo_record_replay(const swim_servo_record *r, swim_servo_replay *out)
{
    memset(out, 0, sizeof *out);
    out->why = !r->have_hello ? "the board said no HELLO"
               : r->n == 0    ? "the board reported no cycle"
               : r->hello.tick_hz != SWIM_FW_TICK_HZ
                   ? "the board ticks at a rate this swimctl's runtime was not built for"
                   : NULL;
    if (out->why)
        return SWIM_ERR_INVALID;
    if (r->oom)
        return SWIM_ERR_NOMEM;
    if (!plausible(r)) {
        out->why = "its reports do not replay: a cycle with more than 10 pulses missed, or a "
                   "gait of no speed (a board whose runtime is not this swimctl's)";
        return SWIM_ERR_INVALID;
    }
    long n = 0;
    cycle_plan *p = plan_cycles(r, out, &n);
    if (p)
        out->cycle_end = malloc(sizeof *out->cycle_end * (size_t)n);
    int made = p && out->cycle_end ? run_generator(&r->hello, p, n, tick_budget(r), out) : 0;
    if (made <= 0) {
        free(p);
        swim_servo_replay_free(out);
        out->why = made < 0 ? "its reports do not replay: their cycles would last longer than "
                              "they took to come (a board whose runtime is not this swimctl's)"
                            : NULL;
        return made < 0 ? SWIM_ERR_INVALID : SWIM_ERR_NOMEM;
    }
    out->cycles = n;
    out->t_end = out->cycle_end[n - 1];
    out->max_width = SWIM_SERVO_MAX_WIDTH;
    fit_clock(r, p, n, out);
    free(p);
    for (long k = 0; k < out->n; k++) { /* onto the owner's seconds */
        out->pulse[k].t *= out->rate;
        out->pulse[k].width *= out->rate;
    }
    for (long k = 0; k < n; k++)
        out->cycle_end[k] *= out->rate;
    out->t_end *= out->rate;
    out->max_width *= out->rate;
    return SWIM_OK;
}
