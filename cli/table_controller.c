#include "table_controller.h"

#include <math.h>
#include <stdlib.h>

#include "cli_common.h"
#include "swim_fw.h"
#include "swim_table_io.h"

typedef struct {
    swim_table_loaded t;
    swim_fw_table_q15 q;
    swim_fw_table_f f;
    int16_t last1, last2;   /* the gait decided last, as the board keeps it */
    float last1f, last2f;
    int started;
} table_state;

static void decide(void *user, double error, double *w1, double *w2)
{
    table_state *s = user;
    if (s->t.type == SWIM_TABLE_Q15) {
        /* wrap to [-pi, pi) and quantise as the board's int16 angles do */
        double e = remainder(error, 2 * M_PI);
        long q = lround(e / M_PI * 32768);
        int16_t eq = (int16_t)(q >= 32768 ? q - 65536 : q);
        int16_t a, b;
        int16_t asym = s->started ? (int16_t)(s->last1 - s->last2) : 0;
        swim_fw_lookup_q15(&s->q, eq, asym, &a, &b);
        s->last1 = a;
        s->last2 = b;
        *w1 = a / 32768.0 * SWIM_FW_OMEGA_SCALE;
        *w2 = b / 32768.0 * SWIM_FW_OMEGA_SCALE;
    } else {
        float a, b;
        swim_fw_lookup_f(&s->f, (float)error, s->started ? s->last1f - s->last2f : 0.0f, &a, &b);
        s->last1f = a;
        s->last2f = b;
        *w1 = a;
        *w2 = b;
    }
    s->started = 1;
}

int swim_cli_table_controller(const char *cmd, const swim_scenario *sc, swim_ctrl_external *out)
{
    if (!sc->table_path[0])
        return swim_cli_error(cmd, SWIM_EXIT_USAGE,
                              "%s: [controller] kind = table needs table = path/to/swim_table.h "
                              "(or its .csv)", sc->path);
    table_state *s = malloc(sizeof *s);
    if (!s)
        return swim_cli_error(cmd, SWIM_EXIT_RUN, "out of memory");
    swim_error err;
    if (swim_table_load(sc->table_path, &sc->robot, &sc->servo, &s->t, &err) != SWIM_OK) {
        free(s);
        return swim_cli_error(cmd, SWIM_EXIT_USAGE, "%s", err.msg);
    }
    s->q = (swim_fw_table_q15){(uint16_t)s->t.n, (uint16_t)s->t.m,
                               (uint8_t)swim_table_shift(s->t.m), s->t.q1, s->t.q2};
    s->f = (swim_fw_table_f){(uint16_t)s->t.n, (uint16_t)s->t.m, s->t.f1, s->t.f2};
    s->started = 0;
    out->user = s;
    out->decide = decide;
    return SWIM_EXIT_OK;
}

swim_status swim_table_controller_from(const swim_table *t, swim_ctrl_external *out)
{
    table_state *s = malloc(sizeof *s);
    if (!s)
        return SWIM_ERR_NOMEM;
    s->t.type = SWIM_TABLE_Q15;
    s->t.n = t->n;
    s->t.m = t->m;
    for (int k = 0; k < t->n * t->m; k++) {
        s->t.q1[k] = swim_table_omega_q15(t->omega1[k]);
        s->t.q2[k] = swim_table_omega_q15(t->omega2[k]);
    }
    s->q = (swim_fw_table_q15){(uint16_t)t->n, (uint16_t)t->m, (uint8_t)swim_table_shift(t->m),
                               s->t.q1, s->t.q2};
    s->started = 0;
    out->user = s;
    out->decide = decide;
    return SWIM_OK;
}

void swim_cli_table_controller_free(swim_ctrl_external *c)
{
    free(c->user);
    c->user = NULL;
}
