/* FIT.ini: the start robot ([robot], [servo]), the integrator ([sim]) and
 * [fit]: the free keys, their bounds, the experiments (a scenario giving
 * the gait, the start pose and the current; a tracker's CSV) and the
 * weights (docs/calibration.md). */
#ifndef SWIM_FIT_FILE_H
#define SWIM_FIT_FILE_H

#include "swim_fit.h"
#include "swim_ini.h"

#define SWIM_FIT_MAX_EXPERIMENTS 64
#define SWIM_FIT_PATH 1024
/* a free time offset's default bound, and the widest one, s */
#define SWIM_FIT_OFFSET_BOUND 0.5
#define SWIM_FIT_OFFSET_MAX 5.0

typedef struct {
    char path[SWIM_FIT_PATH];
    swim_robot robot;               /* the start values, and the fixed ones */
    swim_servo servo;
    swim_fit_settings set;
    int bound_given[SWIM_FIT_MAX_FREE];
    int n_exp;
    swim_fit_experiment exp[SWIM_FIT_MAX_EXPERIMENTS];
    char scenario[SWIM_FIT_MAX_EXPERIMENTS][SWIM_FIT_PATH]; /* as given, for reports */
    char data[SWIM_FIT_MAX_EXPERIMENTS][SWIM_FIT_PATH];
    char pulses[SWIM_FIT_MAX_EXPERIMENTS][SWIM_FIT_PATH];  /* [record] pulses ("": none) */
    swim_servo_pulse *own_pulse[SWIM_FIT_MAX_EXPERIMENTS];
    long *own_inexact[SWIM_FIT_MAX_EXPERIMENTS];
} swim_fit_config;

/* Reads FIT.ini with its overrides ("section.key=value"), every
 * experiment's scenario and data. On failure err holds one line naming
 * file:line (or the -s override), section and key, and nothing is left
 * to free. */
swim_status swim_fit_config_load(const char *path, const char *const *overrides, int n_overrides,
                                 swim_fit_config *cfg, swim_error *err);
void swim_fit_config_free(swim_fit_config *cfg);

/* Keys that may appear more than once: fit.experiment, fit.bound. */
int swim_fit_key_repeatable(const char *section, const char *key);

#endif
