/* The servo input phi(t) of eq. (10): lobes, segments, period, rate check. */
#include "swim_gait.h"

#include <math.h>
#include <stdio.h>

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
