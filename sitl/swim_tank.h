/* The virtual tank: the robot a swim drive meets when there is no robot.
 * The Uno program (the ELF a user flashes) runs in simavr with its UART
 * on a pseudo-terminal (a symlink to it where the drive's [link] port
 * points), through the link's [faults] (a cut, a burst, a slow radio, lost
 * ACKs), its pulses move the full model (the scenario's plant, current
 * and heading sensor), and a tracker sends the model's poses over UDP at
 * its rate, with its noise, latency and drops, stamped with the Unix time
 * of their capture. All of it runs speed times faster than real time
 * (the drive's [drive] time_scale must say the same).
 *
 * It serves one drive after another (once: only the first). Each opening
 * of the port begins a session: the robot at rest at its start, the board
 * powered (reset, as an Uno's DTR does) and started boot_delay later, its
 * bootloader's time; it says HELLO then. A session ends when the board has
 * received STOP and centred its servo, when the drive has gone and the
 * board has stopped by itself, at max_time, or on a signal. Times are the
 * session's: s since the drive opened the port, at speed times the wall. */
#ifndef SWIM_TANK_H
#define SWIM_TANK_H

#include <signal.h>

#include "swim_sitl.h"
#include "swim_tank_settings.h"

typedef struct {
    swim_sitl_config board;         /* the program, the model it moves, the servo */
    swim_tank_tracker tracker;      /* its poses */
    /* the tracker's own frame, which its poses are given in: the tank's
     * frame is origin + R(rotation) (scale x): the drive's [tracker] keys */
    double frame_scale;             /* m of one tracker unit: 1, or 1e-3 for mm */
    double frame_origin_x, frame_origin_y, frame_rotation;
    const char *link_path;          /* the symlink made to the pseudo-terminal */
    char host[64];
    int port;                       /* where the poses go: udp://host:port */
    double speed;                   /* times real time */
    double max_time;                /* s */
    double boot_delay;              /* s from the port's opening to the program's start: 0.5 */
    double sensor_bias, sensor_noise; /* rad: the board's heading sensor, the noise per cycle */
    long seed;
    swim_pose start;
    int once;                       /* end with the first session */
    char tracker_id[32];            /* a fleet's: each line starts "ID," ("": none) */
    void (*on_ready)(void *user);   /* the port and the tracker are there (may be NULL) */
    void (*on_session)(void *user); /* a session begins (may be NULL) */
    void (*on_cycle)(void *user, const swim_plant_cycle *c);   /* each true cycle (may be NULL) */
    void *user;
    const volatile sig_atomic_t *interrupted;   /* nonzero: end now (may be NULL) */
} swim_tank_config;

typedef enum {
    SWIM_TANK_STOP_RECEIVED = 0,    /* the board got STOP and centred the servo */
    SWIM_TANK_DRIVE_GONE,           /* the port closed without STOP; the board stopped itself */
    SWIM_TANK_MAX_TIME,
    SWIM_TANK_INTERRUPTED,
    SWIM_TANK_FAILED,               /* the program crashed, halted, or the model failed */
} swim_tank_end;
extern const swim_names swim_tank_ends;

/* A session; "never" is NAN. */
typedef struct {
    int session;                    /* 1, 2, ... */
    swim_tank_end end;
    char failure[400];
    double time;                    /* s, the session's clock when it ended */
    double first_pulse_s;           /* the board's first pulse */
    double stop_received_s, servo_centred_s;
    double stop_received_unix, servo_centred_unix;
    double tracker_lost_s;          /* [tracker] lost_at, when it came */
    long poses_sent, poses_dropped, cycles, port_opens, board_boots, stops_received;
    long ticks, max_tick_cycles;
} swim_tank_result;

/* The usual ones: the port's bootloader time 0.5 s, 1 x real time. */
void swim_tank_config_default(swim_tank_config *c);

/* Makes the pseudo-terminal and its symlink (an existing symlink is
 * replaced, anything else there is refused), serves the sessions, each
 * told to done as it ends (its result, and the user), and removes the
 * symlink if it is still the one it made. SWIM_ERR_INVALID / SWIM_ERR_IO
 * and why when it cannot begin (the path taken or in a folder that is not
 * there, no pseudo-terminal, no socket); otherwise SWIM_OK, and out holds
 * the last session (session 0: none began). */
swim_status swim_tank_run(const swim_tank_config *c, swim_tank_result *out,
                          void (*done)(void *user, const swim_tank_result *r), char *why,
                          size_t why_size);

#endif
