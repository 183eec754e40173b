/* The controller interface: the dispatch to a kind (with the solve times
 * of the kinds that solve), and a kind's settings checked. The table of
 * kinds is swim_ctrl_kinds.c's. */
#include "swim_controller.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "swim_quantile.h"

swim_status swim_ctrl_settings_validate(const swim_controller_type *type, const void *settings,
                                        const char **section, const char **bad_key, char *why,
                                        size_t size)
{
    for (int i = 0; i < type->n_parts; i++) {
        const swim_settings_part *p = &type->parts[i];
        if (swim_section_validate(p->part, (const char *)settings + p->offset, bad_key, why,
                                  size) != SWIM_OK) {
            *section = p->part->section;
            return SWIM_ERR_INVALID;
        }
    }
    return SWIM_OK;
}

/* ---- the controller ------------------------------------------------------ */

struct swim_controller {
    const swim_controller_type *type;
    void *state;
    double *solve;          /* solve times, us, of a kind that solves */
    int n_solve, cap;
};

swim_status swim_controller_new(const swim_controller_type *type, const swim_ctrl_config *cfg,
                                const void *settings, swim_controller **out, char *why,
                                size_t size)
{
    *out = NULL;
    swim_controller *c = calloc(1, sizeof *c);
    unsigned char *own = NULL;
    if (c && !settings && type->settings_size) { /* the kind's defaults */
        own = malloc(type->settings_size);
        if (own)
            type->settings_default(own);
        settings = own;
    }
    if (!c || (type->settings_size && !settings)) {
        free(c);
        snprintf(why, size, "out of memory");
        return SWIM_ERR_NOMEM;
    }
    c->type = type;
    swim_status st = type->alloc(cfg, settings, &c->state, why, size);
    free(own);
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
    free(c->solve);
    free(c);
}

void swim_controller_reset(swim_controller *c, swim_pose start)
{
    c->type->reset(c->state, start);
    c->n_solve = 0;
}

void swim_controller_observe(swim_controller *c, const swim_ctrl_measurement *m)
{
    c->type->observe(c->state, m);
}

static double now_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e6 + ts.tv_nsec * 1e-3;
}

static swim_status keep_solve(swim_controller *c, double us)
{
    if (c->n_solve == c->cap) {
        int cap = c->cap ? 2 * c->cap : 1024;
        double *grown = realloc(c->solve, sizeof(double) * (size_t)cap);
        if (!grown)
            return SWIM_ERR_NOMEM;
        c->solve = grown;
        c->cap = cap;
    }
    c->solve[c->n_solve++] = us;
    return SWIM_OK;
}

/* The decision of the next cycle (pending NULL) or of the one after the
 * pending gait, timed. */
static swim_status timed_decide(swim_controller *c, const swim_goal *goal, const double *pending,
                                swim_ctrl_decision *out)
{
    double t0 = now_us();
    swim_status st = pending && c->type->decide_after
                         ? c->type->decide_after(c->state, goal, pending[0], pending[1], out)
                         : c->type->decide(c->state, goal, out);
    out->solve_us = now_us() - t0;
    if (st == SWIM_OK && c->type->solves)
        st = keep_solve(c, out->solve_us);
    return st;
}

swim_status swim_controller_decide(swim_controller *c, const swim_goal *goal,
                                   swim_ctrl_decision *out)
{
    return timed_decide(c, goal, NULL, out);
}

swim_status swim_controller_decide_after(swim_controller *c, const swim_goal *goal,
                                         double pending1, double pending2,
                                         swim_ctrl_decision *out)
{
    const double pending[2] = {pending1, pending2};
    return timed_decide(c, goal, pending, out);
}

int swim_controller_estimate(const swim_controller *c, swim_estimate *out)
{
    return c->type->estimate ? c->type->estimate(c->state, out) : 0;
}

int swim_controller_share_water(swim_controller *c, double current_x, double current_y,
                                double sigma)
{
    return c->type->share_water ? c->type->share_water(c->state, current_x, current_y, sigma)
                                : 0;
}

void swim_controller_report(const swim_controller *c, swim_report *r)
{
    if (c->type->solves && c->n_solve) {
        int n = c->n_solve;
        double *t = malloc(sizeof(double) * (size_t)n);
        if (t) {
            memcpy(t, c->solve, sizeof(double) * (size_t)n);
            swim_sort_doubles(t, n);
            swim_report_number(r, "solve_us_median", swim_quantile_sorted(t, n, 0.5));
            swim_report_number(r, "solve_us_max", t[n - 1]);
            free(t);
        }
    }
    if (c->type->report)
        c->type->report(c->state, r);
}

void *swim_controller_state(const swim_controller *c, const swim_controller_type *type)
{
    return c->type == type ? c->state : NULL;
}
