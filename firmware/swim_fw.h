/* swimctl firmware runtime: freestanding C99, no malloc, no stdio, no libm.
 *
 * Fixed point: angles are q15 fractions of pi (int16_t, 32768 = pi, so a
 * difference of two angles wraps around by itself); gait frequencies are
 * q15 fractions of SWIM_FW_OMEGA_SCALE rad/s. The servo is updated at
 * SWIM_FW_TICK_HZ.
 *
 *   swim_fw_lookup_q15 / _f   the exported table: (heading error, asymmetry
 *                             omega1 - omega2 of the last gait) -> gait,
 *                             bilinear, wrap-around at +-pi
 *   swim_fw_gen_*             phi(t) of eq. (10) from a 32-bit phase
 *                             accumulator: integer time, so no drift over
 *                             hours; a new gait starts at a cycle boundary
 *   swim_fw_mean_*            the cycle-mean heading from heading samples,
 *                             and their least and greatest
 *   swim_fw_tick              all of it, once per servo update, in the
 *                             board's mode: idle (centred), reference (the
 *                             table decides each cycle from the reference)
 *                             or gait (the host sends each cycle's gait)
 *
 * Tables live in flash (PROGMEM on AVR): SWIM_FW_ROM and the read macros. */
#ifndef SWIM_FW_H
#define SWIM_FW_H

#include <stdint.h>

#ifdef __AVR__
#include <avr/pgmspace.h>
#define SWIM_FW_ROM PROGMEM
#define SWIM_FW_READ16(p) ((int16_t)pgm_read_word(p))
#define SWIM_FW_READF(p) pgm_read_float(p)
#else
#define SWIM_FW_ROM
#define SWIM_FW_READ16(p) (*(p))
#define SWIM_FW_READF(p) (*(p))
#endif

#ifndef SWIM_FW_TICK_HZ
#define SWIM_FW_TICK_HZ 50
#endif

/* Gait mode: a GAIT for the cycle running is taken in its first ticks,
 * 100 ms (the host decides as soon as the cycle before has ended). */
#ifndef SWIM_FW_GRACE_TICKS
#define SWIM_FW_GRACE_TICKS (SWIM_FW_TICK_HZ / 10)
#endif
#define SWIM_FW_OMEGA_SCALE 8.0 /* rad/s of q15 1.0 (swim_fw_increment assumes 8; 50 or 100 Hz) */
#define SWIM_FW_SINE_N 128

extern const int16_t swim_fw_sine[SWIM_FW_SINE_N + 1] SWIM_FW_ROM;

/* The table: decisions at heading errors e_i = -pi + 2 pi i / (n - 1) and
 * asymmetries a_j = -S + 2 S j / (m - 1) of the last gait (S =
 * SWIM_FW_OMEGA_SCALE: the whole q15 range), at index j * n + i. m - 1 is
 * a power of two, 2^(16 - a_shift), so that the lookup needs no division;
 * m = 1: the error alone. */
typedef struct {
    uint16_t n, m;
    uint8_t a_shift;                    /* log2(65536 / (m - 1)) */
    const int16_t *omega1, *omega2;     /* q15 of SWIM_FW_OMEGA_SCALE */
} swim_fw_table_q15;

typedef struct {
    uint16_t n, m;
    const float *omega1, *omega2;       /* rad/s */
} swim_fw_table_f;

void swim_fw_lookup_q15(const swim_fw_table_q15 *t, int16_t error, int16_t asym,
                        int16_t *omega1, int16_t *omega2);
void swim_fw_lookup_f(const swim_fw_table_f *t, float error, float asym, float *omega1,
                      float *omega2);

/* sin(pi * phase / 2^32) in q15, for phase in [0, 2^32): a half wave. */
int16_t swim_fw_half_sine(uint32_t phase);

typedef struct {
    uint32_t phase;         /* position in the current lobe, 2^32 = the whole lobe */
    uint32_t inc[2];        /* per tick, lobe 0 (omega1) and 1 (omega2) */
    uint32_t next_inc[2];   /* the gait to start at the next cycle boundary */
    int16_t amplitude;      /* A, q15 of pi */
    uint8_t lobe;
    uint8_t pending;
} swim_fw_gen;

/* The phase increment per tick of a lobe at omega (q15). */
uint32_t swim_fw_increment(int16_t omega);
void swim_fw_gen_init(swim_fw_gen *g, int16_t amplitude, int16_t omega1, int16_t omega2);
/* The gait for the cycle after this one. */
void swim_fw_gen_set(swim_fw_gen *g, int16_t omega1, int16_t omega2);
/* Advances one tick; returns phi (q15 of pi); *cycle_end = 1 on the tick
 * that crossed a cycle boundary (the new gait then runs). */
