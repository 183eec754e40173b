/* The controller table's values as the board stores them: q15 and float
 * conversions and the one quantisation rule. */
#include "swim_table_data.h"

#include <math.h>
#include <stdio.h>

#include "swim_checked.h"
#include "swim_fw.h"
#include "swim_geom.h"

static const struct {
    const char *name;
} type_names[] = {{"q15"}, {"float"}};
const swim_names swim_table_types = SWIM_NAMES(type_names);

const char *swim_table_type_name(swim_table_type t)
{
    return (size_t)t < swim_table_types.count ? swim_names_name(&swim_table_types, t) : "?";
}

double swim_table_node_error(int i, int n)
{
    return -M_PI + 2 * M_PI * i / (n - 1);
}

double swim_table_node_asym(int j, int m)
{
    return m == 1 ? 0.0 : -SWIM_FW_OMEGA_SCALE + 2 * SWIM_FW_OMEGA_SCALE * j / (m - 1);
}

uint64_t swim_table_values_checksum(const swim_table_values *v)
{
    char buf[64];
    uint64_t h = SWIM_FNV1A64_INIT;
    for (int k = 0; k < v->n * v->m; k++) {
        int len = v->type == SWIM_TABLE_Q15
                      ? snprintf(buf, sizeof buf, "%d,%d;", v->q1[k], v->q2[k])
                      : snprintf(buf, sizeof buf, "%.9g,%.9g;", v->f1[k], v->f2[k]);
        h = swim_fnv1a64_more(h, buf, (size_t)len);
    }
    return h;
}

int16_t swim_table_omega_q15(double omega)
{
    double q = round(omega / SWIM_FW_OMEGA_SCALE * 32768.0);
    return (int16_t)(q > 32767 ? 32767 : q < -32768 ? -32768 : q);
}

double swim_table_omega_of_q15(int16_t q)
{
    return q / 32768.0 * SWIM_FW_OMEGA_SCALE;
}

double swim_table_angle_of_q15(int16_t q)
{
    return q / 32768.0 * M_PI;
}

int16_t swim_table_angle_q15(double angle)
{
    long q = lround(swim_wrap_angle(angle) / M_PI * 32768);
    return (int16_t)(q >= 32768 ? q - 65536 : q);
}

int swim_table_shift(int m)
{
    int shift = 16;
    while (m > 1 && (1 << (16 - shift)) < m - 1)
        shift--;
    return shift;
}

int swim_table_shape_ok(int n, int m)
{
    return n >= 3 && m >= 1 && (m == 1 || ((m - 1) & (m - 2)) == 0) &&
           (long)n * m <= SWIM_TABLE_MAX;
}

double swim_table_stored(swim_table_type type, double omega, double top)
{
    const double limit = top * (1 + 1e-9);
    if (type == SWIM_TABLE_Q15) {
        int16_t q = swim_table_omega_q15(omega);
        if (swim_table_omega_of_q15(q) > limit && q > -32768)
            q--;
        return swim_table_omega_of_q15(q);
    }
    float f = (float)omega;
    while ((double)f > limit)
        f = nextafterf(f, 0.0f);
    return f;
}

swim_status swim_table_quantise(const swim_table *t, swim_table_type type, double omega_min,
                                double top, swim_table_values *out, int *bad_entry,
                                double *bad_value)
{
    swim_status st = SWIM_OK;
    out->type = type;
    out->n = t->n;
    out->m = t->m;
    for (int k = 0; k < t->n * t->m; k++) {
        double w[2] = {swim_table_stored(type, t->omega1[k], top),
                       swim_table_stored(type, t->omega2[k], top)};
        for (int i = 0; i < 2; i++)
            if (st == SWIM_OK && !(w[i] <= top * (1 + 1e-9) && w[i] >= omega_min - 1e-3)) {
                st = SWIM_ERR_INVALID;
                *bad_entry = k;
                *bad_value = w[i];
            }
        out->q1[k] = swim_table_omega_q15(w[0]);
        out->q2[k] = swim_table_omega_q15(w[1]);
        out->f1[k] = (float)w[0];
        out->f2[k] = (float)w[1];
    }
    return st;
}
