/* Motion primitives: forward, turn in place, out-and-back, step by step. */
#include "swim_plan.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "swim_number.h"

void swim_plan_init(swim_plan *p)
{
    memset(p, 0, sizeof *p);
    p->tolerance = 5 * M_PI / 180;
    p->timeout = 20;
}

#define PLAN(f) offsetof(swim_plan, f)
static const swim_key plan_keys[] = {
    SWIM_KEY_R("tolerance_deg", PLAN(tolerance), M_PI / 180, 0.1, 90, 0,
               "deg", "a turn is done within it"),
    SWIM_KEY_I("timeout", PLAN(timeout), 1, 10000, "cycles", "cycles a turn may take"),
};
const swim_key_table swim_plan_keys = SWIM_KEY_TABLE(plan_keys);

static const swim_primitive_def primitive_defs[] = {
    {"forward", SWIM_PLAN_FORWARD, 1, 1, 100000, 1, "N (cycles, 1..100000)"},
    {"turn", SWIM_PLAN_TURN, 0, -3600, 3600, 1, "DEG (an absolute heading, -3600..3600)"},
    {"out_and_back", SWIM_PLAN_OUT_AND_BACK, 1, 1, 100000, 3, "N (cycles, 1..100000)"},
};
const swim_names swim_plan_primitives = SWIM_NAMES(primitive_defs);

swim_status swim_plan_add(swim_plan *p, swim_primitive what, double v)
{
    if ((unsigned)what >= sizeof primitive_defs / sizeof primitive_defs[0])
        return SWIM_ERR_INVALID;
    const swim_primitive_def *d = &primitive_defs[what];
    if (!(v >= d->min && v <= d->max) || (d->whole && v != floor(v)) ||
        p->n + d->steps > SWIM_PLAN_MAX)
        return SWIM_ERR_INVALID;
    swim_step forward = {SWIM_STEP_FORWARD, (int)v, 0, 0};
    swim_step about = {SWIM_STEP_TURN, 0, M_PI, 1};
    swim_step turn = {SWIM_STEP_TURN, 0, v * M_PI / 180, 0};
    if (what == SWIM_PLAN_TURN) {
        p->step[p->n++] = turn;
    } else {
        p->step[p->n++] = forward;
        if (what == SWIM_PLAN_OUT_AND_BACK) {
            p->step[p->n++] = about;
            p->step[p->n++] = forward;
        }
    }
    return SWIM_OK;
}

void swim_plan_start(swim_plan *p, swim_point start, double heading)
{
    p->current = 0;
    p->cycles_in_step = 0;
    p->reference = heading;
    p->line_from = start;
    if (p->n > 0 && p->step[0].kind == SWIM_STEP_TURN)
        p->reference = p->step[0].relative ? heading + p->step[0].heading : p->step[0].heading;
}

/* Moves to the next step: its reference, and the line from here. */
static void advance(swim_plan *p, swim_point at)
{
    p->current++;
    p->cycles_in_step = 0;
    p->line_from = at;
    if (p->current < p->n && p->step[p->current].kind == SWIM_STEP_TURN) {
        const swim_step *s = &p->step[p->current];
        p->reference = swim_wrap_angle(s->relative ? p->reference + s->heading : s->heading);
    }
}

int swim_plan_next(swim_plan *p, swim_point at, double heading, double *reference,
                   swim_point *line_from, double *ux, double *uy)
{
    while (p->current < p->n) {
        const swim_step *s = &p->step[p->current];
        int done = s->kind == SWIM_STEP_FORWARD
                       ? p->cycles_in_step >= s->cycles
                       : p->cycles_in_step >= p->timeout ||
                             (!isnan(heading) && p->cycles_in_step > 0 &&
                              fabs(swim_wrap_angle(p->reference - heading)) < p->tolerance);
        if (!done)
            break;
        advance(p, at);
    }
    if (p->current >= p->n)
        return 1;
    p->cycles_in_step++;
    *reference = p->reference;
    /* turning in place has no line to keep to: it runs through the robot */
    if (p->step[p->current].kind == SWIM_STEP_TURN)
        p->line_from = at;
    *line_from = p->line_from;
    swim_heading_dir(p->reference, ux, uy);
    return 0;
}

int swim_plan_steps_done(const swim_plan *p)
{
    return p->current;
}

int swim_plan_forward_cycles(const swim_plan *p)
{
    int c = 0;
    for (int i = 0; i < p->n; i++)
        if (p->step[i].kind == SWIM_STEP_FORWARD)
            c += p->step[i].cycles;
    return c;
}

/* ---- [plan] ------------------------------------------------------------- */

static void plan_default(void *obj)
{
    swim_plan_init(obj);
}

/* "forward N", "turn DEG" or "out_and_back N": the word from the table of
 * primitives, the number by the one rule for numbers. */
static swim_status step_key(void *obj, const swim_ini_entry *e, char *why, size_t size)
{
    swim_plan *p = obj;
    char word[32], arg[64], extra[2], names[100];
    if (sscanf(e->value, "%31s %63s %1s", word, arg, extra) != 2) {
        swim_names_list(&swim_plan_primitives, names, sizeof names);
        snprintf(why, size, "'%s' is not a primitive (%s) and its argument", e->value, names);
        return SWIM_ERR_INVALID;
    }
    const swim_primitive_def *d = swim_names_parse(&swim_plan_primitives, word, why, size);
    if (!d)
        return SWIM_ERR_INVALID;
    double v = 0;
    long n = 0;
    int ok = d->whole ? swim_parse_int(arg, (long)d->min, (long)d->max, &n)
                      : swim_parse_double(arg, &v) && v >= d->min && v <= d->max;
    if (!ok) {
        snprintf(why, size, "'%s': %s takes %s", e->value, d->name, d->argument);
        return SWIM_ERR_INVALID;
    }
    if (p->n + d->steps > SWIM_PLAN_MAX) {
        snprintf(why, size, "more than %d steps", SWIM_PLAN_MAX);
        return SWIM_ERR_INVALID;
    }
    if (swim_plan_add(p, d->primitive, d->whole ? (double)n : v) != SWIM_OK) {
        snprintf(why, size, "'%s' is not a step the planner takes", e->value);
        return SWIM_ERR_INVALID;
    }
    return SWIM_OK;
}

static const swim_custom_key plan_custom[] = {
    {"step", step_key, "WORD N", "cycles, deg", "",
     "repeatable, instead of waypoints: forward N (cycles), turn DEG, out_and_back N", 1}};

const swim_section_part swim_plan_part = {"plan", &swim_plan_keys, SWIM_CUSTOM_KEYS(plan_custom),
                                          plan_default, NULL};