int16_t swim_fw_gen_tick(swim_fw_gen *g, uint8_t *cycle_end);

typedef struct {
    int16_t first;          /* first sample: the sum is of differences to it */
    int32_t sum;
    uint16_t count;
    int16_t low, high;      /* the least and greatest difference to it */
} swim_fw_mean;

void swim_fw_mean_reset(swim_fw_mean *m);
void swim_fw_mean_add(swim_fw_mean *m, int16_t heading);
/* The mean of the samples since the reset (q15 of pi); their least and
 * greatest (as the differences wrap, so a range across +-pi is right). */
int16_t swim_fw_mean_value(const swim_fw_mean *m);
static inline int16_t swim_fw_mean_low(const swim_fw_mean *m)
{
    return (int16_t)(uint16_t)((uint16_t)m->first + (uint16_t)m->low);
}
static inline int16_t swim_fw_mean_high(const swim_fw_mean *m)
{
    return (int16_t)(uint16_t)((uint16_t)m->first + (uint16_t)m->high);
}

enum { SWIM_FW_IDLE = 0, SWIM_FW_REFERENCE = 1, SWIM_FW_GAIT = 2 };

typedef struct {
    const swim_fw_table_q15 *table;
    swim_fw_gen gen;
    swim_fw_mean mean;
    int16_t reference;      /* wanted heading, q15 of pi */
    int16_t last_mean, last_error;
    int16_t last_low, last_high;   /* the last cycle's least and greatest sample */
    int16_t omega1, omega2; /* the gait running */
    int16_t begun1, begun2; /* the gait the cycle running began with */
    uint8_t switched;       /* its tick from which omega1, omega2 ran instead (0: none) */
    int16_t next1, next2;   /* gait mode: the gait of the next cycle, if one came */
    uint16_t cycles;        /* cycles ended (the host link reports each) */
    uint8_t started;        /* a cycle is running */
    uint8_t mode, wanted;   /* SWIM_FW_*: the running cycle's, and the next one's */
    uint8_t pending;        /* gait mode: next1, next2 came since the last boundary */
    uint8_t start_given;    /* gait mode from idle: omega1, omega2 are the first cycle's */
    uint8_t cycle_ticks;    /* ticks of the cycle running (saturates) */
    uint8_t awaiting;       /* gait mode: the cycle began with no gait; one may still come */
    uint8_t late;           /* gait mode: cycles that began with no gait and got none in
                             * their grace (mod 256) */
} swim_fw;

/* Idle (centred) until told a reference or a gait, or, when autostart, in
 * reference mode on this reference. */
void swim_fw_init(swim_fw *fw, const swim_fw_table_q15 *table, int16_t amplitude,
                  int16_t reference, uint8_t autostart);
/* Reference mode from the next cycle boundary (at once when idle). */
void swim_fw_set_reference(swim_fw *fw, int16_t reference);
/* Gait mode: this gait for the cycle that starts at the next boundary;
 * when idle, for a first cycle that starts at once (a second GAIT before
 * that start is the next cycle's). */
void swim_fw_set_gait(swim_fw *fw, int16_t omega1, int16_t omega2);
/* Gait mode: this gait for the cycle running, if it is in its first
 * SWIM_FW_GRACE_TICKS: its lobes go on at the new rates from the phase
 * they are at, so that phi stays continuous (the first lobe is swum a
 * tick or two at the old rate: its length is between the two gaits');
 * later, the next cycle's, and the running one counted late (once); when
 * idle, the first cycle's, at once. 1 when the running (or first) cycle
 * took it. */
uint8_t swim_fw_set_gait_now(swim_fw *fw, int16_t omega1, int16_t omega2);
/* Idle: centred at once, the cycle abandoned. */
void swim_fw_stop(swim_fw *fw);
/* The mode of the cycle running (SWIM_FW_IDLE when none). */
uint8_t swim_fw_mode(const swim_fw *fw);
/* One servo update with the heading just sampled: returns phi (0 when
 * idle). At a cycle boundary the cycle's mean heading gives the error and
 * the table the gait of the cycle that starts (reference mode), or the
 * host's gait starts (gait mode: the last one again when none came, which
 * a GAIT for the running cycle may still replace; counted late when none
 * has by the grace's end). */
int16_t swim_fw_tick(swim_fw *fw, int16_t heading);

#endif
