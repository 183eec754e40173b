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

/* phi measured at the instants t (increasing, NAN cells skipped), plus
 * offset, swum up to t_end along a monotone cubic through them from
 * phi = 0 at rest at t = 0, held after the last. */
swim_status swim_sim_follow_measured(swim_sim *sim, const double *t, const double *phi,
                                     long n, double offset, double t_end,
                                     const swim_observer *obs);

#endif
