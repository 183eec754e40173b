/* Motion primitives: forward, turn in place, out-and-back, step by step. */
#include "swim_plan.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void swim_plan_init(swim_plan *p)
{
    memset(p, 0, sizeof *p);
    p->tolerance = 5 * M_PI / 180;
    p->timeout = 20;
}

#define PLAN(f) offsetof(swim_plan, f)
static const swim_key plan_keys[] = {
    SWIM_KEY_R("tolerance_deg", PLAN(tolerance), M_PI / 180, 0.1, 90, 0,
               "a turn is done within it, deg"),
    SWIM_KEY_I("timeout", PLAN(timeout), 1, 10000, "cycles a turn may take"),
};
const swim_key_table swim_plan_keys = SWIM_KEY_TABLE(plan_keys);

static int push(swim_plan *p, swim_step s)
{
    if (p->n >= SWIM_PLAN_MAX)
        return -2;
    p->step[p->n++] = s;
    return 0;
}

int swim_plan_add(swim_plan *p, const char *text)
{
    char word[32], arg[64], extra[2];
    if (sscanf(text, "%31s %63s %1s", word, arg, extra) != 2)
        return -1;
    char *end;
    double v = strtod(arg, &end);
    if (*end != '\0' || !isfinite(v))
        return -1;
    swim_step s = {0};
    if (strcmp(word, "forward") == 0 || strcmp(word, "out_and_back") == 0) {
        if (v != floor(v) || v < 1 || v > 100000)
            return -1;
        s.kind = SWIM_STEP_FORWARD;
        s.cycles = (int)v;
        if (strcmp(word, "forward") == 0)
            return push(p, s);
        swim_step turn = {SWIM_STEP_TURN, 0, M_PI, 1};
        int rc = push(p, s);
        if (rc == 0)
            rc = push(p, turn);
        if (rc == 0)
            rc = push(p, s);
        return rc;
    }
    if (strcmp(word, "turn") == 0) {
        if (fabs(v) > 3600)
            return -1;
        s.kind = SWIM_STEP_TURN;
        s.heading = v * M_PI / 180;
        return push(p, s);
    }
    return -1;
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
