/* The plant interface: the dispatch to a plant's table. */
#include "swim_plant.h"

#include <stdlib.h>

struct swim_plant {
    const swim_plant_type *type;
    void *state;
};

static const struct {
    const char *name;
} stop_names[] = {{"completed"},      {"max_time"},     {"no_progress"},
                  {"failed"},         {"link_lost"},    {"servo_mismatch"},
                  {"servo_out_of_range"}, {"sensor_fault"}, {"tracker_lost"},
                  {"out_of_bounds"},  {"interrupted"}, {"tracker_implausible"},
                  {"fleet_stopped"}};
const swim_names swim_stop_reasons = SWIM_NAMES(stop_names);

const char *swim_stop_reason_name(swim_stop_reason r)
{
    return (size_t)r < swim_stop_reasons.count ? swim_names_name(&swim_stop_reasons, r) : "?";
}

swim_plant *swim_plant_make(const swim_plant_type *type, void *state)
{
    swim_plant *p = malloc(sizeof *p);
    if (!p) {
        type->free(state);
        return NULL;
    }
    p->type = type;
    p->state = state;
    return p;
}

swim_status swim_plant_create(const swim_plant_type *type, size_t state_size, swim_plant **out,
                              void **state)
{
    *out = NULL;
    *state = calloc(1, state_size);
    if (!*state)
        return SWIM_ERR_NOMEM;
    *out = swim_plant_make(type, *state);
    return *out ? SWIM_OK : SWIM_ERR_NOMEM;
}

void swim_plant_free(swim_plant *p)
{
    if (!p)
        return;
    p->type->free(p->state);
    free(p);
}

const swim_plant_type *swim_plant_type_of(const swim_plant *p)
{
    return p->type;
}

swim_status swim_plant_start(swim_plant *p, swim_pose start)
{
    return p->type->start(p->state, start);
}

swim_status swim_plant_advance(swim_plant *p, const swim_plant_command *cmd,
                               swim_plant_cycle *out)
{
    return p->type->advance(p->state, cmd, out);
}

double swim_plant_time(const swim_plant *p)
{
    return p->type->time(p->state);
}

void swim_plant_stop(swim_plant *p)
{
    p->type->stop(p->state);
}

void swim_plant_report(const swim_plant *p, swim_report *r)
{
    if (p->type->report)
        p->type->report(p->state, r);
}

const char *swim_plant_failure(const swim_plant *p, swim_stop_reason *reason)
{
    *reason = SWIM_STOP_FAILED;
    return p->type->failure ? p->type->failure(p->state, reason) : NULL;
}

void *swim_plant_state(const swim_plant *p, const swim_plant_type *type)
{
    return p->type == type ? p->state : NULL;
}

const swim_plant *swim_plant_base(const swim_plant *p)
{
    while (p->type->inner)
        p = p->type->inner(p->state);
    return p;
}

const struct swim_servo_record *swim_plant_record(const swim_plant *p, double *epoch)
{
    p = swim_plant_base(p);
    *epoch = 0;
    return p->type->record ? p->type->record(p->state, epoch) : NULL;
}
