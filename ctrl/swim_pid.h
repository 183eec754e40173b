/* The PID baseline: heading error -> wanted heading change per cycle
 * (kp e + ki sum e + kd (e - e_prev), the integral clamped so that it alone
 * never asks for more than the strongest turn) -> gait through the map's
 * inverse. */
#ifndef SWIM_PID_H
#define SWIM_PID_H

#include "swim_keys.h"
#include "swim_section.h"
#include "swim_turn_table.h"

typedef struct {
    double kp, ki, kd;      /* per cycle: turn (rad/cycle) per rad of error */
} swim_pid_gains;

typedef struct {
    swim_pid_gains g;
    const swim_turn_table *table;
    double integral, e_prev;
    int started;
} swim_pid;

void swim_pid_gains_default(swim_pid_gains *g);
/* The PID's keys of [controller]: kp, ki, kd. */
extern const swim_key_table swim_pid_keys;
/* Its section part: [controller] kp, ki, kd (a kind's settings part). */
extern const swim_section_part swim_pid_part;
swim_status swim_pid_gains_validate(const swim_pid_gains *g, const char **bad_key, char *why,
                                    size_t why_size);
void swim_pid_init(swim_pid *p, const swim_pid_gains *g, const swim_turn_table *t);
/* error = wrap(reference - measured); returns the wanted turn. */
double swim_pid_step(swim_pid *p, double error, double *omega1, double *omega2);

#endif
