/* The fleet's current field by weighted least squares (swim_water_field.h). */
#include "swim_water_field.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

void swim_water_field_init(swim_water_field *f, double x0, double y0, double memory,
                           double gradient_sigma)
{
    memset(f, 0, sizeof *f);
    f->x0 = x0;
    f->y0 = y0;
    f->memory = memory;
    f->gradient_sigma = gradient_sigma;
}

void swim_water_field_free(swim_water_field *f)
{
    free(f->s);
    f->s = NULL;
    f->n = f->cap = 0;
}

swim_status swim_water_field_add(swim_water_field *f, const swim_field_sample *s)
{
    if (!(isfinite(s->t) && isfinite(s->x) && isfinite(s->y) && isfinite(s->cx) &&
          isfinite(s->cy) && isfinite(s->sigma) && s->sigma > 0))
        return SWIM_ERR_INVALID;
    if (f->n == f->cap) {
        long cap = f->cap ? 2 * f->cap : 256;
        swim_field_sample *grown = realloc(f->s, sizeof *grown * (size_t)cap);
        if (!grown)
            return SWIM_ERR_NOMEM;
        f->s = grown;
        f->cap = cap;
    }
    f->s[f->n++] = *s;
    return SWIM_OK;
}

/* The design row of axis a (0: x, 1: y) at a point d from p0. */
static void row_of(int a, double dx, double dy, double *r)
{
    memset(r, 0, sizeof(double) * SWIM_FIELD_PARAMS);
    r[a] = 1;
    r[2 + 2 * a] = dx;
    r[3 + 2 * a] = dy;
}

swim_status swim_water_field_fit(swim_water_field *f, double t)
{
    long first = 0;
    while (first < f->n && f->s[first].t <= t - f->memory)
        first++;
    /* what has aged out goes: the buffer holds the memory only */
    if (first > 0) {
        memmove(f->s, f->s + first, sizeof *f->s * (size_t)(f->n - first));
        f->n -= first;
    }
    if (f->n == 0)
        return SWIM_OK;
    size_t rows = 2 * (size_t)f->n + 4, p = SWIM_FIELD_PARAMS;
    gsl_matrix *X = gsl_matrix_alloc(rows, p), *cov = gsl_matrix_alloc(p, p);
    gsl_vector *y = gsl_vector_alloc(rows), *w = gsl_vector_alloc(rows), *c = gsl_vector_alloc(p);
    gsl_multifit_linear_workspace *work = gsl_multifit_linear_alloc(rows, p);
    swim_status st = SWIM_ERR_NOMEM;
    if (X && cov && y && w && c && work) {
        double r[SWIM_FIELD_PARAMS];
        size_t k = 0;
        for (long i = 0; i < f->n; i++) {
            const swim_field_sample *s = &f->s[i];
            for (int a = 0; a < 2; a++, k++) {
                row_of(a, s->x - f->x0, s->y - f->y0, r);
                for (size_t j = 0; j < p; j++)
                    gsl_matrix_set(X, k, j, r[j]);
                gsl_vector_set(y, k, a ? s->cy : s->cx);
                gsl_vector_set(w, k, 1 / (s->sigma * s->sigma));
            }
        }
        /* the gradient's prior: zero, within gradient_sigma */
        for (size_t g = 0; g < 4; g++, k++) {
            for (size_t j = 0; j < p; j++)
                gsl_matrix_set(X, k, j, j == 2 + g);
            gsl_vector_set(y, k, 0);
            gsl_vector_set(w, k, 1 / (f->gradient_sigma * f->gradient_sigma));
        }
        double chisq;
        gsl_error_handler_t *old = gsl_set_error_handler_off();
        int gs = gsl_multifit_wlinear(X, w, y, c, cov, &chisq, work);
        gsl_set_error_handler(old);
        st = gs == GSL_SUCCESS ? SWIM_OK : SWIM_ERR_NONFINITE;
        if (st == SWIM_OK) {
            for (size_t j = 0; j < p; j++) {
                f->theta[j] = gsl_vector_get(c, j);
                for (size_t q = 0; q < p; q++)
                    f->cov[j * p + q] = gsl_matrix_get(cov, j, q);
            }
            f->fitted = 1;
            f->used = f->n;
        }
    }
    gsl_matrix_free(X);
    gsl_matrix_free(cov);
    gsl_vector_free(y);
    gsl_vector_free(w);
    gsl_vector_free(c);
    if (work)
        gsl_multifit_linear_free(work);
    return st;
}

void swim_water_field_forget_before(swim_water_field *f, double t)
{
    long k = 0;
    for (long i = 0; i < f->n; i++)
        if (f->s[i].t >= t)
            f->s[k++] = f->s[i];
    f->n = k;
    f->fitted = 0;
    f->used = 0;
}

void swim_water_field_at(const swim_water_field *f, double x, double y, double *cx, double *cy,
                         double *sigma)
{
    if (!f->fitted) {
        *cx = *cy = 0;
        *sigma = INFINITY;
        return;
    }
    double dx = x - f->x0, dy = y - f->y0, var = 0, out[2];
    for (int a = 0; a < 2; a++) {
        double r[SWIM_FIELD_PARAMS];
        row_of(a, dx, dy, r);
        out[a] = 0;
        for (int j = 0; j < SWIM_FIELD_PARAMS; j++) {
            out[a] += r[j] * f->theta[j];
            for (int q = 0; q < SWIM_FIELD_PARAMS; q++)
                var += r[j] * f->cov[j * SWIM_FIELD_PARAMS + q] * r[q];
        }
    }
    *cx = out[0];
    *cy = out[1];
    *sigma = sqrt(0.5 * var);
}
