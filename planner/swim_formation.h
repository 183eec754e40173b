/* A fleet's settings and its formations, as a scenario gives them:
 *
 *   [fleet]            robot = X Y THETA_DEG (repeatable: one robot each,
 *                      its start pose), separation, stop_on_contact, the
 *                      formation's speed, plant = INDEX KEY VALUE
 *                      (repeatable: one robot's plant differs)
 *   [formation NAME]   slot = DX DY (repeatable): the formation's slots in
 *                      its own frame, x to the right of its heading, y
 *                      along it, around its reference point
 *
 * and the geometry of a formation placed in the tank. Headings follow the
 * model's convention (base/swim_geom.h). */
#ifndef SWIM_FORMATION_H
#define SWIM_FORMATION_H

#include "swim_geom.h"
#include "swim_route.h"
#include "swim_section.h"

#define SWIM_FLEET_MAX 128
#define SWIM_FORMATIONS_MAX 8
#define SWIM_FLEET_PLANT_MAX 64
#define SWIM_FLEET_PORT_MAX 160

typedef struct {
    char name[SWIM_NAME_MAX];
    int n;
    swim_point slot[SWIM_FLEET_MAX];   /* m: right of the heading, along it */
    int line;                           /* of its first slot in the file (0: an override) */
} swim_formation;

/* One key of one robot's plant over [plant] (0-based robot). */
typedef struct {
    int robot;
    char key[48];
    char value[64];
    char where[SWIM_ORIGIN_MAX];        /* its file:line, for an error about its key */
} swim_fleet_plant_key;

typedef struct {
    int n;                              /* robots */
    double x[SWIM_FLEET_MAX], y[SWIM_FLEET_MAX], heading[SWIM_FLEET_MAX]; /* m, rad */
    int line[SWIM_FLEET_MAX];           /* each robot's in the file (0: an override) */
    double separation;                  /* m between centres kept; 0: three [robot] radius */
    int stop_on_contact;
    double speed;                       /* m/s over ground of the reference point; 0: half
                                         * the robot's top speed */
    double pursuit_time;                /* s: a robot closes its gap to its slot over it */
    double settle_time;                 /* s: a change of formation is a transition for
                                         * at most this long */
    double field_memory;                /* s: the current field is fitted to the last of it */
    double field_spacing;               /* m between the field's grid points */
    int n_plant;
    swim_fleet_plant_key plant[SWIM_FLEET_PLANT_MAX];
    /* swim drive: each robot's serial port (0-based robot; "" when not given) */
    char port[SWIM_FLEET_MAX][SWIM_FLEET_PORT_MAX];
    int port_line[SWIM_FLEET_MAX];
    int n_formations;
    swim_formation formation[SWIM_FORMATIONS_MAX];
} swim_fleet_settings;

void swim_fleet_settings_default(swim_fleet_settings *f);
extern const swim_section_part swim_fleet_part;
/* [formation NAME]'s keys for the reference; its entries are read by
 * swim_formation_entry, whose section names the formation. */
extern const swim_section_part swim_formation_part;

/* 1 for a section "formation NAME" (any NAME). */
int swim_formation_section(const char *section);
/* An entry of [formation NAME]: slot = DX DY into the formation called
 * NAME (made at its first slot). SWIM_ERR_INVALID with why. */
swim_status swim_formation_entry(swim_fleet_settings *f, const swim_ini_entry *e, char *why,
                                 size_t size);
const swim_formation *swim_formation_find(const swim_fleet_settings *f, const char *name);

/* Robots at from[i] to slots slot[j] (n of each, one frame): to[i] the
 * slot of robot i, the assignment of least total squared distance
 * (swim_assign.h). Squared, not plain: moved together along straight
 * lines, robots so assigned never come closer than their starts' and
 * slots' least spacing over the square root of 2 (Turpin, Michael and
 * Kumar, CAPT, 2014), which the least total distance does not promise.
 * SWIM_ERR_NOMEM. */
swim_status swim_formation_assign(const swim_point *from, const swim_point *slot, int n,
                                  int *to);

/* The tank position of a slot of a formation whose reference point is at
 * ref, heading `heading` (rad). */
swim_point swim_formation_place(swim_point ref, double heading, swim_point slot);

/* The fleet against its waypoints: every waypoint's formation is one of
 * [formation NAME]'s with a slot for every robot, the first waypoint names
 * one, and no two robots start closer than the separation.
 * SWIM_ERR_INVALID with why, and where it is: the section and key, and
 * the line in the file (0: none, or an override). */
typedef struct {
    char section[SWIM_NAME_MAX + 16];
    const char *key;
    int line;
} swim_fleet_place;
swim_status swim_fleet_check(const swim_fleet_settings *f, const swim_waypoints *w,
                             double separation, swim_fleet_place *at, char *why, size_t size);

#endif
