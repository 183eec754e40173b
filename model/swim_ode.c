/* The integrator's interface: set-up and the dispatch to the method's table. */
#include "swim_ode.h"

#include <string.h>

#include "swim_keys.h"

#include "swim_ode_method.h"

const swim_ode_type *const swim_ode_rk8pd = &swim_ode_type_rk8pd;
const swim_ode_type *const swim_ode_dopri5 = &swim_ode_type_dopri5;
const swim_ode_type *const swim_ode_types[] = {&swim_ode_type_rk8pd, &swim_ode_type_dopri5, NULL};
const swim_names swim_ode_names = SWIM_NAMES_OF_POINTERS(swim_ode_types);

const swim_ode_type *swim_ode_type_find(const char *name)
{
    return swim_names_find(&swim_ode_names, name);
}

const char *swim_ode_type_name(const swim_ode_type *t)
{
    return t ? t->name : NULL;
}

int swim_ode_type_order(const swim_ode_type *t)
{
    return t->order;
}

swim_status swim_ode_init(swim_ode *ode, const swim_ode_type *type, int n, swim_ode_rhs rhs,
                          void *ctx, double rtol, double atol)
{
    memset(ode, 0, sizeof *ode);
    ode->type = type;
    ode->n = n;
    ode->rhs = rhs;
    ode->ctx = ctx;
    ode->rtol = rtol;
    ode->atol = atol;
    ode->err_old = 1e-4;
    if (n < 1 || n > SWIM_ODE_MAX_DIM || !type) {
        ode->type = NULL;
        return SWIM_ERR_INVALID;
    }
    return type->alloc(ode);
}

void swim_ode_free(swim_ode *ode)
{
    if (ode->type && ode->state)
        ode->type->free(ode);
    ode->state = NULL;
}

void swim_ode_reset(swim_ode *ode)
{
    ode->t = ode->h = 0;
    ode->f_valid = 0;
    ode->err_old = 1e-4;
    ode->t_prev = ode->h_prev = ode->t_from = ode->t_reach = 0;
    memset(&ode->counts, 0, sizeof ode->counts);
}

swim_status swim_ode_step(swim_ode *ode, double t_stop)
{
    return ode->type->step(ode, t_stop);
}

double swim_ode_dense1(const swim_ode *ode, int i, double t)
{
    return ode->type->dense1(ode, i, t);
}

swim_status swim_ode_dense(swim_ode *ode, double t, double *out)
{
    return ode->type->dense(ode, t, out);
}

swim_status swim_ode_truncate(swim_ode *ode, double t_end)
{
    if (!(t_end > ode->t_from && t_end <= ode->t_reach))
        return SWIM_ERR_INVALID;
    return ode->type->truncate(ode, t_end);
}

void swim_ode_last_step(const swim_ode *ode, double *start, double *size)
{
    *start = ode->t_prev;
    *size = ode->h_prev;
}

void swim_ode_cut_range(const swim_ode *ode, double *from, double *reach)
{
    *from = ode->t_from;
    *reach = ode->t_reach;
}

swim_status swim_ode_nudge(swim_ode *ode, double t_new)
{
    const int n = ode->n;
    double dt = t_new - ode->t, f[SWIM_ODE_MAX_DIM], ym[SWIM_ODE_MAX_DIM];
    swim_status st = swim_ode_eval(ode, ode->t, ode->y, f);
    if (st != SWIM_OK)
        return st;
    for (int i = 0; i < n; i++)
        ym[i] = ode->y[i] + 0.5 * dt * f[i];
    if ((st = swim_ode_eval(ode, ode->t + 0.5 * dt, ym, f)) != SWIM_OK)
        return st;
    for (int i = 0; i < n; i++)
        ode->y[i] += dt * f[i];
    ode->t = t_new;
    ode->f_valid = 0;
    return SWIM_OK;
}
