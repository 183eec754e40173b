/* Robustness campaigns: randomised variants of a scenario, each swum by
 * every controller kind. A variant depends only on the campaign's seed and
 * its own index, so shards of a campaign run anywhere and merge. */
#ifndef SWIM_CAMPAIGN_H
#define SWIM_CAMPAIGN_H

#include <stdio.h>

#include "swim_controller.h"
#include "swim_loop.h"
#include "swim_route.h"
#include "swim_scenario.h"

#define SWIM_CAMPAIGN_KINDS 4   /* mpc, pid, table, open */
#define SWIM_VARIANT_MAX_WP 6

typedef struct {
    int index;
    unsigned long seed;
    swim_point wp[SWIM_VARIANT_MAX_WP];
    int n_wp;
    double current_x, current_y;        /* m/s */
    double lift_scale, drag_scale, inertia_scale;
    double flap_open_time;              /* s */
    double heading_noise;               /* rad */
    swim_water water;                   /* how the current changes */
} swim_variant;

/* The share of the top speed a variant's current keeps within (with its
 * gradient, everywhere within SWIM_VARIANT_MARGIN m of its course's hull). */
#define SWIM_VARIANT_CURRENT_SHARE 0.3
#define SWIM_VARIANT_MARGIN 0.25

/* Draws variant `index`: 4 to 6 waypoints (legs 0.4 to 1.2 m, turns up to
 * 150 deg), a current up to 30 % of top_speed in any direction, lift, drag
 * and inertia of the plant scaled by 0.75 to 1.25, flaps opening in up to
 * 0.2 s, heading noise up to 3 deg; and, from a stream of its own (so the
 * rest is what it always was), water that changes: steady in a quarter of
 * the variants, else a step at 10 to 60 s to another current up to 30 %
 * of top_speed, a gradient (a shear or a vortex of up to 0.02 1/s, scaled
 * down where the current it adds would pass 30 % of top_speed on the
 * course), a gust
 * (up to 10 % of top_speed, 3 to 15 s), or a step and a gust. */
void swim_variant_draw(unsigned long campaign_seed, int index, swim_point start,
                       double top_speed, swim_variant *v);

typedef struct {
    int variant;
    int kind;                   /* index in swim_campaign_kinds */
    unsigned long seed;
    int completed;
    swim_stop_reason stop;
    int waypoints_reached, waypoints_total;
    double heading_error_rms_deg, crosstrack_rms_m, time_s, nominal_time_s, lower_bound_time_s;
    double current_error_mps;   /* the estimator's current error, median over the run's
                                 * cycles (NAN: the kind does not estimate) */
} swim_campaign_row;

/* The kinds a campaign swims, in the order of its rows: a name table of
 * controller types. */
extern const swim_names swim_campaign_kinds;
const swim_controller_type *swim_campaign_kind(int k);
#define SWIM_CAMPAIGN_COLUMNS "variant,kind,seed,completed,stop_reason,waypoints_reached," \
                              "waypoints_total,heading_error_rms_deg,crosstrack_rms_m,time_s," \
                              "nominal_time_s,lower_bound_time_s,current_error_mps"

void swim_campaign_write_row(FILE *f, const swim_campaign_row *r);
/* Parses a data line and checks it is a row a campaign writes (known kind
 * and stop reason, completed exactly when the stop reason says so, 0 <=
 * reached <= total <= SWIM_VARIANT_MAX_WP, figures finite and >= 0, the
 * current error empty or so); 0 if not, with why saying what is wrong. */
int swim_campaign_parse_row(const char *line, swim_campaign_row *r, char *why, size_t why_size);

/* Variant v as a scenario swim run swims as the campaign did: the
 * campaign's scenario text less the lines the variant replaces, the
 * campaign's overrides, then the variant's waypoints, plant, water,
 * sensor and time limit (nominal: its course at the top speed). */
void swim_variant_write_scenario(FILE *f, const char *scenario_text, const char *const *overrides,
                                 int n_overrides, const swim_scenario *sc, const swim_variant *v,
                                 double nominal, const char *origin);

/* The distributions of cross-track and time per kind, as SVG on f
 * (SWIM_ERR_NOMEM). */
swim_status swim_campaign_plot(FILE *f, const swim_campaign_row *rows, int n, const char *title);

/* Success rate and percentiles per kind, as a Markdown table on f. */
void swim_campaign_summary(FILE *f, const swim_campaign_row *rows, int n);

/* What every variant of a campaign swims with: the scenario, its map and
 * inverse, and the table kind = table runs. */
typedef struct {
    const swim_scenario *sc;
    const swim_map *map;
    const swim_turn_table *turns;
    const swim_table_values *table;
} swim_campaign_parts;

/* Swims the variant with every kind (on the full model, with the
 * variant's plant, current and sensor, no samples and no time budget for
 * the MPC): rows[k] for kind k. SWIM_ERR_NOMEM, or a kind refusing to
 * start; a plant that fails is a failed row, not a failed campaign. */
swim_status swim_campaign_swim(const swim_campaign_parts *p, const swim_variant *v,
                               swim_campaign_row rows[SWIM_CAMPAIGN_KINDS]);

/* The count variants first, first + step, ... of the campaign of seed,
 * each with every kind (swim_campaign_swim), in parallel on all cores:
 * rows[j * SWIM_CAMPAIGN_KINDS + k]. progress (may be NULL) hears each
 * one done, one at a time. The number that could not be swum. */
long swim_campaign_swim_shard(const swim_campaign_parts *p, unsigned long seed, long first,
                              long step, long count, swim_campaign_row *rows,
                              void (*progress)(void *user, long done, long count), void *user);

/* The table every variant's kind = table runs: the scenario's MPC
 * tabulated on the map (33 errors by 9 asymmetries) and quantised to q15
 * as swim export writes it. */
swim_status swim_campaign_table(const swim_scenario *sc, const swim_map *map,
                                const swim_turn_table *turns, swim_table_values *values);

#endif
