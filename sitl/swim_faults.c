/* [faults]: failure injection's settings. */
#include "swim_faults.h"

#include <math.h>
#include <stdio.h>

#include "swim_number.h"

void swim_faults_default(swim_faults *f)
{
    f->link_cut_at = f->board_reset_at = f->servo_stuck_at = f->sensor_stuck_at = -1;
    f->link_burst_at = -1;
    f->link_cut_for = INFINITY;
    f->link_burst_for = 0;
    f->link_cut = SWIM_CUT_BOTH;
    f->link_delay = 0;
    f->acks_lost = 0;
    f->control_lost_at = -1;
}

static const struct {
    const char *name;
} cut_names[] = {{"both"}, {"to_board"}, {"to_host"}};
const swim_names swim_cuts = SWIM_NAMES(cut_names);

#define F(f) offsetof(swim_faults, f)
static const swim_key fault_keys[] = {
    SWIM_KEY_E("link_cut", F(link_cut), &swim_cuts, "which way link_cut_at cuts the link"),
    SWIM_KEY_R("board_reset_at", F(board_reset_at), 1.0, 0, 1e6, 0,
               "s", "the board's reset pin is pulled"),
    SWIM_KEY_R("servo_stuck_at", F(servo_stuck_at), 1.0, 0, 1e6, 0,
               "s", "the servo stops where it is"),
    SWIM_KEY_R("sensor_stuck_at", F(sensor_stuck_at), 1.0, 0, 1e6, 0,
               "s", "the heading sensor reads what it read then"),
    SWIM_KEY_R("link_delay", F(link_delay), 1.0, 0, 1, 0,
               "s", "s every byte of the link takes, each way (a slow radio)"),
    SWIM_KEY_I("acks_lost", F(acks_lost), 0, 1000,
               "count", "the board's first ACKs of STOP lost on their way to the host"),
    SWIM_KEY_R("control_lost_at", F(control_lost_at), 1.0, 0, 1e6, 0,
               "s", "the host's GAIT, REF and KEEP lost from then on (its HELLO asks pass)"),
    SWIM_KEY_R("servo_max_rate", F(servo_max_rate), 1.0, 0, 1000, 0,
               "rad/s", "the servo's true rate limit, slower than [servo] max_rate says (a weak "
               "servo, a sagging battery; 0: as it says)"),
};
const swim_key_table swim_faults_keys = SWIM_KEY_TABLE(fault_keys);

swim_status swim_faults_validate(const swim_faults *f, const char **bad_key, char *why,
                                 size_t size)
{
    const struct {
        const char *key;
        double at, span;
    } windows[] = {{"link_cut_at", f->link_cut_at, f->link_cut_for},
                   {"link_burst_at", f->link_burst_at, f->link_burst_for},
                   {"board_reset_at", f->board_reset_at, 1},
                   {"servo_stuck_at", f->servo_stuck_at, 1},
                   {"sensor_stuck_at", f->sensor_stuck_at, 1},
                   {"control_lost_at", f->control_lost_at, 1}};
    for (size_t i = 0; i < sizeof windows / sizeof windows[0]; i++)
        if (windows[i].at >= 0 && !(windows[i].at <= 1e6 && windows[i].span > 0)) {
            *bad_key = windows[i].key;
            snprintf(why, size, "needs a time in 0..1e6 s and a duration > 0");
            return SWIM_ERR_INVALID;
        }
    if (swim_key_get_name(&fault_keys[0], f) == NULL) {
        *bad_key = "link_cut";
        snprintf(why, size, "is not both, to_board or to_host");
        return SWIM_ERR_INVALID;
    }
    return SWIM_OK;
}

int swim_faults_any(const swim_faults *f)
{
    return f->link_cut_at >= 0 || f->link_burst_at >= 0 || f->board_reset_at >= 0 ||
           f->servo_stuck_at >= 0 || f->sensor_stuck_at >= 0 || f->link_delay > 0 ||
           f->acks_lost > 0 || f->control_lost_at >= 0 || f->servo_max_rate > 0;
}

int swim_faults_during(double t, double at, double span)
{
    return at >= 0 && t >= at && t < at + span;
}

/* ---- the scenario's parts ------------------------------------------------- */

SWIM_SECTION_DEFAULTS(faults, swim_faults_default)

SWIM_SECTION_VALIDATE(faults, swim_faults_validate)

/* "T" or "T DURATION" (seconds): when a fault begins, and how long it
 * lasts (need_span: a duration must be given; else without one, for good). */
static swim_status window(const swim_ini_entry *e, double *at, double *span, int need_span,
                          char *why, size_t size)
{
    double v[2];
    int n = swim_parse_doubles(e->value, ' ', v, 2);
    if ((n != 1 && n != 2) || (need_span && n != 2) || !(v[0] >= 0 && v[0] <= 1e6) ||
        (n == 2 && !(v[1] > 0))) {
        snprintf(why, size, "'%s' is not 'T%s' (s, T in 0..1e6, DURATION > 0)", e->value,
                 need_span ? " DURATION" : " [DURATION]");
        return SWIM_ERR_INVALID;
    }
    *at = v[0];
    *span = n == 2 ? v[1] : INFINITY;
    return SWIM_OK;
}

static swim_status link_cut_at_key(void *obj, const swim_ini_entry *e, char *why, size_t size)
{
    swim_faults *f = obj;
    return window(e, &f->link_cut_at, &f->link_cut_for, 0, why, size);
}

static swim_status link_burst_at_key(void *obj, const swim_ini_entry *e, char *why, size_t size)
{
    swim_faults *f = obj;
    return window(e, &f->link_burst_at, &f->link_burst_for, 1, why, size);
}

static const swim_custom_key fault_windows[] = {
    {"link_cut_at", link_cut_at_key, "T [DURATION]", "s", "",
     "kind = firmware: the link cut at T s for DURATION s (for good without one)", 0},
    {"link_burst_at", link_burst_at_key, "T DURATION", "s", "",
     "kind = firmware: every byte of the link damaged from T s for DURATION s", 0}};

const swim_section_part swim_faults_part = {"faults", &swim_faults_keys,
                                            SWIM_CUSTOM_KEYS(fault_windows), faults_defaults,
                                            faults_ok};

static const swim_key damage_keys[] = {
    SWIM_KEY_R("link_corruption", offsetof(swim_link_damage, link_corruption), 1.0, 0, 0.5, 0,
               "share", "kind = firmware: share of the host link's bytes damaged, each way (a "
               "test)"),
};
static const swim_key_table damage_key_table = SWIM_KEY_TABLE(damage_keys);

const swim_section_part swim_link_damage_part = {"controller", &damage_key_table, NULL, 0, NULL,
                                                 NULL};
