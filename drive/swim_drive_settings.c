/* [link], [drive], [tracker] and [tank]: defaults, key tables, checks. */
#include "swim_drive_settings.h"

#include <arpa/inet.h>
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "swim_number.h"

#define DEG (M_PI / 180)

void swim_link_settings_default(swim_link_settings *s)
{
    memset(s, 0, sizeof *s);
    s->baud = 57600;
    s->hello_wait = 5;
}

void swim_drive_settings_default(swim_drive_settings *s)
{
    s->mode = SWIM_DRIVE_GAIT;
    s->time_scale = 1;
    s->heading = SWIM_HEADING_BOARD;
    s->stop_wait = 1;
    s->decide = SWIM_DECIDE_AUTO;
}

void swim_tracker_settings_default(swim_tracker_settings *s)
{
    memset(s, 0, sizeof *s);
    s->kind = SWIM_SOURCE_NONE;
    s->units = SWIM_UNITS_M;
    s->timeout = 0.5;
    s->clock = SWIM_CLOCK_UNIX;
    s->max_speed = 0.5;
    s->max_turn_rate = 600 * DEG;
}

void swim_tank_settings_default(swim_tank_settings *s)
{
    s->x_min = s->y_min = -INFINITY;
    s->x_max = s->y_max = INFINITY;
}

static const struct {
    const char *name;
} mode_names[] = {{"gait"}, {"reference"}}, heading_names[] = {{"board"}, {"tracker"}},
  unit_names[] = {{"m"}, {"mm"}}, clock_names[] = {{"unix"}, {"tracker"}},
  decide_names[] = {{"auto"}, {"at_start"}, {"ahead"}};
const swim_names swim_drive_modes = SWIM_NAMES(mode_names);
const swim_names swim_heading_sources = SWIM_NAMES(heading_names);
static const swim_names units = SWIM_NAMES(unit_names), clocks = SWIM_NAMES(clock_names);
const swim_names swim_decide_timings = SWIM_NAMES(decide_names);

#define L(f) offsetof(swim_link_settings, f)
static const swim_key link_keys[] = {
    SWIM_KEY_L("baud", L(baud), 1200, 2000000, "bit/s", "the serial port's baud rate"),
    SWIM_KEY_R("hello_wait", L(hello_wait), 1.0, 0.1, 120, 0,
               "s", "s for the board's HELLO after the port opens (the Uno resets then)"),
};
const swim_key_table swim_link_keys = SWIM_KEY_TABLE(link_keys);

#define D(f) offsetof(swim_drive_settings, f)
static const swim_key drive_keys[] = {
    SWIM_KEY_E("mode", D(mode), &swim_drive_modes,
               "gait: the host's controller sends each gait; reference: the board's table steers"),
    SWIM_KEY_R("time_scale", D(time_scale), 1.0, 0.01, 1000, 0,
               "1", "the clock runs this many times the wall's (a virtual tank's --speed)"),
    SWIM_KEY_E("heading", D(heading), &swim_heading_sources,
               "the cycle-mean heading measured: the board's or the tracker's"),
    SWIM_KEY_R("stop_wait", D(stop_wait), 1.0, 0.1, 10, 0,
               "s", "s STOP is repeated for, until the board acknowledges it"),
    SWIM_KEY_E("decide", D(decide), &swim_decide_timings,
               "gait mode: at_start, each gait as its cycle begins; ahead, a cycle ahead; auto: "
               "by the tracker's latency"),
};
const swim_key_table swim_drive_keys = SWIM_KEY_TABLE(drive_keys);

