/* The robot and servo keys in a file's header: written as every output's
 * header gives them, and checked against a scenario's. */
#include "swim_params_file.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "swim_number.h"

void swim_params_write(FILE *f, const swim_robot *robot, double amplitude, double max_rate)
{
    char num[32];
    for (size_t i = 0; i < swim_robot_keys.count; i++)
        fprintf(f, "# robot.%s = %s\n", swim_robot_keys.key[i].key,
                swim_format_double(swim_key_get(&swim_robot_keys.key[i], robot), num, sizeof num));
    fprintf(f, "# servo.amplitude_deg = %s\n",
            swim_format_double(amplitude * 180 / M_PI, num, sizeof num));
    fprintf(f, "# servo.max_rate = %s\n", swim_format_double(max_rate, num, sizeof num));
}

static swim_status same(const char *name, const char *what, const swim_header_kv *kv, int n,
                        const char *key, double want, swim_error *err)
{
    double got;
    swim_status st = swim_header_number(name, kv, n, key, &got, err);
    if (st != SWIM_OK)
        return st;
    if (fabs(got - want) > 1e-12 * fmax(fabs(got), fabs(want))) {
        char where[SWIM_ORIGIN_MAX];
        snprintf(where, sizeof where, "%s:%d", name, swim_header_find(kv, n, key)->line);
        swim_error_set(err, where, NULL, NULL,
                       "the %s was made with %s = %.10g but the scenario has %.10g: "
                       "make it again for these parameters", what, key, got, want);
        return SWIM_ERR_INVALID;
    }
    return SWIM_OK;
}

swim_status swim_params_check(const char *name, const char *what, const swim_header_kv *kv,
                              int n, const swim_robot *robot, const swim_servo *servo,
                              swim_error *err)
{
    char key[96];
    swim_status st;
    for (size_t i = 0; robot && i < swim_robot_keys.count; i++) {
        snprintf(key, sizeof key, "robot.%s", swim_robot_keys.key[i].key);
        if ((st = same(name, what, kv, n, key, swim_key_get(&swim_robot_keys.key[i], robot),
                       err)) != SWIM_OK)
            return st;
    }
    if (servo &&
        ((st = same(name, what, kv, n, "servo.amplitude_deg", servo->amplitude * 180 / M_PI, err)) != SWIM_OK ||
         (st = same(name, what, kv, n, "servo.max_rate", servo->max_rate, err)) != SWIM_OK))
        return st;
    return SWIM_OK;
}
