/* The robot's keys that step in time: parsed, checked, applied. */
#include "swim_robot_change.h"

#include <stdio.h>
#include <string.h>

#include "swim_number.h"

swim_status swim_robot_change_parse(swim_robot_changes *c, const char *text, char *why,
                                    size_t why_size)
{
    char t_text[64], key[64], v_text[64], extra[2];
    double t, v;
    if (sscanf(text, "%63s %63s %63s %1s", t_text, key, v_text, extra) != 3 ||
        !swim_parse_double(t_text, &t) || !swim_parse_double(v_text, &v)) {
        snprintf(why, why_size, "'%s' is not 'T KEY VALUE' (s, a [plant] key, its value)", text);
        return SWIM_ERR_INVALID;
    }
    if (!(t >= 0 && t <= 1e6)) {
        snprintf(why, why_size, "T = %s s is not in 0..1e6", t_text);
        return SWIM_ERR_INVALID;
    }
    const swim_key *k = swim_key_find(&swim_robot_keys, key);
    if (!k) {
        char keys[600] = "";
        swim_keys_list(&swim_robot_keys, keys, sizeof keys);
        snprintf(why, why_size, "'%s' is not a robot key (%s)", key, keys);
        return SWIM_ERR_INVALID;
    }
    if (strcmp(key, "flap_open_time") == 0) {
        snprintf(why, why_size, "flap_open_time cannot change while swimming (it changes the "
                 "model's state); give it in [plant]");
        return SWIM_ERR_INVALID;
    }
    char range[200];
    if (swim_key_check(k, v, range, sizeof range) != SWIM_OK) {
        snprintf(why, why_size, "%s = %s: %s", key, v_text, range);
        return SWIM_ERR_INVALID;
    }
    if (c->n == SWIM_ROBOT_MAX_CHANGES) {
        snprintf(why, why_size, "more than %d changes", SWIM_ROBOT_MAX_CHANGES);
        return SWIM_ERR_INVALID;
    }
    if (c->n > 0 && t < c->change[c->n - 1].t) {
        snprintf(why, why_size, "T = %g s is before the change before (at %g s): give them in "
                 "time order", t, c->change[c->n - 1].t);
        return SWIM_ERR_INVALID;
    }
    c->change[c->n++] = (swim_robot_change){t, k, v * k->to_si};
    return SWIM_OK;
}

void swim_robot_change_apply(const swim_robot_change *c, swim_robot *r)
{
    *(double *)((char *)r + c->key->offset) = c->value;
}

int swim_robot_changed_at(const swim_robot_changes *c, double t, swim_robot *r)
{
    int i = 0;
    for (; i < c->n && c->change[i].t <= t; i++)
        swim_robot_change_apply(&c->change[i], r);
    return i;
}
