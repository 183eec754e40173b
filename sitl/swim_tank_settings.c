/* The virtual tank's tracker: defaults, keys, checks. */
#include "swim_tank_settings.h"

#include <math.h>
#include <stdio.h>

void swim_tank_tracker_default(swim_tank_tracker *s)
{
    s->rate_hz = 30;
    s->noise = 0;
    s->noise_deg = 0;
    s->latency = 0;
    s->drop = 0;
    s->lost_at = -1;
    s->send_theta = 1;
}

#define P(f) offsetof(swim_tank_tracker, f)
static const swim_key keys[] = {
    SWIM_KEY_R("rate_hz", P(rate_hz), 1.0, 1, 1000, 0, "Hz", "the virtual tank's poses a second"),
    SWIM_KEY_R("noise", P(noise), 1.0, 0, 1, 0, "m", "Gaussian noise on its x and y"),
    SWIM_KEY_R("noise_deg", P(noise_deg), M_PI / 180, 0, 90, 0, "deg", "on its theta"),
    SWIM_KEY_R("latency", P(latency), 1.0, 0, 10, 0, "s", "s from a pose's capture to its datagram"),
    SWIM_KEY_R("drop", P(drop), 1.0, 0, 0.99, 0, "share", "share of its poses never sent"),
    SWIM_KEY_R("lost_at", P(lost_at), 1.0, 0, 1e6, 0, "s", "it sends nothing from then on"),
    SWIM_KEY_B("send_theta", P(send_theta), "its lines carry theta (t,x,y,theta)"),
    SWIM_KEY_B("phi", P(send_phi), "and phi, the inner body to the outer (t,x,y,theta,phi)"),
    SWIM_KEY_R("noise_phi_deg", P(noise_phi_deg), M_PI / 180, 0, 90, 0, "deg", "on its phi"),
};
const swim_key_table swim_tank_tracker_keys = SWIM_KEY_TABLE(keys);

swim_status swim_tank_tracker_validate(const swim_tank_tracker *s, const char **bad_key,
                                       char *why, size_t size)
{
    if (s->lost_at < 0) { /* never: the one value outside its key's range */
        swim_tank_tracker t = *s;
        t.lost_at = 0;
        return swim_keys_validate(&swim_tank_tracker_keys, &t, bad_key, why, size);
    }
    return swim_keys_validate(&swim_tank_tracker_keys, s, bad_key, why, size);
}

SWIM_SECTION_DEFAULTS(tank_tracker, swim_tank_tracker_default)
SWIM_SECTION_VALIDATE(tank_tracker, swim_tank_tracker_validate)
const swim_section_part swim_tank_tracker_part = {"tracker", &swim_tank_tracker_keys, NULL, 0,
                                                  tank_tracker_defaults, tank_tracker_ok};
