/* The servo input phi(t) of eq. (10): lobes, segments, period, rate check. */
#include "swim_gait.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "swim_number.h"

double swim_gait_period(double omega1, double omega2)
{
    return M_PI / omega1 + M_PI / omega2;
}

double swim_gait_duration(const swim_gait *g)
{
    double t = 0.0;
    for (int i = 0; i < g->n_segments; i++)
        t += g->segment[i].cycles *
             swim_gait_period(g->segment[i].omega1, g->segment[i].omega2);
    return t;
}

long swim_gait_total_cycles(const swim_gait *g)
{
    long n = 0;
    for (int i = 0; i < g->n_segments; i++)
        n += g->segment[i].cycles;
    return n;
}

swim_status swim_gait_add(swim_gait *g, double omega1, double omega2, int cycles)
{
    if (g->n_segments >= SWIM_GAIT_MAX_SEGMENTS)
        return SWIM_ERR_INVALID;
    swim_segment *s = &g->segment[g->n_segments++];
    s->omega1 = omega1;
    s->omega2 = omega2;
    s->cycles = cycles;
    return SWIM_OK;
}

swim_status swim_gait_validate(const swim_gait *g, double max_rate,
                               int *bad_segment, char *msg, size_t msg_size)
{
    if (g->n_segments < 1) {
        *bad_segment = -1;
        snprintf(msg, msg_size, "the gait has no segment");
        return SWIM_ERR_INVALID;
    }
    for (int i = 0; i < g->n_segments; i++) {
        const swim_segment *s = &g->segment[i];
        *bad_segment = i;
        if (!(isfinite(s->omega1) && isfinite(s->omega2) && s->omega1 > 0 &&
              s->omega2 > 0)) {
            snprintf(msg, msg_size, "omega1 and omega2 must be finite and > 0");
            return SWIM_ERR_INVALID;
        }
        if (s->cycles < 1 || s->cycles > 1000000) {
            snprintf(msg, msg_size, "cycles must be in 1..1000000 (got %d)",
                     s->cycles);
            return SWIM_ERR_INVALID;
        }
        double rate = g->amplitude * fmax(s->omega1, s->omega2);
        if (rate > max_rate * (1 + 1e-12)) {
            snprintf(msg, msg_size,
                     "servo rate A*max(omega1, omega2) = %.4g rad/s exceeds "
                     "max_rate %.4g rad/s (omega <= %.4g rad/s at this A)",
                     rate, max_rate, max_rate / g->amplitude);
            return SWIM_ERR_INVALID;
        }
    }
    return SWIM_OK;
}

swim_lobe swim_lobe_make(double t0, double omega1, double omega2, int half,
                         double amplitude)
{
    swim_lobe l;
    l.amplitude = amplitude;
    if (half == 0) {
        l.t_start = t0;
        l.omega = omega1;
        l.sign = 1.0;
    } else {
        l.t_start = t0 + M_PI / omega1;
        l.omega = omega2;
        l.sign = -1.0;
    }
    l.t_end = l.t_start + M_PI / l.omega;
    l.ramp = 0;
    l.phi0 = l.rate = 0;
    return l;
}

swim_lobe swim_lobe_ramp(double t_start, double t_end, double phi0, double rate)
{
    swim_lobe l = {t_start, t_end, 0.0, 1.0, 0.0, 1, phi0, rate};
    return l;
}

void swim_lobe_eval(const swim_lobe *l, double t, double *phi, double *phi_dot)
{
    if (l->ramp) {
        *phi = l->phi0 + l->rate * (t - l->t_start);
        *phi_dot = l->rate;
        return;
    }
    double p = swim_lobe_phase(l, t);
    double a = l->sign * l->amplitude;
    *phi = a * sin(p);
    *phi_dot = a * l->omega * cos(p);
}

double swim_gait_cycle_effort(double amplitude, double omega1, double omega2)
{
    return amplitude * amplitude * M_PI * (omega1 + omega2) / 2.0;
}

/* ---- [gait]: omega1, omega2 and cycles (one segment), or segment lines ---- */

void swim_gait_keys_default(swim_gait_keys *k)
{
    memset(k, 0, sizeof *k);
    k->omega1 = k->omega2 = SWIM_GAIT_OMEGA;
    k->cycles = SWIM_GAIT_CYCLES;
}

static void keys_default(void *obj)
{
    swim_gait_keys_default(obj);
}

