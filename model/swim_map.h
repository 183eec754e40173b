/* The cycle-averaged map: for every gait (omega1, omega2) on a grid, what
 * one steady cycle does (swim_steady_cycle), identified from the full
 * model, and a bicubic interpolant with gradients over it.
 *
 * Transients. The rotation is a subsystem of its own: dh/dt depends on h
 * and phi(t) only, so what a cycle does to the heading depends on the gait
 * and on h0, h at the cycle start. After a change of gait h0 is still the
 * previous gait's (the first cycle of a new gait is not steady), and that
 * is most of the one-cycle prediction error of a steady map. So the map
 * also tabulates, on a grid of h0 values, one cycle from (h0, the gait's
 * steady body velocity and flap): its heading change, offset, h at its end
 * and displacement. A predictor carries h0 from cycle to cycle
 * (swim_map_step): h0 relaxes to the new gait's steady value within about
 * one cycle (by a factor of about 0.01), so the estimate needs no
 * measurement. With lagged flaps the flap state at the cycle start is
 * taken as the gait's steady one.
 *
 * Identification runs by continuation: the first column (omega2 = min) in
 * order, each point started from an extrapolation of its converged
 * neighbours with the solver's Jacobian carried along; then every row in
 * parallel (OpenMP; the pragmas are ignored in a build without it), along
 * omega2 in the same way. */
#ifndef SWIM_MAP_H
#define SWIM_MAP_H

#include "swim_spline2d.h"
#include "swim_steady.h"

typedef struct {
    double omega_min, omega_max;    /* rad/s, both axes */
    int points;                     /* per axis */
    int h0_points;                  /* of the transient table, 4..33 */
} swim_map_grid;

/* omega 1 .. the servo's limit, 41 x 41 points, 9 h0 nodes. omega_max = 0
 * stands for the servo's limit until swim_map_grid_for_servo sets it. */
void swim_map_grid_default(swim_map_grid *g);
void swim_map_grid_for_servo(swim_map_grid *g, const swim_servo *servo);
/* The grid's keys of [map]: omega_min, omega_max, points, h0_points. */
extern const swim_key_table swim_map_grid_keys;
swim_status swim_map_grid_validate(const swim_map_grid *g, const char **bad_key, char *why,
                                   size_t why_size);
/* The scenario's part of [map]: the grid (validated once the servo is known). */
extern const swim_section_part swim_map_grid_part;

/* The interpolated quantities, in swim_steady_cycle's units. */
typedef enum {
    SWIM_MAP_PERIOD = 0,
    SWIM_MAP_DTHETA,
    SWIM_MAP_DFORWARD,
    SWIM_MAP_DLATERAL,
    SWIM_MAP_SPEED,
    SWIM_MAP_OFFSET,
    SWIM_MAP_ROCKING,
    SWIM_MAP_NFIELDS
} swim_map_field;

extern const char *const swim_map_field_names[SWIM_MAP_NFIELDS];

/* One cycle from a given h0, per gait and h0 node. */
typedef enum {
    SWIM_TR_DTHETA = 0,     /* theta at the end minus theta at the start */
    SWIM_TR_OFFSET,         /* cycle-mean heading minus theta at the start */
    SWIM_TR_HEND,           /* h at the end: the next cycle's h0 */
    SWIM_TR_DFORWARD,       /* displacement, frame of the cycle-mean heading */
    SWIM_TR_DLATERAL,
    SWIM_TR_NFIELDS
} swim_transient_field;

extern const char *const swim_transient_names[SWIM_TR_NFIELDS];

#define SWIM_MAP_MAX_H0 33

typedef struct {
    swim_robot robot;
    double amplitude, max_rate;
    swim_map_grid grid;
    swim_steady_settings steady;
    int n;                          /* points per axis */
    swim_steady_cycle *point;       /* n * n, index i * n + j: omega1_i, omega2_j */
    swim_spline2d field[SWIM_MAP_NFIELDS];
    /* transient table: h0 nodes h0_min .. h0_max, values at
     * ((i * n + j) * h0_points + k) * SWIM_TR_NFIELDS + f */
    double h0_min, h0_max;
    double *transient;
    swim_spline2d tr[SWIM_TR_NFIELDS][SWIM_MAP_MAX_H0];
    int interpolant_ready;
} swim_map;

/* Progress: called (from several threads, serialised) after each point of
 * a stage ("steady", "transients") with the count done so far. */
