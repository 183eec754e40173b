/* The board's pins: Timer1's pulses (to the servo model, checked against
 * the calibration), the ADC (the heading the sensor gives), the cycles the
 * pulses show, and the faults done to them at their times. */
#include <math.h>

#include "swim_board_state.h"
#include "swim_geom.h"

#define TIMER1_PRESCALE 8.0
#define OCR1AL_ADDR 0x88    /* the ATmega328P's OCR1A, low byte then high */

void swim_board_swim_to(swim_board *b, double t)
{
    while (b->out->st == SWIM_OK && b->sample_at <= t) { /* the listener's sample on the way */
        double s = b->sample_at;
        b->sample_at = INFINITY;
        if (s > b->servo.t)
            b->out->st = swim_servo_model_advance(&b->servo, &b->sim, s, &b->cfg.model.observer);
        if (b->out->st == SWIM_OK && b->listener.sample)
            b->listener.sample(b->listener.user, s); /* it may ask for the next */
    }
    if (b->out->st == SWIM_OK)
        b->out->st = swim_servo_model_advance(&b->servo, &b->sim, t, &b->cfg.model.observer);
}

void swim_board_emit(swim_board *b, swim_plant_event_kind kind, double value, double value2)
{
    const swim_plant_events *e = &b->cfg.events;
    if (e->on_event) {
        swim_plant_event ev = {kind, b->avr ? swim_board_time(b) : 0, value, value2, NULL};
        e->on_event(e->user, &ev);
    }
}

/* A cycle ended at t: its truth to the listener. */
static void end_cycle(swim_board *b, double t)
{
    swim_board_swim_to(b, t);
    double st[SWIM_S_COUNT];
    swim_sim_state_si(&b->sim, st);
    double q = swim_sim_theta_integral(&b->sim);
    double mean = t > b->cycle_t0 ? (q - b->cycle_q0) / (t - b->cycle_t0) : st[SWIM_S_THETA];
    /* rocking is theta's range less its net change (a turn, or the slow
     * spin of a body whose servo stopped, is no rocking) */
    swim_board_cycle c;
    c.seen_range = fmax(0, b->true_high - b->true_low - fabs(st[SWIM_S_THETA] - b->theta0));
    c.command_range = b->cmd_high >= b->cmd_low ? b->cmd_high - b->cmd_low : NAN;
    double budget = b->servo.period * SWIM_BOARD_HZ;
    c.busiest = budget > 0 ? b->cycle_busiest / budget : 0;
    double cx, cy;
    swim_sim_current_at(&b->sim, st[SWIM_S_X], st[SWIM_S_Y], &cx, &cy);
    c.truth = (swim_plant_cycle){.cycles = 1, .t = t, .x = st[SWIM_S_X], .y = st[SWIM_S_Y],
                                 .x_seen = NAN, .y_seen = NAN, .x_meas = st[SWIM_S_X],
                                 .y_meas = st[SWIM_S_Y], .current_x = cx, .current_y = cy,
                                 .heading_meas = NAN, .heading_true = mean, .heading_ref = NAN,
                                 .omega1 = M_PI / b->lobe_len[0],
                                 .omega2 = M_PI / b->lobe_len[1], .status = "lost"};
    b->boundary_at = t;
    b->pulse_cycles++;
    b->cycle_t0 = t;
    b->cycle_q0 = q;
    b->true_low = b->true_high = b->theta0 = st[SWIM_S_THETA];
    b->cmd_low = INFINITY;
    b->cmd_high = -INFINITY;
    b->cycle_busiest = 0;
    if (b->listener.cycle_end)
        b->listener.cycle_end(b->listener.user, &c);
}

/* The lobes of the phi commanded: a positive one after a negative one
 * begins a cycle (and ends the one before); one after a centred stretch
 * begins one from rest. */
static void follow_lobes(swim_board *b, double t, double phi)
{
    int sign = phi > 0 ? 1 : phi < 0 ? -1 : 0;
    if (sign == 0) {
        if (b->centred_since >= 0 && t - b->centred_since > 0.05)
            b->last_sign = 0; /* idle: a cycle running is abandoned */
        return;
    }
    if (sign > 0 && b->last_sign <= 0) {
        if (b->last_sign < 0) {
            b->lobe_len[1] = t - b->lobe_t0;
            if (b->cycle_t0 >= 0)
                end_cycle(b, t);
        }
        if (b->last_sign == 0 || b->cycle_t0 < 0) { /* from rest */
            swim_board_swim_to(b, t);
            b->cycle_t0 = t;
            b->cycle_q0 = swim_sim_theta_integral(&b->sim);
        }
        b->lobe_t0 = t;
    } else if (sign < 0 && b->last_sign > 0) {
        b->lobe_len[0] = t - b->lobe_t0;
        b->lobe_t0 = t;
    }
    b->last_sign = sign;
}