#define T(f) offsetof(swim_tracker_settings, f)
static const swim_key tracker_keys[] = {
    SWIM_KEY_E("units", T(units), &units, "the unit of the tracker's x and y"),
    SWIM_KEY_R("origin_x", T(origin_x), 1.0, -1e5, 1e5, 0,
               "m", "the tracker's origin in the tank's frame, x"),
    SWIM_KEY_R("origin_y", T(origin_y), 1.0, -1e5, 1e5, 0, "m", "and y"),
    SWIM_KEY_R("rotation_deg", T(rotation), DEG, -360, 360, 0,
               "deg", "deg from the tank's x axis to the tracker's"),
    SWIM_KEY_R("timeout", T(timeout), 1.0, 0.01, 60, 0,
               "s", "s without a pose before the robot is stopped"),
    SWIM_KEY_E("clock", T(clock), &clocks,
               "unix: t is Unix time, so a pose's age is measured; tracker: its own clock"),
    SWIM_KEY_R("max_speed", T(max_speed), 1.0, 0.01, 100, 0,
               "m/s", "poses that move the robot faster (over 0.5 s) stop it, tracker_implausible"),
    SWIM_KEY_R("max_turn_rate_deg", T(max_turn_rate), DEG, 1, 1e5, 0,
               "deg/s", "a theta that turns faster (over 0.1 s) stops it, tracker_implausible"),
};
const swim_key_table swim_tracker_keys = SWIM_KEY_TABLE(tracker_keys);

#define K(f) offsetof(swim_tank_settings, f)
static const swim_key tank_keys[] = {
    SWIM_KEY_R("x_min", K(x_min), 1.0, -1e5, 1e5, 0, "m", "the geofence's least x"),
    SWIM_KEY_R("x_max", K(x_max), 1.0, -1e5, 1e5, 0, "m", "its greatest x"),
    SWIM_KEY_R("y_min", K(y_min), 1.0, -1e5, 1e5, 0, "m", "its least y"),
    SWIM_KEY_R("y_max", K(y_max), 1.0, -1e5, 1e5, 0, "m", "its greatest y"),
};
const swim_key_table swim_tank_keys = SWIM_KEY_TABLE(tank_keys);

/* The rates termios names (a pseudo-terminal takes any). */
static int standard_baud(long b)
{
    static const long rates[] = {1200,   2400,   4800,   9600,   19200,  38400,   57600,  115200,
                                 230400, 460800, 500000, 576000, 921600, 1000000, 2000000};
    for (size_t i = 0; i < sizeof rates / sizeof rates[0]; i++)
        if (rates[i] == b)
            return 1;
    return 0;
}

swim_status swim_link_settings_validate(const swim_link_settings *s, const char **bad_key,
                                        char *why, size_t size)
{
    swim_status st = swim_keys_validate(&swim_link_keys, s, bad_key, why, size);
    if (st == SWIM_OK && !standard_baud(s->baud)) {
        *bad_key = "baud";
        snprintf(why, size, "%ld is not a standard rate (1200, 2400, 4800, 9600, 19200, 38400, "
                 "57600, 115200, 230400, 460800, 500000, 576000, 921600, 1000000, 2000000)",
                 s->baud);
        return SWIM_ERR_INVALID;
    }
    return st;
}

swim_status swim_drive_settings_validate(const swim_drive_settings *s, const char **bad_key,
                                         char *why, size_t size)
{
    return swim_keys_validate(&swim_drive_keys, s, bad_key, why, size);
}

swim_status swim_tracker_settings_validate(const swim_tracker_settings *s, const char **bad_key,
                                           char *why, size_t size)
{
    return swim_keys_validate(&swim_tracker_keys, s, bad_key, why, size);
}

/* The fence's ends: infinite, or given and in order. */
swim_status swim_tank_settings_validate(const swim_tank_settings *s, const char **bad_key,
                                        char *why, size_t size)
{
    const struct {
        const char *key;
        double lo, hi;
    } sides[] = {{"x_max", s->x_min, s->x_max}, {"y_max", s->y_min, s->y_max}};
    for (int i = 0; i < 2; i++)
        if (!(sides[i].lo < sides[i].hi)) {
            *bad_key = sides[i].key;
            snprintf(why, size, "must be above its minimum (%g m)", sides[i].lo);
            return SWIM_ERR_INVALID;
        }
    return SWIM_OK;
}

