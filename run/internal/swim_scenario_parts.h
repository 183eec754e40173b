/* What the scenario's files share: the parts it is assembled from, each
 * bound to its field of swim_scenario, the sections in order, and the
 * checks across parts. */
#ifndef SWIM_SCENARIO_PARTS_H
#define SWIM_SCENARIO_PARTS_H

#include "swim_scenario.h"

typedef struct {
    const swim_section_part *part;
    size_t offset;          /* of its struct in swim_scenario */
    int as_robot;           /* [plant]: its defaults are [robot]'s */
} swim_bound_part;

extern const swim_bound_part swim_scenario_parts[];
extern const size_t swim_scenario_n_parts;

/* The part's struct in sc. */
static inline void *swim_scenario_part_obj(swim_scenario *sc, const swim_bound_part *b)
{
    return (char *)sc + b->offset;
}

/* The sections in the reference's order; kinds: the controller kinds have
 * keys there too. */
typedef struct {
    const char *name;
    int kinds;
} swim_scenario_section;

extern const swim_scenario_section swim_scenario_sections[];
extern const size_t swim_scenario_n_sections;

/* Every part's defaults, for the scenario read from file. */
void swim_scenario_defaults(swim_scenario *sc, const char *file);

/* Once every entry is in: the checks across parts, and each part's own,
 * each failure named at the key that gave it (or the one given last). */
swim_status swim_scenario_check(swim_scenario *sc, const swim_ini *ini, swim_error *err);

#endif
