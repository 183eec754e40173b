/* A hobby servo between a board's pulses and the full model: when a pulse
 * ends, phi moves in a straight line towards its command, arriving when
 * the longest next pulse would end, at the rate limit at most, and holds
 * when it is there. A servo in steady motion therefore never stops between
 * two pulses (a stop would reverse the outer body, and flip the flaps, on
 * a robot whose inner body carries most of the inertia). Every pulse end
 * and every arrival is a breakpoint of the integrator (swim_sim_follow). */
#ifndef SWIM_SERVO_MODEL_H
#define SWIM_SERVO_MODEL_H

#include "swim_sim.h"

typedef struct {
    double max_rate;        /* rad/s */
    double max_width;       /* s: the longest pulse the servo takes */
    double t;               /* s: the model is swum up to here */
    double phi, target;     /* rad: the servo now, and its command */
    double speed;           /* rad/s: its speed towards the command */
    double period;          /* s: between the last two pulses */
    double last_period;     /* s: the last period's start */
    double fall_at;         /* s: when the current pulse ends, < 0: none pending */
    double fall_target;
    double fall_width;      /* s: of the current pulse */
    int stuck;              /* it stays where it is, whatever it is told (a fault) */
} swim_servo_model;

/* The longest pulse a hobby servo takes (its range is 500..2500 us), s:
 * the servo model's pace between two pulses. */
#define SWIM_SERVO_MAX_WIDTH 2500e-6

/* Centred and still at t = 0, pulses every 20 ms until told otherwise. */
void swim_servo_model_init(swim_servo_model *s, double max_rate, double max_width);
/* A period of the board's timer starts at t (every pulse, taken or not). */
void swim_servo_model_period(swim_servo_model *s, double t);
/* The pulse of that period, width s, commands phi = command when it ends. */
void swim_servo_model_pulse(swim_servo_model *s, double t, double width, double command);
/* Swims sim up to t under the servo's motion; the model's status. */
swim_status swim_servo_model_advance(swim_servo_model *s, swim_sim *sim, double t,
                                     const swim_observer *obs);

/* One pulse as the board sent it: it rose at t (s), lasted width (s) and
 * commands phi = command (rad) when it ends. */
typedef struct {
    double t, width, command;
} swim_servo_pulse;

/* A recorded pulse train (increasing t, each rise a period of the board's
 * timer) through the servo model, swum up to t_end: the board in the loop
 * again, without the board. */
swim_status swim_servo_model_replay(swim_sim *sim, double max_rate, double max_width,
                                    const swim_servo_pulse *pulse, long n, double t_end,
                                    const swim_observer *obs);

/* The servo's path: phi straight between its corners (t increasing, from
 * rest at t = 0). */
typedef struct {
    double *t, *phi;
    long n, cap;
} swim_servo_path;

/* The pulse train's path through the servo model up to t_end. */
swim_status swim_servo_model_path(double max_rate, double max_width,
                                  const swim_servo_pulse *pulse, long n, double t_end,
                                  swim_servo_path *path);
void swim_servo_path_free(swim_servo_path *path);

/* phi measured at the instants t (increasing, NAN cells skipped), plus
 * offset, swum up to t_end along a monotone cubic through them from
 * phi = 0 at rest at t = 0, held after the last. */
swim_status swim_sim_follow_measured(swim_sim *sim, const double *t, const double *phi,
                                     long n, double offset, double t_end,
                                     const swim_observer *obs);

/* The same measured phi with the servo's path between its samples: the
 * pulse train through the servo model, plus a slow correction fitted to
 * where the samples say phi was. The samples set phi; the servo's corners
 * (phi_dot's jumps at each pulse, which no curve through 30 to 200 samples
 * a second finds) shape it between them. */
swim_status swim_sim_follow_shaped(swim_sim *sim, double max_rate, double max_width,
                                   const swim_servo_pulse *pulse, long n_pulse, const double *t,
                                   const double *phi, long n, double offset, double t_end,
                                   const swim_observer *obs);

/* How far apart swim_sim_follow_shaped puts its correction's knots for
 * these samples (s; NAN with under 10), and their noise (rad: the robust
 * spread of their second differences about the servo's path, as white
 * noise would give it). */
double swim_phi_knot_spacing(double max_rate, double max_width, const swim_servo_pulse *pulse,
                             long n_pulse, const double *t, const double *phi, long n,
                             double *noise);

#endif
