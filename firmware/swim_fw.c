/* The board's runtime: table lookup, phi generator, cycle-mean heading, the tick. */
#include "swim_fw.h"

/* int is 16 bits on AVR: every product below is widened explicitly. No
 * 64-bit arithmetic either: it would pull a kilobyte of libgcc into the
 * board's flash and cost thousands of cycles a lookup. */

/* a + (b - a) f / 2^16 for q15 values (|b - a| < 2^15) and f <= 2^16 */
static int32_t lerp16(int32_t a, int32_t b, int32_t f)
{
    if (f >= 65536)
        return b;
    return a + (((b - a) * f) >> 16);
}

/* The bilinear value of one array between rows r0 and r1 (a small
 * function called twice: smaller than two inlined copies on the board). */
#if defined(__GNUC__)
__attribute__((noinline))
#endif
static int16_t bilinear(const int16_t *a, uint16_t r0, uint16_t r1, int32_t fe, int32_t fa)
{
    int32_t lo = lerp16(SWIM_FW_READ16(&a[r0]), SWIM_FW_READ16(&a[r0 + 1]), fe);
    int32_t hi = lerp16(SWIM_FW_READ16(&a[r1]), SWIM_FW_READ16(&a[r1 + 1]), fe);
    return (int16_t)lerp16(lo, hi, fa);
}

void swim_fw_lookup_q15(const swim_fw_table_q15 *t, int16_t error, int16_t asym,
                        int16_t *omega1, int16_t *omega2)
{
    /* along the error: (error + pi) / (2 pi) * (n - 1), as 16.16 fixed point */
    uint32_t u = (uint32_t)((int32_t)error + 32768) * (uint32_t)(t->n - 1);
    uint16_t i = (uint16_t)(u >> 16);
    int32_t fe = (int32_t)(u & 0xFFFFu);
    uint16_t j = 0;
    int32_t fa = 0;
    if (t->m > 1) { /* the asymmetry axis spans the q15 range: shifts only */
        uint16_t ua = (uint16_t)((int32_t)asym + 32768);
        j = (uint16_t)(ua >> t->a_shift);
        fa = (int32_t)(((uint32_t)ua << (16 - t->a_shift)) & 0xFFFFu);
    }
    uint16_t r0 = (uint16_t)(j * t->n + i), r1 = t->m > 1 ? (uint16_t)(r0 + t->n) : r0;
    *omega1 = bilinear(t->omega1, r0, r1, fe, fa);
    *omega2 = bilinear(t->omega2, r0, r1, fe, fa);
}

void swim_fw_lookup_f(const swim_fw_table_f *t, float error, float asym, float *omega1,
                      float *omega2)
{
    const float pi = 3.14159265358979f;
    while (error > pi)
        error -= 2 * pi;
    while (error < -pi)
        error += 2 * pi;
    float u = (error + pi) / (2 * pi) * (float)(t->n - 1);
    uint16_t i = (uint16_t)u;
    if (i > t->n - 2)
        i = (uint16_t)(t->n - 2);
    float fe = u - (float)i, fa = 0;
    uint16_t j = 0;
    if (t->m > 1) {
        const float scale = (float)SWIM_FW_OMEGA_SCALE;
        float v = (asym + scale) / (2 * scale) * (float)(t->m - 1);
        if (v < 0)
            v = 0;
        if (v > (float)(t->m - 1))
            v = (float)(t->m - 1);
        j = (uint16_t)v;
        if (j > t->m - 2)
            j = (uint16_t)(t->m - 2);
        fa = v - (float)j;
    }
    uint16_t r0 = (uint16_t)(j * t->n + i), r1 = t->m > 1 ? (uint16_t)(r0 + t->n) : r0;
    const float *w[2] = {t->omega1, t->omega2};
    float out[2];
    for (int q = 0; q < 2; q++) {
        float a = SWIM_FW_READF(&w[q][r0]), b = SWIM_FW_READF(&w[q][r0 + 1]);
        float c = SWIM_FW_READF(&w[q][r1]), d = SWIM_FW_READF(&w[q][r1 + 1]);
        float lo = a + (b - a) * fe, hi = c + (d - c) * fe;
        out[q] = lo + (hi - lo) * fa;
    }
    *omega1 = out[0];
    *omega2 = out[1];
}

