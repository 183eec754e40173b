#include "swim_fw.h"

/* int is 16 bits on AVR: every product below is widened explicitly. */

void swim_fw_lookup_q15(const swim_fw_table_q15 *t, int16_t error, int16_t *omega1,
                        int16_t *omega2)
{
    /* position (error + pi) / (2 pi) * (n - 1), as 16.16 fixed point */
    uint32_t u = (uint32_t)((int32_t)error + 32768) * (uint32_t)(t->n - 1);
    uint16_t i = (uint16_t)(u >> 16);
    int32_t f = (int32_t)(u & 0xFFFFu);
    int32_t a1 = SWIM_FW_READ16(&t->omega1[i]), b1 = SWIM_FW_READ16(&t->omega1[i + 1]);
    int32_t a2 = SWIM_FW_READ16(&t->omega2[i]), b2 = SWIM_FW_READ16(&t->omega2[i + 1]);
    *omega1 = (int16_t)(a1 + (((b1 - a1) * f) >> 16));
    *omega2 = (int16_t)(a2 + (((b2 - a2) * f) >> 16));
}

void swim_fw_lookup_f(const swim_fw_table_f *t, float error, float *omega1, float *omega2)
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
    float f = u - (float)i;
    float a1 = SWIM_FW_READF(&t->omega1[i]), b1 = SWIM_FW_READF(&t->omega1[i + 1]);
    float a2 = SWIM_FW_READF(&t->omega2[i]), b2 = SWIM_FW_READF(&t->omega2[i + 1]);
    *omega1 = a1 + (b1 - a1) * f;
    *omega2 = a2 + (b2 - a2) * f;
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
     * round(2^17 * 8 / (50 pi) * 2^16) = 437481776. */
#if SWIM_FW_TICK_HZ != 50
#error "swim_fw_increment's constant is for 50 Hz: recompute it"
#endif
    const uint64_t k = 437481776ULL;
    if (omega < 1)
        omega = 1;
    return (uint32_t)(((uint64_t)(uint16_t)omega * k) >> 16);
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
        g->phase = (uint32_t)(((uint64_t)over * g->inc[g->lobe]) / old);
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
}

void swim_fw_mean_add(swim_fw_mean *m, int16_t heading)
{
    if (m->count == 0)
        m->first = heading;
    m->sum += (int16_t)(uint16_t)((uint16_t)heading - (uint16_t)m->first);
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
                  int16_t reference)
{
    fw->table = table;
    fw->reference = reference;
    fw->started = 0;
    fw->last_mean = 0;
    fw->last_error = 0;
    swim_fw_mean_reset(&fw->mean);
    swim_fw_gen_init(&fw->gen, amplitude, 16384, 16384);
}

void swim_fw_set_reference(swim_fw *fw, int16_t reference)
{
    fw->reference = reference;
}

int16_t swim_fw_tick(swim_fw *fw, int16_t heading)
{
    int16_t w1, w2;
    if (!fw->started) { /* the first cycle: from the heading now */
        fw->started = 1;
        fw->last_error = (int16_t)(uint16_t)((uint16_t)fw->reference - (uint16_t)heading);
        swim_fw_lookup_q15(fw->table, fw->last_error, &w1, &w2);
        swim_fw_gen_init(&fw->gen, fw->gen.amplitude, w1, w2);
    }
    swim_fw_mean_add(&fw->mean, heading);
    uint8_t end;
    int16_t phi = swim_fw_gen_tick(&fw->gen, &end);
    if (end) {
        fw->last_mean = swim_fw_mean_value(&fw->mean);
        swim_fw_mean_reset(&fw->mean);
        fw->last_error = (int16_t)(uint16_t)((uint16_t)fw->reference - (uint16_t)fw->last_mean);
        swim_fw_lookup_q15(fw->table, fw->last_error, &w1, &w2);
        /* the boundary has just passed: the new gait runs from this tick
         * on, its first lobe's phase rescaled to the new rate */
        uint32_t old = fw->gen.inc[0];
        swim_fw_gen_set(&fw->gen, w1, w2);
        fw->gen.inc[0] = fw->gen.next_inc[0];
        fw->gen.inc[1] = fw->gen.next_inc[1];
        fw->gen.pending = 0;
        fw->gen.phase = (uint32_t)(((uint64_t)fw->gen.phase * fw->gen.inc[0]) / old);
        int32_t s = swim_fw_half_sine(fw->gen.phase);
        phi = (int16_t)(((int32_t)fw->gen.amplitude * s) >> 15);
    }
    return phi;
}