int swim_tracker_source_parse(const char *text, swim_tracker_settings *s, char *why,
                              size_t size)
{
    if (strncmp(text, "udp://", 6) == 0) {
        const char *hp = text + 6, *colon = strrchr(hp, ':');
        char host[64];
        struct in_addr a;
        long port = 0;
        if (!colon || (size_t)(colon - hp) >= sizeof host ||
            !swim_parse_int(colon + 1, 1, 65535, &port)) {
            snprintf(why, size, "'%s' is not udp://HOST:PORT (HOST an IPv4 address or "
                     "localhost, PORT in 1..65535)", text);
            return 0;
        }
        memcpy(host, hp, (size_t)(colon - hp));
        host[colon - hp] = '\0';
        if (strcmp(host, "localhost") == 0) /* this machine, as the tests' 127.0.0.1 */
            snprintf(host, sizeof host, "127.0.0.1");
        if (inet_pton(AF_INET, host, &a) != 1) {
            snprintf(why, size, "'%s': '%s' is not an IPv4 address (such as 127.0.0.1) or "
                     "localhost", text, host);
            return 0;
        }
        s->kind = SWIM_SOURCE_UDP;
        snprintf(s->host, sizeof s->host, "%s", host);
        s->port = (int)port;
        return 1;
    }
    if (strcmp(text, "-") == 0) {
        s->kind = SWIM_SOURCE_STDIN;
        return 1;
    }
    if (text[0] == '\0' || strlen(text) >= sizeof s->path) {
        snprintf(why, size, "the source must be udp://HOST:PORT, - or a path of 1..%zu "
                 "characters", sizeof s->path - 1);
        return 0;
    }
    s->kind = SWIM_SOURCE_PATH;
    snprintf(s->path, sizeof s->path, "%s", text);
    return 1;
}

void swim_tracker_source_text(const swim_tracker_settings *s, char *buf, size_t size)
{
    switch (s->kind) {
    case SWIM_SOURCE_UDP: snprintf(buf, size, "udp://%s:%d", s->host, s->port); break;
    case SWIM_SOURCE_STDIN: snprintf(buf, size, "-"); break;
    case SWIM_SOURCE_PATH:
    case SWIM_SOURCE_FD: snprintf(buf, size, "%s", s->path); break;
    default: snprintf(buf, size, "(none)"); break;
    }
}

/* ---- the scenario's parts ------------------------------------------------- */

SWIM_SECTION_DEFAULTS(link, swim_link_settings_default)
SWIM_SECTION_VALIDATE(link, swim_link_settings_validate)
SWIM_SECTION_DEFAULTS(drive, swim_drive_settings_default)
SWIM_SECTION_VALIDATE(drive, swim_drive_settings_validate)
SWIM_SECTION_DEFAULTS(tracker, swim_tracker_settings_default)
SWIM_SECTION_VALIDATE(tracker, swim_tracker_settings_validate)
SWIM_SECTION_DEFAULTS(tank, swim_tank_settings_default)
SWIM_SECTION_VALIDATE(tank, swim_tank_settings_validate)

/* A path in a scenario is the scenario's: relative to its folder. */
static swim_status port_key(void *obj, const swim_ini_entry *e, char *why, size_t size)
{
    swim_link_settings *l = obj;
    if (swim_ini_path(e, e->value, l->port, sizeof l->port) == 0)
        return SWIM_OK;
    snprintf(why, size, "the path must be 1..%zu characters", sizeof l->port - 1);
    return SWIM_ERR_INVALID;
}

/* udp://HOST:PORT, - or a path (the file's, as every path in it) */
static swim_status source_key(void *obj, const swim_ini_entry *e, char *why, size_t size)
{
    char path[SWIM_PATH_MAX];
    const char *text = e->value;
    if (strncmp(text, "udp://", 6) != 0 && strcmp(text, "-") != 0) {
        if (swim_ini_path(e, e->value, path, sizeof path) != 0) {
            snprintf(why, size, "the path must be 1..%zu characters", sizeof path - 1);
            return SWIM_ERR_INVALID;
        }
        text = path;
    }
    return swim_tracker_source_parse(text, obj, why, size) ? SWIM_OK : SWIM_ERR_INVALID;
}