int16_t swim_fw_half_sine(uint32_t phase)
{
    uint16_t i = (uint16_t)(phase >> 25);              /* 128 steps over the half wave */
    int32_t f = (int32_t)((phase >> 9) & 0xFFFFu);     /* next 16 bits */
    int32_t a = SWIM_FW_READ16(&swim_fw_sine[i]), b = SWIM_FW_READ16(&swim_fw_sine[i + 1]);
    return (int16_t)(a + (((b - a) * f) >> 16));
}

uint32_t swim_fw_increment(int16_t omega)
{
    /* a lobe lasts pi / omega s = TICK_HZ pi / omega ticks, so
     * inc = 2^32 omega / (pi TICK_HZ), omega = q * SCALE / 2^15:
     * inc = q * 2^17 SCALE / (pi TICK_HZ). The constant, in 16.16 fixed
     * point, is an integer literal: AVR's double is a 32-bit float, and the
     * host and the board must compute the same increments bit for bit.
     * round(2^17 * 8 / (50 pi) * 2^16) = 437481776 = 6675 * 2^16 + 28976;
     * at 100 Hz, 218740888 = 3337 * 2^16 + 47256. */
#if SWIM_FW_TICK_HZ == 50
    const uint32_t k_hi = 6675u, k_lo = 28976u;
#elif SWIM_FW_TICK_HZ == 100
    const uint32_t k_hi = 3337u, k_lo = 47256u;
#else
#error "swim_fw_increment has constants for 50 and 100 Hz: compute this rate's"
#endif
    if (omega < 1)
        omega = 1;
    uint32_t q = (uint16_t)omega;
    return q * k_hi + ((q * k_lo) >> 16);
}

/* The phase `over` into a lobe that runs at inc_old, re-expressed at
 * inc_new: the same time past the boundary. The time, over / inc_old of a
 * tick, comes out of a 17-step shift-and-subtract division (32-bit only:
 * over < inc_old < 2^28) rounded to 16 bits, so there is no bias to add up
 * over hours; then it is scaled by inc_new in two 16-bit halves. */
#if defined(__GNUC__)
__attribute__((noinline)) /* called twice: once in flash */
#endif
static uint32_t rescale(uint32_t over, uint32_t inc_old, uint32_t inc_new)
{
    uint32_t r = over, t = 0;
    for (uint8_t k = 0; k < 17; k++) {
        r <<= 1;
        t <<= 1;
        if (r >= inc_old) {
            r -= inc_old;
            t |= 1;
        }
    }
    t = (t + 1) >> 1; /* round the 17th bit */
    if (t > 65535u)
        t = 65535u;
    return t * (inc_new >> 16) + ((t * (inc_new & 0xFFFFu) + 32768u) >> 16);
}

void swim_fw_gen_init(swim_fw_gen *g, int16_t amplitude, int16_t omega1, int16_t omega2)
{
    g->phase = 0;
    g->lobe = 0;
    g->amplitude = amplitude;
    g->inc[0] = swim_fw_increment(omega1);
    g->inc[1] = swim_fw_increment(omega2);
    g->pending = 0;
}

void swim_fw_gen_set(swim_fw_gen *g, int16_t omega1, int16_t omega2)
{
    g->next_inc[0] = swim_fw_increment(omega1);
    g->next_inc[1] = swim_fw_increment(omega2);
    g->pending = 1;
}

