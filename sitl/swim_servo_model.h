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

/* Centred and still at t = 0, pulses every 20 ms until told otherwise. */
void swim_servo_model_init(swim_servo_model *s, double max_rate, double max_width);
/* A period of the board's timer starts at t (every pulse, taken or not). */
void swim_servo_model_period(swim_servo_model *s, double t);
/* The pulse of that period, width s, commands phi = command when it ends. */
void swim_servo_model_pulse(swim_servo_model *s, double t, double width, double command);
/* Swims sim up to t under the servo's motion; the model's status. */
swim_status swim_servo_model_advance(swim_servo_model *s, swim_sim *sim, double t,
                                     const swim_observer *obs);

#endif