static swim_status not_both(swim_gait_keys *k, char *why, size_t size)
{
    if (k->plain && k->segments) {
        snprintf(why, size, "give either omega1/omega2/cycles or segment lines, not both");
        return SWIM_ERR_INVALID;
    }
    return SWIM_OK;
}

static swim_status omega(const char *value, double *w, char *why, size_t size)
{
    if (!swim_parse_double(value, w)) {
        snprintf(why, size, "'%s' is not a finite decimal number", value);
        return SWIM_ERR_INVALID;
    }
    if (!(*w > 0 && *w <= 1000)) {
        snprintf(why, size, "%s rad/s is out of range: need > 0 and <= 1000", value);
        return SWIM_ERR_INVALID;
    }
    return SWIM_OK;
}

/* A plain key read into *field (NULL: cycles); given, even when refused. */
static swim_status plain_key(swim_gait_keys *k, const swim_ini_entry *e, double *field,
                             char *why, size_t size)
{
    k->given = 1;
    swim_status st;
    if (field) {
        st = omega(e->value, field, why, size);
    } else if (!swim_parse_int(e->value, 1, 1000000, &k->cycles)) {
        snprintf(why, size, "'%s' is not a whole number in 1..1000000", e->value);
        st = SWIM_ERR_INVALID;
    } else {
        st = SWIM_OK;
    }
    if (st != SWIM_OK)
        return st;
    k->plain = 1;
    return not_both(k, why, size);
}

static swim_status omega1_key(void *obj, const swim_ini_entry *e, char *why, size_t size)
{
    swim_gait_keys *k = obj;
    return plain_key(k, e, &k->omega1, why, size);
}

static swim_status omega2_key(void *obj, const swim_ini_entry *e, char *why, size_t size)
{
    swim_gait_keys *k = obj;
    return plain_key(k, e, &k->omega2, why, size);
}

static swim_status cycles_key(void *obj, const swim_ini_entry *e, char *why, size_t size)
{
    return plain_key(obj, e, NULL, why, size);
}

static swim_status segment_key(void *obj, const swim_ini_entry *e, char *why, size_t size)
{
    swim_gait_keys *k = obj;
    k->given = 1;
    char w1[64], w2[64], n[64], extra[2];
    double a, b;
    long c;
    if (sscanf(e->value, "%63s %63s %63s %1s", w1, w2, n, extra) != 3) {
        snprintf(why, size, "'%s' is not 'omega1 omega2 cycles'", e->value);
        return SWIM_ERR_INVALID;
    }
    if (!swim_parse_double(w1, &a) || !swim_parse_double(w2, &b) ||
        !(a > 0 && a <= 1000 && b > 0 && b <= 1000)) {
        snprintf(why, size, "'%s': omegas must be numbers in (0, 1000] rad/s", e->value);
        return SWIM_ERR_INVALID;
    }
    if (!swim_parse_int(n, 1, 1000000, &c)) {
        snprintf(why, size, "'%s': cycles must be a whole number in 1..1000000", e->value);
        return SWIM_ERR_INVALID;
    }
    if (swim_gait_add(&k->gait, a, b, (int)c) != SWIM_OK) {
        snprintf(why, size, "more than %d segments", SWIM_GAIT_MAX_SEGMENTS);
        return SWIM_ERR_INVALID;
    }
    k->segments++;
    return not_both(k, why, size);
}

#define STR_(x) #x
#define STR(x) STR_(x)
static const swim_custom_key gait_custom[] = {
    {"omega1", omega1_key, "real", "rad/s", STR(SWIM_GAIT_OMEGA),
     "the first half-lobe's frequency (0, 1000]", 0},
    {"omega2", omega2_key, "real", "rad/s", STR(SWIM_GAIT_OMEGA),
     "the second half-lobe's frequency (0, 1000]", 0},
    {"cycles", cycles_key, "int", "cycles", STR(SWIM_GAIT_CYCLES), "cycles of (omega1, omega2)",
     0},
    {"segment", segment_key, "W1 W2 N", "rad/s, cycles", "",
     "repeatable, instead of omega1/omega2/cycles: N cycles of (W1, W2) rad/s, in order", 1},
};

const swim_section_part swim_gait_part = {"gait", NULL, SWIM_CUSTOM_KEYS(gait_custom),
                                          keys_default, NULL};

void swim_gait_keys_finish(swim_gait_keys *k, double amplitude)
{
    k->gait.amplitude = amplitude;
    if (!k->segments)
        swim_gait_add(&k->gait, k->omega1, k->omega2, (int)k->cycles);
}