typedef void (*swim_map_progress)(void *user, const char *stage, int done,
                                  int total);

double swim_map_node(const swim_map_grid *g, int k);
double swim_map_h0_node(const swim_map *m, int k);
static inline double *swim_map_transient_at(const swim_map *m, int i, int j, int k)
{
    return m->transient +
           ((long)(i * m->n + j) * m->grid.h0_points + k) * SWIM_TR_NFIELDS;
}

/* Allocates and identifies the map. Non-converged points are kept and
 * flagged; the caller decides whether they are acceptable. */
swim_status swim_map_build(swim_map *map, const swim_robot *robot,
                           double amplitude, double max_rate,
                           const swim_map_grid *grid,
                           const swim_steady_settings *steady,
                           swim_map_progress progress, void *user);

/* The two stages of swim_map_build: the steady states (allocates the map;
 * frees it on failure) and the transient table; then swim_map_prepare. */
swim_status swim_map_identify_steady(swim_map *map, const swim_robot *robot,
                                     double amplitude, double max_rate,
                                     const swim_map_grid *grid,
                                     const swim_steady_settings *steady,
                                     swim_map_progress progress, void *user);
swim_status swim_map_identify_transients(swim_map *map, swim_map_progress progress,
                                         void *user);

/* For a map filled by other means (a file): allocates the points and the
 * transient table (grid->points, grid->h0_points). */
swim_status swim_map_alloc(swim_map *map, const swim_map_grid *grid);
/* Builds the interpolants from the points. */
swim_status swim_map_prepare(swim_map *map);
void swim_map_free(swim_map *map);

int swim_map_converged_count(const swim_map *map);

/* The interpolated field at (omega1, omega2), clamped to the grid, with
 * its gradient (either pointer may be NULL). */
double swim_map_eval(const swim_map *map, swim_map_field f, double omega1,
                     double omega2, double *d_omega1, double *d_omega2);
/* The speed of the straight gait (omega, omega), m/s: its steady
 * cycle's forward displacement over its period. */
double swim_map_straight_speed(const swim_map *map, double omega);

/* Is the gait inside the grid and within the servo rate limit? */
int swim_map_admissible(const swim_map *map, double omega1, double omega2);

/* The gait that turns by dtheta per cycle with the highest forward speed
 * (dforward / period) within the grid and the servo limit. When dtheta is
 * out of reach, the nearest reachable turn; *achieved says what it is. */
swim_status swim_map_gait_for_turn(const swim_map *map, double dtheta,
                                   double *omega1, double *omega2,
                                   double *achieved);

/* A transient field at (omega1, omega2, h0), clamped to the table, with
 * its gradient (any pointer may be NULL). Cubic Hermite (Catmull-Rom)
 * along h0, bicubic along the gait: C1 in all three. */
double swim_map_transient(const swim_map *map, swim_transient_field f,
                          double omega1, double omega2, double h0,
                          double *d_omega1, double *d_omega2, double *d_h0);

/* Every transient field at once (one grid lookup): values v and the
 * gradients d1, d2 (gait) and dh (h0); gradient arrays may be NULL. */
void swim_map_transient_all(const swim_map *map, double omega1, double omega2,
                            double h0, double v[SWIM_TR_NFIELDS],
                            double d1[SWIM_TR_NFIELDS], double d2[SWIM_TR_NFIELDS],
                            double dh[SWIM_TR_NFIELDS]);

/* What the predictor knows at a cycle start. */
typedef struct {
    double theta_start;     /* theta at the cycle start */
    double h0;              /* h at the cycle start */
    double x, y;            /* position */
} swim_map_start;

/* At rest, before the first cycle. */
void swim_map_start_rest(double x, double y, double heading, swim_map_start *s);

/* Swims one cycle of (omega1, omega2) on the map: its cycle-mean heading
 * and the start of the next cycle. */
void swim_map_step(const swim_map *map, const swim_map_start *now,
                   double omega1, double omega2, double *heading_mean,
                   swim_map_start *next);

/* After a cycle of (omega1, omega2) that began with h0, the start of the
 * next cycle from what was measured: its cycle-mean heading and the
 * position at its end. */
void swim_map_correct(const swim_map *map, double h0, double omega1,
                      double omega2, double heading_mean, double x, double y,
                      swim_map_start *next);

#endif
