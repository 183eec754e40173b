/* What swim drive is told of a live robot: its serial link ([link]), how
 * the host drives it ([drive]), where its poses come from ([tracker]) and
 * the tank it must stay in ([tank]), with the scenario's parts that fill
 * them. */
#ifndef SWIM_DRIVE_SETTINGS_H
#define SWIM_DRIVE_SETTINGS_H

#include "swim_keys.h"
#include "swim_section.h"

#define SWIM_PATH_MAX 1024

/* [link] */
typedef struct {
    char port[SWIM_PATH_MAX];   /* the serial device ("" until given) */
    long baud;                  /* 57600 */
    double hello_wait;          /* s for the board's HELLO after the port opens: 5 */
} swim_link_settings;

typedef enum { SWIM_DRIVE_GAIT = 0, SWIM_DRIVE_REFERENCE } swim_drive_mode;
typedef enum { SWIM_HEADING_BOARD = 0, SWIM_HEADING_TRACKER } swim_heading_source;
typedef enum { SWIM_DECIDE_AUTO = 0, SWIM_DECIDE_AT_START, SWIM_DECIDE_AHEAD } swim_decide_timing;

/* [drive] */
typedef struct {
    swim_drive_mode mode;       /* gait: the host's controller sends GAIT every cycle;
                                 * reference: the host's LOS sends REF, the board's table
                                 * steers */
    double time_scale;          /* the clock runs this many times the wall's (a virtual
                                 * tank run faster than real time): 1 */
    swim_heading_source heading; /* the cycle-mean heading the loop measures: the board's
                                  * (its compass) or the tracker's theta */
    double stop_wait;           /* s STOP is repeated for, until acknowledged: 1 */
    swim_decide_timing decide;  /* gait mode: at_start, each cycle's gait right after the
                                 * board reports the one before (it takes it in the cycle's
                                 * first grace ticks); ahead, a cycle ahead (a link or tracker
                                 * too slow for that); auto: at_start unless the tracker's
                                 * poses are older than half the grace */
} swim_drive_settings;

/* SWIM_SOURCE_FD: a descriptor the caller holds (a fleet's robot, whose
 * poses come from one tracker shared by all: swim_tracker_demux.h); not a
 * scenario's */
typedef enum { SWIM_SOURCE_NONE = 0, SWIM_SOURCE_UDP, SWIM_SOURCE_PATH, SWIM_SOURCE_STDIN,
               SWIM_SOURCE_FD } swim_source_kind;
typedef enum { SWIM_UNITS_M = 0, SWIM_UNITS_MM } swim_length_units;
typedef enum { SWIM_CLOCK_UNIX = 0, SWIM_CLOCK_TRACKER } swim_tracker_clock;

/* [tracker] as the drive reads it */
typedef struct {
    swim_source_kind kind;      /* source: udp://HOST:PORT, a path (a FIFO, or a file to
                                 * replay), or - (standard input) */
    char host[64];
    int port;
    char path[SWIM_PATH_MAX];   /* SWIM_SOURCE_FD: what it is, for messages */
    int fd;                     /* SWIM_SOURCE_FD: the descriptor, lines as they come */
    swim_length_units units;    /* of x and y: m or mm */
    double origin_x, origin_y;  /* m: the tracker's origin in the tank's frame */
    double rotation;            /* rad: from the tank's x axis to the tracker's */
    double timeout;             /* s without a pose before the robot is stopped: 0.5 */
    swim_tracker_clock clock;   /* t is Unix time (age measured), or the tracker's own */
    double max_speed;           /* m/s: poses that move the robot faster cannot be right: 0.5
                                 * (its top speed is 0.06) */
    double max_turn_rate;       /* rad/s: and a theta that turns faster: 600 deg/s (the body's
                                 * rocking peaks near 200) */
    char ids[512];              /* a fleet's: each robot's tracker id, in the robots' order
                                 * ("": 1, 2, ...) */
} swim_tracker_settings;

/* [tank]: the geofence (infinite by default) */
typedef struct {
    double x_min, x_max, y_min, y_max;      /* m */
} swim_tank_settings;

void swim_link_settings_default(swim_link_settings *s);
void swim_drive_settings_default(swim_drive_settings *s);
void swim_tracker_settings_default(swim_tracker_settings *s);
void swim_tank_settings_default(swim_tank_settings *s);

extern const swim_key_table swim_link_keys;     /* baud, hello_wait */
extern const swim_key_table swim_drive_keys;    /* mode, time_scale, heading, stop_wait,
                                                 * decide */
extern const swim_key_table swim_tracker_keys;  /* units, origin_x, origin_y, rotation_deg,
                                                 * timeout, clock, max_speed,
                                                 * max_turn_rate_deg */
extern const swim_key_table swim_tank_keys;     /* x_min, x_max, y_min, y_max */
extern const swim_names swim_drive_modes, swim_heading_sources, swim_decide_timings;

swim_status swim_link_settings_validate(const swim_link_settings *s, const char **bad_key,
                                        char *why, size_t why_size);
swim_status swim_drive_settings_validate(const swim_drive_settings *s, const char **bad_key,
                                         char *why, size_t why_size);
swim_status swim_tracker_settings_validate(const swim_tracker_settings *s, const char **bad_key,
                                           char *why, size_t why_size);
swim_status swim_tank_settings_validate(const swim_tank_settings *s, const char **bad_key,
                                        char *why, size_t why_size);

/* [tracker] source's text: "udp://HOST:PORT" (an IPv4 address and a port
 * in 1..65535), "-", or a path (kept as given); 0 and why when malformed. */
int swim_tracker_source_parse(const char *text, swim_tracker_settings *s, char *why,
                              size_t why_size);
/* A fleet's tracker ids, in the robots' order: [tracker] ids, or 1, 2,
 * ... n when it gives none; into ids[0..max), and their count (which may
 * not be n: the caller says so). */
#define SWIM_TRACKER_ID_MAX 32
int swim_tracker_ids_of(const swim_tracker_settings *s, int n,
                        char (*ids)[SWIM_TRACKER_ID_MAX], int max);

/* The source as a user gave it, for messages. */
void swim_tracker_source_text(const swim_tracker_settings *s, char *buf, size_t size);

/* The scenario's parts: [link] (its keys and port), [drive], [tracker] (the
 * drive's keys and source) and [tank]. */
extern const swim_section_part swim_link_part, swim_drive_part, swim_tracker_part,
    swim_tank_part;

#endif
