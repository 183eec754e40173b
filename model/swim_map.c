/* The map's storage: the grid, allocation and the interpolants over it. */
#include "swim_map.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char *const swim_map_field_names[SWIM_MAP_NFIELDS] = {
    "period", "dtheta", "dforward", "dlateral", "speed", "offset", "rocking",
};

static double field_of(const swim_steady_cycle *c, swim_map_field f)
{
    switch (f) {
    case SWIM_MAP_PERIOD: return c->period;
    case SWIM_MAP_DTHETA: return c->dtheta;
    case SWIM_MAP_DFORWARD: return c->dforward;
    case SWIM_MAP_DLATERAL: return c->dlateral;
    case SWIM_MAP_SPEED: return c->speed;
    case SWIM_MAP_OFFSET: return c->offset;
    case SWIM_MAP_ROCKING: return c->rocking;
    case SWIM_MAP_NFIELDS: break;
    }
    return NAN;
}

const char *const swim_transient_names[SWIM_TR_NFIELDS] = {
    "dtheta", "offset", "hend", "dforward", "dlateral",
};

void swim_map_grid_default(swim_map_grid *g)
{
    g->omega_min = 1.0;
    g->omega_max = 0.0;
    g->points = 41;
    g->h0_points = 9;
}

void swim_map_grid_for_servo(swim_map_grid *g, const swim_servo *servo)
{
    if (g->omega_max == 0.0)
        g->omega_max = servo->max_rate / servo->amplitude;
}

#define GRID(f) offsetof(swim_map_grid, f)
static const swim_key grid_keys[] = {
    SWIM_KEY_R("omega_min", GRID(omega_min), 1.0, 0.05, 1000, 0, "rad/s", "lower end of both gait axes"),
    SWIM_KEY_R("omega_max", GRID(omega_max), 1.0, 0.05, 1000, 0, "rad/s", "upper end of both gait axes (auto: the servo's max_rate / amplitude)"),
    SWIM_KEY_I("points", GRID(points), 4, 201, "count", "nodes per axis"),
    SWIM_KEY_I("h0_points", GRID(h0_points), 4, SWIM_MAP_MAX_H0, "count", "nodes of the transient table"),
};
const swim_key_table swim_map_grid_keys = SWIM_KEY_TABLE(grid_keys);

swim_status swim_map_grid_validate(const swim_map_grid *g, const char **bad_key, char *why,
                                   size_t size)
{
    swim_status st = swim_keys_validate(&swim_map_grid_keys, g, bad_key, why, size);
    if (st == SWIM_OK && !(g->omega_max > g->omega_min)) {
        *bad_key = "omega_max";
        snprintf(why, size, "omega_min %g must be below omega_max %g", g->omega_min,
                 g->omega_max);
        st = SWIM_ERR_INVALID;
    }
    return st;
}

SWIM_SECTION_DEFAULTS(grid, swim_map_grid_default)

/* (checked against the servo by the reader: swim_map_grid_for_servo) */
const swim_section_part swim_map_grid_part = {"map", &swim_map_grid_keys, NULL, 0,
                                              grid_defaults, NULL};

double swim_map_h0_node(const swim_map *m, int k)
{
    int p = m->grid.h0_points;
    if (k == p - 1)
        return m->h0_max;
    return m->h0_min + (m->h0_max - m->h0_min) * k / (p - 1);
}

double swim_map_node(const swim_map_grid *g, int k)
{
    if (k == g->points - 1)
        return g->omega_max;
    return g->omega_min + (g->omega_max - g->omega_min) * k / (g->points - 1);
}

swim_status swim_map_alloc(swim_map *map, const swim_map_grid *grid)
{
    memset(map, 0, sizeof *map);
    int n = grid->points, m = grid->h0_points;
    if (n < 4 || n > 1000 || m < 4 || m > SWIM_MAP_MAX_H0)
        return SWIM_ERR_INVALID;
    map->n = n;
    map->grid = *grid;
    map->point = calloc((size_t)n * n, sizeof *map->point);
    map->transient = calloc((size_t)n * n * m * SWIM_TR_NFIELDS, sizeof(double));
    if (!map->point || !map->transient) {
        swim_map_free(map);
        return SWIM_ERR_NOMEM;
    }
    return SWIM_OK;
}

static void free_interpolants(swim_map *map, int fields, int tr_fields)
{
    for (int f = 0; f < fields; f++)
        swim_spline2d_free(&map->field[f]);
    for (int f = 0; f < tr_fields; f++)
        for (int k = 0; k < map->grid.h0_points; k++)
            swim_spline2d_free(&map->tr[f][k]);
}

void swim_map_free(swim_map *map)
{
    if (map->interpolant_ready)
        free_interpolants(map, SWIM_MAP_NFIELDS, SWIM_TR_NFIELDS);
    free(map->point);
    free(map->transient);
    memset(map, 0, sizeof *map);
}

swim_status swim_map_prepare(swim_map *map)
{
    int n = map->n, m = map->grid.h0_points;
    double *v = malloc(sizeof(double) * n * n);
    if (!v)
        return SWIM_ERR_NOMEM;
    /* spline2d_free of an unset spline is harmless: start from zero */
    memset(map->field, 0, sizeof map->field);
    memset(map->tr, 0, sizeof map->tr);
    swim_status st = SWIM_OK;
    double lo = map->grid.omega_min, hi = map->grid.omega_max;
    for (int f = 0; f < SWIM_MAP_NFIELDS && st == SWIM_OK; f++) {
        for (int k = 0; k < n * n; k++)
            v[k] = field_of(&map->point[k], (swim_map_field)f);
        st = swim_spline2d_init(&map->field[f], n, n, lo, hi, lo, hi, v);
    }
    for (int f = 0; f < SWIM_TR_NFIELDS && st == SWIM_OK; f++)
        for (int k = 0; k < m && st == SWIM_OK; k++) {
            for (int i = 0; i < n; i++)
                for (int j = 0; j < n; j++)
                    v[i * n + j] = swim_map_transient_at(map, i, j, k)[f];
            st = swim_spline2d_init(&map->tr[f][k], n, n, lo, hi, lo, hi, v);
        }
    free(v);
    if (st != SWIM_OK) {
        free_interpolants(map, SWIM_MAP_NFIELDS, SWIM_TR_NFIELDS);
        return st;
    }
    map->interpolant_ready = 1;
    return SWIM_OK;
}

int swim_map_converged_count(const swim_map *map)
{
    int c = 0;
    for (int k = 0; k < map->n * map->n; k++)
        c += map->point[k].converged;
    return c;
}