/* The next word of a list at *p (its length in *len, 0 at the end). */
static const char *next_word(const char **p, size_t *len)
{
    while (**p == ' ' || **p == '\t')
        (*p)++;
    const char *w = *p;
    *len = strcspn(w, " \t");
    *p += *len;
    return w;
}

int swim_tracker_ids_of(const swim_tracker_settings *s, int n,
                        char (*ids)[SWIM_TRACKER_ID_MAX], int max)
{
    if (!s->ids[0]) {
        for (int k = 0; k < n && k < max; k++)
            snprintf(ids[k], SWIM_TRACKER_ID_MAX, "%d", k + 1);
        return n;
    }
    int count = 0;
    size_t len;
    for (const char *p = s->ids, *w; (w = next_word(&p, &len)), len; count++)
        if (count < max)
            snprintf(ids[count], SWIM_TRACKER_ID_MAX, "%.*s", (int)len, w);
    return count;
}

/* ids = ID...: names of letters, digits, '_' and '-', each once */
static swim_status ids_key(void *obj, const swim_ini_entry *e, char *why, size_t size)
{
    swim_tracker_settings *s = obj;
    const char *p = e->value, *w;
    int n = 0;
    size_t len;
    char seen[128][SWIM_TRACKER_ID_MAX];
    while ((w = next_word(&p, &len)), len) {
        int ok = len < SWIM_TRACKER_ID_MAX && n < 128;
        for (size_t i = 0; ok && i < len; i++)
            ok = isalnum((unsigned char)w[i]) || w[i] == '_' || w[i] == '-';
        for (int k = 0; ok && k < n; k++)
            ok = !(strlen(seen[k]) == len && strncmp(seen[k], w, len) == 0);
        if (!ok) {
            snprintf(why, size, "'%.*s' is not a new tracker id (letters, digits, _ and -, under "
                     "32, each once, 128 at most)", (int)(len < 40 ? len : 40), w);
            return SWIM_ERR_INVALID;
        }
        snprintf(seen[n++], SWIM_TRACKER_ID_MAX, "%.*s", (int)len, w);
    }
    if (n == 0 || strlen(e->value) >= sizeof s->ids) {
        snprintf(why, size, "give each robot's tracker id, in the robots' order (at most %zu "
                 "characters)", sizeof s->ids - 1);
        return SWIM_ERR_INVALID;
    }
    snprintf(s->ids, sizeof s->ids, "%s", e->value);
    return SWIM_OK;
}

static const swim_custom_key link_custom[] = {
    {"port", port_key, "path", "", "", "swim drive: the serial device (/dev/ttyACM0) or "
     "pseudo-terminal", 0}};
static const swim_custom_key tracker_custom[] = {
    {"source", source_key, "udp://127.0.0.1:PORT, a path or -", "", "",
     "swim drive: where the tracker's poses come from", 0},
    {"ids", ids_key, "ID...", "", "",
     "swim drive and swim tank with a [fleet]: each robot's tracker id, in the robots' order "
     "(default 1, 2, ...; a fleet's datagrams are 'id,t,x,y[,theta]')", 0}};

const swim_section_part swim_link_part = {"link", &swim_link_keys, SWIM_CUSTOM_KEYS(link_custom),
                                          link_defaults, link_ok};
const swim_section_part swim_drive_part = {"drive", &swim_drive_keys, NULL, 0, drive_defaults,
                                           drive_ok};
const swim_section_part swim_tracker_part = {"tracker", &swim_tracker_keys,
                                             SWIM_CUSTOM_KEYS(tracker_custom), tracker_defaults,
                                             tracker_ok};
const swim_section_part swim_tank_part = {"tank", &swim_tank_keys, NULL, 0, tank_defaults,
                                          tank_ok};
