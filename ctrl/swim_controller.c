/* The controller interface: the table of kinds and the dispatch to them. */
#include "swim_controller.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const swim_controller_type *const swim_controller_types[] = {
    &swim_ctrl_open, &swim_ctrl_pid, &swim_ctrl_mpc, &swim_ctrl_table, &swim_ctrl_firmware, NULL,
};
const swim_names swim_controller_names = SWIM_NAMES_OF_POINTERS(swim_controller_types);

struct swim_controller {
    const swim_controller_type *type;
    void *state;
};

const swim_controller_type *swim_controller_type_find(const char *name)
{
    return swim_names_find(&swim_controller_names, name);
}

swim_status swim_controller_new(const swim_controller_type *type, const swim_ctrl_config *cfg,
                                swim_controller **out, char *why, size_t size)
{
    *out = NULL;
    swim_controller *c = calloc(1, sizeof *c);
    if (!c) {
        snprintf(why, size, "out of memory");
        return SWIM_ERR_NOMEM;
    }
    c->type = type;
    swim_status st = type->alloc(cfg, &c->state, why, size);
    if (st != SWIM_OK) {
        free(c);
        return st;
    }
    swim_pose origin = {0, 0, 0};
    type->reset(c->state, origin);
    *out = c;
    return SWIM_OK;
}

void swim_controller_free(swim_controller *c)
{
    if (!c)
        return;
    c->type->free(c->state);
    free(c);
}

const char *swim_controller_name(const swim_controller *c)
{
    return c->type->name;
}

void swim_controller_reset(swim_controller *c, swim_pose start)
{
    c->type->reset(c->state, start);
}

void swim_controller_observe(swim_controller *c, const swim_ctrl_measurement *m)
{
    c->type->observe(c->state, m);
}

swim_status swim_controller_decide(swim_controller *c, const swim_goal *goal,
                                   swim_ctrl_decision *out)
{
    return c->type->decide(c->state, goal, out);
}

void *swim_controller_state(const swim_controller *c, const swim_controller_type *type)
{
    return c->type == type ? c->state : NULL;
}

void swim_controller_stats(const swim_controller *c, swim_ctrl_stats *out)
{
    memset(out, 0, sizeof *out);
    if (c->type->stats)
        c->type->stats(c->state, out);
}
