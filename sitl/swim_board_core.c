/* The board's core: simavr's ATmega328P with the program loaded, its pins
 * on the full model (swim_board_pins.c) and its UART on the wire
 * (swim_board_wire.c), run a step at a time. */
#include "swim_board_state.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <avr_adc.h>
#include <avr_timer.h>
#include <avr_uart.h>

static void no_sleep(avr_t *avr, avr_cycle_count_t cycles)
{
    (void)avr;
    (void)cycles; /* simulated time, not the wall's */
}

void swim_sitl_quiet(avr_t *avr, const int level, const char *format, va_list ap)
{
    (void)avr;
    (void)level;
    (void)format;
    (void)ap;
}

void swim_sitl_free_firmware(elf_firmware_t *fw)
{
    free(fw->flash);
    free(fw->eeprom);
    free(fw->fuse);
    free(fw->lockbits);
    for (uint32_t i = 0; fw->symbol && i < fw->symbolcount; i++)
        free(fw->symbol[i]);
    free(fw->symbol);
    memset(fw, 0, sizeof *fw);
}

static swim_status load_board(swim_board *b)
{
    if (elf_read_firmware(b->cfg.elf, &b->fw) != 0 ||
        !(b->avr = avr_make_mcu_by_name("atmega328p")) || avr_init(b->avr) != 0) {
        snprintf(b->out->failure, sizeof b->out->failure, "%s: not a program simavr can load",
                 b->cfg.elf);
        return SWIM_ERR_IO;
    }
    avr_load_firmware(b->avr, &b->fw);
    b->avr->frequency = (uint32_t)SWIM_BOARD_HZ;
    b->avr->vcc = b->avr->avcc = b->avr->aref = 5000;
    b->avr->sleep = no_sleep;
    uint32_t flags = 0;
    avr_ioctl(b->avr, AVR_IOCTL_UART_GET_FLAGS('0'), &flags);
    flags &= ~(uint32_t)AVR_UART_FLAG_STDIO;
    avr_ioctl(b->avr, AVR_IOCTL_UART_SET_FLAGS('0'), &flags);
    avr_irq_register_notify(avr_io_getirq(b->avr, AVR_IOCTL_TIMER_GETIRQ('1'),
                                          TIMER_IRQ_OUT_COMP + 0),
                            swim_board_on_oc1a, b);
    b->adc0 = avr_io_getirq(b->avr, AVR_IOCTL_ADC_GETIRQ, ADC_IRQ_ADC0);
    avr_irq_register_notify(avr_io_getirq(b->avr, AVR_IOCTL_ADC_GETIRQ, ADC_IRQ_OUT_TRIGGER),
                            swim_board_on_adc, b);
    b->uart_in = avr_io_getirq(b->avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT);
    avr_irq_register_notify(avr_io_getirq(b->avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT),
                            swim_board_on_uart, b);
    return SWIM_OK;
}

swim_status swim_board_power(swim_board *b, swim_pose start, int from_reset_pin)
{
    swim_status st = swim_sim_init(&b->sim, &b->cfg.model.robot, b->cfg.model.amplitude,
                                   &b->cfg.model.sim, start);
    b->sim_ready = 1; /* swim_sim_free is safe after a failed init */
    b->out->st = st;
    b->true_low = b->true_high = b->theta0 = start.theta;
    if (st == SWIM_OK)
        st = load_board(b);
    if (st == SWIM_OK && from_reset_pin)
        avr_regbit_set(b->avr, b->avr->reset_flags.extrf);
    return st;
}

void swim_board_reset(swim_board *b)
{
    avr_reset(b->avr); /* the reset pin: the program starts again, its RAM lost */
    avr_regbit_set(b->avr, b->avr->reset_flags.extrf);
}

swim_status swim_board_step(swim_board *b)
{
    int running = b->avr->state == cpu_Running;
    avr_cycle_count_t c0 = b->avr->cycle;
    int state = avr_run(b->avr);
    /* a call that ran the SLEEP instruction also skipped the sleep */
    if (running)
        b->busy += state == cpu_Running ? (unsigned long)(b->avr->cycle - c0) : 1;
    if (state == cpu_Done || state == cpu_Crashed) {
        swim_outcome_fail(b->out, SWIM_STOP_FAILED, "the program %s at t = %.2f s",
                          state == cpu_Crashed ? "crashed (an invalid instruction or address)"
                                               : "halted the board (it slept with interrupts "
                                                 "off)",
                          swim_board_time(b));
        return SWIM_ERR_IO;
    }
    if (++b->polls % 1024 == 0)
        swim_board_faults(b, swim_board_time(b));
    if (b->to_board.head != b->to_board.tail || b->to_host.head != b->to_host.tail)
        swim_board_wire_flush(b); /* a slow link's bytes, at their time */
    return b->out->st;
}

