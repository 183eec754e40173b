/* The servo input phi(t): eq. (10) of the paper. One gait cycle is a
 * positive half-lobe at omega1 (duration pi/omega1) followed by a negative
 * half-lobe at omega2 (duration pi/omega2). A gait is a sequence of
 * segments, each repeating one (omega1, omega2) for a number of cycles. */
#ifndef SWIM_GAIT_H
#define SWIM_GAIT_H

#include <stddef.h>
#include "swim_section.h"
#include "swim_status.h"

#define SWIM_GAIT_MAX_SEGMENTS 256

typedef struct {
    double omega1, omega2;  /* rad/s */
    int cycles;
} swim_segment;

typedef struct {
    double amplitude;       /* A, rad */
    int n_segments;
    swim_segment segment[SWIM_GAIT_MAX_SEGMENTS];
} swim_gait;

/* One piece of phi(t) on [t_start, t_end]: a half-lobe of eq. (10),
 * phi = sign A sin(omega (t - t_start)), or (ramp) a servo's straight
 * move, phi = phi0 + rate (t - t_start). */
typedef struct {
    double t_start, t_end;
    double omega;
    double sign;            /* +1 first half, -1 second half */
    double amplitude;
    int ramp;               /* 1: phi0 + rate (t - t_start) instead */
    double phi0, rate;
} swim_lobe;

double swim_gait_period(double omega1, double omega2);
double swim_gait_duration(const swim_gait *g);
long swim_gait_total_cycles(const swim_gait *g);

/* Appends a segment; SWIM_ERR_INVALID when the table is full. */
swim_status swim_gait_add(swim_gait *g, double omega1, double omega2, int cycles);

/* [gait] as a scenario gives it: omega1, omega2 and cycles (one segment,
 * 5, 5 and 20 when not given), or segment lines (a sequence); finished
 * into the gait once read. */
#define SWIM_GAIT_OMEGA 5
#define SWIM_GAIT_CYCLES 20
typedef struct {
    swim_gait gait;         /* the segment lines, or (finished) the plain keys' one */
    double omega1, omega2;  /* rad/s */
    long cycles;
    int plain, segments;    /* which were given */
    int given;              /* any key of [gait] */
} swim_gait_keys;

void swim_gait_keys_default(swim_gait_keys *k);
/* The gait of the keys given, of amplitude A (rad). */
void swim_gait_keys_finish(swim_gait_keys *k, double amplitude);
/* The scenario's part of [gait] (onto swim_gait_keys). */
extern const swim_section_part swim_gait_part;

/* Checks the frequencies and the servo rate limit A max(omega) <= max_rate;
 * on failure *bad_segment is the index of the offending segment. */
swim_status swim_gait_validate(const swim_gait *g, double max_rate,
                               int *bad_segment, char *msg, size_t msg_size);

/* The lobe `half` (0: positive, 1: negative) of a cycle starting at t0. */
swim_lobe swim_lobe_make(double t0, double omega1, double omega2, int half,
                         double amplitude);

static inline double swim_lobe_phase(const swim_lobe *l, double t)
{
    return l->omega * (t - l->t_start);
}

/* A servo's straight move from phi0 at rate over [t_start, t_end]. */
swim_lobe swim_lobe_ramp(double t_start, double t_end, double phi0, double rate);

void swim_lobe_eval(const swim_lobe *l, double t, double *phi, double *phi_dot);

/* Integral of phi_dot^2 over one cycle (the effort figure): A^2 pi (w1+w2)/2. */
double swim_gait_cycle_effort(double amplitude, double omega1, double omega2);

#endif
