/* servo.csv: the pulses a board sent its servo (swim drive and swim run
 * with kind = firmware write it beside experiment.ini: [record] pulses):
 * a header t,width_us,phi, then a row a pulse: when it rose (s, from the
 * first cycle's start, increasing), how long it lasted (us) and the phi it
 * commands (rad); lines starting with '#' are comments. */
#ifndef SWIM_PULSES_IO_H
#define SWIM_PULSES_IO_H

#include "swim_ini.h"
#include "swim_servo_model.h"

#define SWIM_PULSES_MAX 10000000

/* On failure err says file:line and *out is NULL. */
swim_status swim_pulses_read(const char *path, swim_servo_pulse **out, long *n, swim_error *err);
swim_status swim_pulses_parse(const char *name, const char *text, size_t size,
                              swim_servo_pulse **out, long *n, swim_error *err);

#endif