swim_board *swim_board_new(const swim_sitl_config *cfg, swim_plant_outcome *out,
                           const swim_board_listener *listener)
{
    swim_board *b = calloc(1, sizeof *b);
    if (!b)
        return NULL;
    b->cfg = *cfg;
    b->out = out;
    b->listener = *listener;
    b->logger = avr_global_logger_get();
    avr_global_logger_set(swim_sitl_quiet);
    double rate = cfg->faults.servo_max_rate > 0 ? cfg->faults.servo_max_rate : cfg->max_rate;
    swim_servo_model_init(&b->servo, rate, cfg->max_us * 1e-6);
    swim_rng_seed(&b->damage, (uint64_t)cfg->seed ^ 0x6c696e6b64616d61ULL);
    swim_link_pipe_init(&b->to_board, cfg->faults.link_delay, 0, cfg->faults.control_lost_at);
    swim_link_pipe_init(&b->to_host, cfg->faults.link_delay, cfg->faults.acks_lost, -1);
    b->centre_us = cfg->centre_us;
    b->us_per_pi = cfg->us_per_pi;
    b->min_us = cfg->min_us;
    b->max_us = cfg->max_us;
    b->centred_since = b->cycle_t0 = -1;
    b->sample_at = INFINITY;
    b->lobe_len[0] = b->lobe_len[1] = 1; /* until the first lobes are measured */
    b->cmd_low = INFINITY;
    b->cmd_high = -INFINITY;
    return b;
}

void swim_board_free(swim_board *b)
{
    if (!b)
        return;
    if (b->avr) {
        avr_terminate(b->avr);
        free(b->avr);
    }
    swim_sitl_free_firmware(&b->fw);
    if (b->sim_ready)
        swim_sim_free(&b->sim);
    avr_global_logger_set(b->logger);
    free(b);
}

/* ---- what the owner tells it, and asks ------------------------------------ */

void swim_board_send(swim_board *b, uint8_t byte)
{
    swim_board_wire_in(b, byte);
}

void swim_board_flush(swim_board *b)
{
    swim_board_wire_flush(b);
}

void swim_board_calibrate(swim_board *b, double centre_us, double us_per_pi, double min_us,
                          double max_us)
{
    b->centre_us = centre_us;
    b->us_per_pi = us_per_pi;
    b->min_us = min_us;
    b->max_us = max_us;
}

void swim_board_forget_cycle(swim_board *b)
{
    b->pulse_cycles = 0;
    b->cycle_t0 = -1;
    b->last_sign = 0;
}

void swim_board_set_sensor_error(swim_board *b, double error)
{
    b->sensor_error = error;
}

double swim_board_now(const swim_board *b)
{
    return swim_board_time(b);
}

void swim_board_advance_plant(swim_board *b, double t)
{
    swim_board_swim_to(b, b->avr ? fmin(t, swim_board_time(b)) : t);
}

void swim_board_pose(const swim_board *b, double *x, double *y, double *theta)
{
    double st[SWIM_S_COUNT];
    swim_sim_state_si(&b->sim, st);
    *x = st[SWIM_S_X];
    *y = st[SWIM_S_Y];
    *theta = st[SWIM_S_THETA];
}

void swim_board_sample_at(swim_board *b, double t)
{
    b->sample_at = t;
}

double swim_board_phi(const swim_board *b)
{
    return b->servo.phi;
}

swim_board_figures swim_board_figures_of(const swim_board *b)
{
    return (swim_board_figures){
        .powered = b->avr != NULL,
        .now = b->avr ? swim_board_time(b) : 0,
        .avr_cycles = b->avr ? (unsigned long long)b->avr->cycle : 0,
        .last_pulse = b->last_pulse,
        .centred_since = b->centred_since,
        .boundary_at = b->boundary_at,
        .servo_t = b->servo.t,
        .servo_period = b->servo.period,
        .ticks = b->ticks,
        .pulses = b->pulses,
        .cycles = b->pulse_cycles,
        .max_tick_cycles = b->max_tick_cycles,
    };
}

void swim_board_event(swim_board *b, swim_plant_event_kind kind, double value, double value2)
{
    swim_board_emit(b, kind, value, value2);
}