int16_t swim_fw_gen_tick(swim_fw_gen *g, uint8_t *cycle_end)
{
    *cycle_end = 0;
    uint32_t before = g->phase;
    g->phase += g->inc[g->lobe];
    if (g->phase < before) { /* past the end of the lobe */
        uint32_t over = g->phase;
        uint32_t old = g->inc[g->lobe];
        if (g->lobe == 1) {
            *cycle_end = 1;
            if (g->pending) {
                g->inc[0] = g->next_inc[0];
                g->inc[1] = g->next_inc[1];
                g->pending = 0;
            }
        }
        g->lobe ^= 1;
        /* the time past the boundary, at the new lobe's rate */
        g->phase = rescale(over, old, g->inc[g->lobe]);
    }
    int32_t s = swim_fw_half_sine(g->phase);
    int32_t phi = ((int32_t)g->amplitude * s) >> 15;
    return (int16_t)(g->lobe ? -phi : phi);
}

void swim_fw_mean_reset(swim_fw_mean *m)
{
    m->first = 0;
    m->sum = 0;
    m->count = 0;
    m->low = m->high = 0;
}

void swim_fw_mean_add(swim_fw_mean *m, int16_t heading)
{
    if (m->count == 0)
        m->first = heading;
    int16_t d = (int16_t)(uint16_t)((uint16_t)heading - (uint16_t)m->first);
    m->sum += d;
    if (d < m->low)
        m->low = d;
    if (d > m->high)
        m->high = d;
    if (m->count < 0xFFFFu)
        m->count++;
}

int16_t swim_fw_mean_value(const swim_fw_mean *m)
{
    if (m->count == 0)
        return m->first;
    int32_t d = m->sum / (int32_t)m->count;
    return (int16_t)(uint16_t)((uint16_t)m->first + (uint16_t)(int16_t)d);
}

void swim_fw_init(swim_fw *fw, const swim_fw_table_q15 *table, int16_t amplitude,
                  int16_t reference, uint8_t autostart)
{
    *fw = (swim_fw){.table = table, .reference = reference}; /* the rest zero */
    fw->omega1 = fw->omega2 = fw->next1 = fw->next2 = 16384;
    fw->mode = fw->wanted = autostart ? SWIM_FW_REFERENCE : SWIM_FW_IDLE;
    fw->gen.amplitude = amplitude; /* the rates come with the first cycle (begin_cycle) */
    fw->gen.inc[0] = fw->gen.inc[1] = 1; /* phase 0 rescaled from them stays 0 */
}

void swim_fw_set_reference(swim_fw *fw, int16_t reference)
{
    fw->reference = reference;
    fw->wanted = SWIM_FW_REFERENCE;
    if (fw->mode == SWIM_FW_IDLE)
        fw->mode = SWIM_FW_REFERENCE;
}

void swim_fw_set_gait(swim_fw *fw, int16_t omega1, int16_t omega2)
{
    fw->wanted = SWIM_FW_GAIT;
    if (fw->mode == SWIM_FW_IDLE) { /* the first cycle's, at once: a second is the next's */
        fw->mode = SWIM_FW_GAIT;
        fw->omega1 = omega1;
        fw->omega2 = omega2;
        fw->start_given = 1;
        fw->pending = 0;
        return;
    }
    fw->next1 = omega1;
    fw->next2 = omega2;
    fw->pending = 1;
}

uint8_t swim_fw_set_gait_now(swim_fw *fw, int16_t omega1, int16_t omega2)
{
    if (fw->mode != SWIM_FW_GAIT || !fw->started || fw->cycle_ticks > SWIM_FW_GRACE_TICKS) {
        uint8_t idle = fw->mode == SWIM_FW_IDLE;
        /* the gait of a cycle past its grace: late (once: a cycle that began
         * without one is counted already) */
        if (fw->mode == SWIM_FW_GAIT && fw->started && !fw->awaiting)
            fw->late++;
        swim_fw_set_gait(fw, omega1, omega2);
        return idle;
    }
    fw->omega1 = omega1;
    fw->omega2 = omega2;
    fw->switched = fw->cycle_ticks;
    fw->gen.inc[0] = swim_fw_increment(omega1); /* from the phase it is at: phi goes on */
    fw->gen.inc[1] = swim_fw_increment(omega2);
    fw->late -= fw->awaiting;
    fw->awaiting = 0;
    return 1;
}