/* The pulse of this period: its command to the servo, in range or a fault. */
static void take_pulse(swim_board *b, double t, double us)
{
    if (!(us >= b->min_us - 0.5 && us <= b->max_us + 0.5)) {
        swim_outcome_fail(b->out, SWIM_STOP_SERVO_OUT_OF_RANGE, "a servo pulse of %.0f us at t = %.2f "
                        "s, outside the servo's calibrated %.0f..%.0f us", us, t, b->min_us,
                        b->max_us);
        return;
    }
    double phi = (us - b->centre_us) / b->us_per_pi * M_PI;
    double limit = b->cfg.model.amplitude + b->cfg.phi_margin;
    if (fabs(phi) > limit) { /* a range the board declares is no licence */
        swim_outcome_fail(b->out, SWIM_STOP_SERVO_OUT_OF_RANGE, "a servo pulse of %.0f us at t = %.2f "
                        "s commands phi = %.1f deg, beyond the gait's %.1f deg and %.0f more",
                        us, t, phi * 180 / M_PI, b->cfg.model.amplitude * 180 / M_PI,
                        b->cfg.phi_margin * 180 / M_PI);
        return;
    }
    swim_servo_model_pulse(&b->servo, t, us * 1e-6, phi);
    b->last_pulse = t;
    b->pulses++;
    b->cmd_low = fmin(b->cmd_low, phi);
    b->cmd_high = fmax(b->cmd_high, phi);
    int centred = fabs(us - b->centre_us) < 1;
    if (!centred)
        b->centred_since = -1;
    else if (b->centred_since < 0)
        b->centred_since = t;
    follow_lobes(b, t, centred ? 0 : phi);
    swim_board_emit(b, SWIM_EVENT_PULSE, us, phi);
}

/* OC1A rises at each period's start: the pulse of this period has the
 * width OCR1A holds now, and ends that many timer counts later. */
void swim_board_on_oc1a(struct avr_irq_t *irq, uint32_t value, void *param)
{
    (void)irq;
    swim_board *b = param;
    if (!(value & 1))
        return;
    double t = swim_board_time(b);
    swim_board_swim_to(b, t);
    /* OCR1A as the timer takes it at the bottom, from the register itself */
    unsigned ocr = b->avr->data[OCR1AL_ADDR] | (unsigned)b->avr->data[OCR1AL_ADDR + 1] << 8;
    swim_servo_model_period(&b->servo, t);
    take_pulse(b, t, ocr * TIMER1_PRESCALE / SWIM_BOARD_HZ * 1e6);
    b->ticks++;
    if (b->busy > b->max_tick_cycles)
        b->max_tick_cycles = b->busy;
    if (b->busy > b->cycle_busiest)
        b->cycle_busiest = b->busy;
    b->busy = 0;
    if (b->listener.pulse)
        b->listener.pulse(b->listener.user, t);
}

/* The firmware starts a conversion: A0 reads the heading now (or what a
 * stuck sensor read). */
void swim_board_on_adc(struct avr_irq_t *irq, uint32_t value, void *param)
{
    (void)irq;
    (void)value;
    swim_board *b = param;
    swim_board_swim_to(b, swim_board_time(b));
    double st[SWIM_S_COUNT];
    swim_sim_state_si(&b->sim, st);
    b->true_low = fmin(b->true_low, st[SWIM_S_THETA]);
    b->true_high = fmax(b->true_high, st[SWIM_S_THETA]);
    double seen = st[SWIM_S_THETA] + b->sensor_error;
    /* the code a real ATmega328P converts, floor(1024 Vin / Vref), given
     * to simavr (which scales by 1023) as the middle of that code's step */
    double code = floor(512 + swim_wrap_angle(seen) / M_PI * 512);
    code = fmin(fmax(code, 0), 1023);
    b->adc_mv = (uint32_t)lround((code + 0.5) * 5000.0 / 1023.0);
    avr_raise_irq(b->adc0, b->sensor_stuck ? b->stuck_mv : b->adc_mv);
}

void swim_board_faults(swim_board *b, double t)
{
    const swim_faults *f = &b->cfg.faults;
    if (f->board_reset_at >= 0 && t >= f->board_reset_at && !b->reset_done) {
        b->reset_done = 1;
        avr_reset(b->avr); /* the reset pin: the program starts again, its RAM lost */
        avr_regbit_set(b->avr, b->avr->reset_flags.extrf);
    }
    if (f->servo_stuck_at >= 0 && t >= f->servo_stuck_at)
        b->servo.stuck = 1;
    if (f->sensor_stuck_at >= 0 && t >= f->sensor_stuck_at && !b->sensor_stuck) {
        b->sensor_stuck = 1;
        b->stuck_mv = b->adc_mv;
    }
}
