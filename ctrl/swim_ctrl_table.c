/* [controller] kind = table: the exported table run by the firmware's own
 * lookup (firmware/swim_fw.c compiled on the host), in q15 or float as the
 * table says, with the heading error quantised as the board would. */
#include <stdio.h>
#include <stdlib.h>

#include "swim_controller.h"
#include "swim_fw.h"

typedef struct {
    const swim_table_values *t;
    swim_fw_table_q15 q;
    swim_fw_table_f f;
    int16_t last1, last2;   /* the gait decided last, as the board keeps it */
    float last1f, last2f;
    int started;
    double heading;
} table_state;

static swim_status table_alloc(const swim_ctrl_config *cfg, const void *settings, void **state,
                               char *why, size_t size)
{
    (void)settings;
    const swim_table_values *t = cfg->table;
    if (!t || !swim_table_shape_ok(t->n, t->m)) {
        snprintf(why, size, "kind = table needs a controller table");
        return SWIM_ERR_INVALID;
    }
    table_state *s = calloc(1, sizeof *s);
    if (!s)
        return SWIM_ERR_NOMEM;
    s->t = t;
    s->q = (swim_fw_table_q15){(uint16_t)t->n, (uint16_t)t->m,
                               (uint8_t)swim_table_shift(t->m), t->q1, t->q2};
    s->f = (swim_fw_table_f){(uint16_t)t->n, (uint16_t)t->m, t->f1, t->f2};
    *state = s;
    return SWIM_OK;
}

static void table_reset(void *state, swim_pose start)
{
    table_state *s = state;
    s->started = 0;
    s->heading = start.theta;
}

static void table_observe(void *state, const swim_ctrl_measurement *m)
{
    ((table_state *)state)->heading = m->heading;
}

static swim_status table_decide(void *state, const swim_goal *goal,
                                swim_ctrl_decision *out)
{
    table_state *s = state;
    double error = swim_wrap_angle(goal->heading_ref - s->heading);
    if (s->t->type == SWIM_TABLE_Q15) {
        int16_t a, b;
        int16_t asym = s->started ? (int16_t)(s->last1 - s->last2) : 0;
        swim_fw_lookup_q15(&s->q, swim_table_angle_q15(error), asym, &a, &b);
        s->last1 = a;
        s->last2 = b;
        out->omega1 = swim_table_omega_of_q15(a);
        out->omega2 = swim_table_omega_of_q15(b);
    } else {
        float a, b;
        swim_fw_lookup_f(&s->f, (float)error, s->started ? s->last1f - s->last2f : 0.0f, &a, &b);
        s->last1f = a;
        s->last2f = b;
        out->omega1 = a;
        out->omega2 = b;
    }
    s->started = 1;
    out->status = "table";
    return SWIM_OK;
}

const swim_controller_type swim_ctrl_table = {
    .name = "table",
    .alloc = table_alloc,
    .reset = table_reset,
    .observe = table_observe,
    .decide = table_decide,
    .free = free,
};