void swim_fw_stop(swim_fw *fw)
{
    fw->mode = fw->wanted = SWIM_FW_IDLE;
    fw->started = 0;
    fw->pending = fw->start_given = fw->awaiting = 0;
    swim_fw_mean_reset(&fw->mean);
}

uint8_t swim_fw_mode(const swim_fw *fw)
{
    return fw->mode;
}

/* The gait of the cycle that starts, in the mode it starts in: the host's
 * (the last one again, counted late, when none came), or the table's on
 * the error to the reference after a cycle of asymmetry asym. */
static void next_gait(swim_fw *fw, int16_t heading, int16_t asym, int16_t *w1, int16_t *w2)
{
    fw->mode = fw->wanted;
    if (fw->start_given) { /* the host's first gait, given while idle */
        fw->start_given = 0;
        *w1 = fw->omega1;
        *w2 = fw->omega2;
        return;
    }
    if (fw->mode == SWIM_FW_GAIT) {
        fw->awaiting = !fw->pending;
        fw->late += fw->awaiting; /* until a GAIT for the cycle comes in its grace */
        *w1 = fw->pending ? fw->next1 : fw->omega1;
        *w2 = fw->pending ? fw->next2 : fw->omega2;
        fw->pending = 0;
        return;
    }
    fw->last_error = (int16_t)(uint16_t)((uint16_t)fw->reference - (uint16_t)heading);
    swim_fw_lookup_q15(fw->table, fw->last_error, asym, w1, w2);
}

/* The cycle that starts now: its gait, from this tick on, the phase into
 * its first lobe rescaled to the new rate; phi there. */
static int16_t begin_cycle(swim_fw *fw, int16_t heading, int16_t asym)
{
    int16_t w1, w2;
    fw->cycle_ticks = 0;
    next_gait(fw, heading, asym, &w1, &w2);
    fw->omega1 = fw->begun1 = w1;
    fw->omega2 = fw->begun2 = w2;
    fw->switched = 0;
    swim_fw_gen *g = &fw->gen;
    uint32_t old = g->inc[0];
    g->inc[0] = swim_fw_increment(w1);
    g->inc[1] = swim_fw_increment(w2);
    g->pending = 0;
    g->phase = rescale(g->phase, old, g->inc[0]);
    int32_t s = swim_fw_half_sine(g->phase);
    return (int16_t)(((int32_t)g->amplitude * s) >> 15);
}

int16_t swim_fw_tick(swim_fw *fw, int16_t heading)
{
    if (fw->mode == SWIM_FW_IDLE)
        return 0;
    if (!fw->started) { /* the first cycle: from the heading now, at rest */
        fw->started = 1;
        fw->gen.phase = 0;
        fw->gen.lobe = 0;
        begin_cycle(fw, heading, 0);
    }
    swim_fw_mean_add(&fw->mean, heading);
    if (fw->cycle_ticks < 255)
        fw->cycle_ticks++;
    uint8_t end;
    int16_t phi = swim_fw_gen_tick(&fw->gen, &end);
    if (end) {
        fw->cycles++;
        fw->last_mean = swim_fw_mean_value(&fw->mean);
        fw->last_low = swim_fw_mean_low(&fw->mean);
        fw->last_high = swim_fw_mean_high(&fw->mean);
        swim_fw_mean_reset(&fw->mean);
        phi = begin_cycle(fw, fw->last_mean, (int16_t)(fw->omega1 - fw->omega2));
    }
    return phi;
}
