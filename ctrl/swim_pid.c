/* The PID baseline: a wanted turn from the heading error, a gait from the map's inverse. */
#include "swim_pid.h"

#include <math.h>

#define GAIN(f) offsetof(swim_pid_gains, f)
static const swim_key pid_keys[] = {
    SWIM_KEY_R("kp", GAIN(kp), 1.0, 0, 100, 0, "1", "turn per cycle per rad of error"),
    SWIM_KEY_R("ki", GAIN(ki), 1.0, 0, 100, 0, "1", "turn per cycle per rad of summed error"),
    SWIM_KEY_R("kd", GAIN(kd), 1.0, 0, 100, 0, "1", "turn per cycle per rad of error change"),
};
const swim_key_table swim_pid_keys = SWIM_KEY_TABLE(pid_keys);

swim_status swim_pid_gains_validate(const swim_pid_gains *g, const char **bad_key, char *why,
                                    size_t size)
{
    return swim_keys_validate(&swim_pid_keys, g, bad_key, why, size);
}

SWIM_SECTION_VALIDATE(gains, swim_pid_gains_validate)
const swim_section_part swim_pid_part = {"controller", &swim_pid_keys, NULL, 0, NULL, gains_ok};

void swim_pid_gains_default(swim_pid_gains *g)
{
    g->kp = 0.7;
    g->ki = 0.05;
    g->kd = 0.1;
}

void swim_pid_init(swim_pid *p, const swim_pid_gains *g, const swim_turn_table *t)
{
    p->g = *g;
    p->table = t;
    p->integral = 0;
    p->e_prev = 0;
    p->started = 0;
}

double swim_pid_step(swim_pid *p, double e, double *w1, double *w2)
{
    const swim_turn_table *t = p->table;
    double de = p->started ? e - p->e_prev : 0;
    p->started = 1;
    p->e_prev = e;
    p->integral += e;
    if (p->g.ki > 0) {
        double cap = fmax(-t->turn_min, t->turn_max) / p->g.ki;
        p->integral = fmax(-cap, fmin(cap, p->integral));
    }
    double turn = p->g.kp * e + p->g.ki * p->integral + p->g.kd * de;
    turn = fmax(t->turn_min, fmin(t->turn_max, turn));
    swim_turn_table_gait(t, turn, w1, w2);
    return turn;
}
