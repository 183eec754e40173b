/* What the virtual tank's tracker does ([tracker], beside the keys the
 * drive reads): how often it sends a pose, its noise, how late the poses
 * arrive, how many are dropped, and when it falls silent. */
#ifndef SWIM_TANK_SETTINGS_H
#define SWIM_TANK_SETTINGS_H

#include "swim_keys.h"
#include "swim_section.h"

typedef struct {
    double rate_hz;             /* poses a second: 30 */
    double noise;               /* m: Gaussian noise on x and y */
    double noise_deg;           /* rad: on theta (the key is in deg) */
    double latency;             /* s from capture to the datagram */
    double drop;                /* share of the poses never sent */
    double lost_at;             /* s: the tracker sends nothing from then on (< 0: never) */
    int send_theta;             /* 1: t,x,y,theta; 0: t,x,y */
    int send_phi;               /* 1: and phi (the inner body to the outer, as markers on both
                                 * bodies see it): t,x,y,theta,phi */
    double noise_phi_deg;       /* rad: Gaussian noise on phi */
} swim_tank_tracker;

void swim_tank_tracker_default(swim_tank_tracker *s);
/* [tracker] rate_hz, noise, noise_deg, latency, drop, lost_at, send_theta,
 * phi, noise_phi_deg */
extern const swim_key_table swim_tank_tracker_keys;
swim_status swim_tank_tracker_validate(const swim_tank_tracker *s, const char **bad_key,
                                       char *why, size_t why_size);
/* The scenario's part of [tracker]: the virtual tank's keys. */
extern const swim_section_part swim_tank_tracker_part;

#endif
