/* The board in the loop as a plant: simavr, the sensor and the link
 * around the full model, advanced from one reported cycle to the next. */
#include "swim_board.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <avr_adc.h>
#include <avr_timer.h>
#include <avr_uart.h>

void swim_sitl_config_default(swim_sitl_config *c)
{
    memset(c, 0, sizeof *c);
    c->max_rate = 5.8;
    c->centre_us = 1500;
    c->us_per_pi = 2000;
    c->min_us = 500;
    c->max_us = 2500;
    c->phi_margin = 10 * M_PI / 180;
    c->reference_interval = 0.1;
    c->silence = 1.0;
    c->hello_wait = 30.0;
    c->link_silence = 3.0;
    c->frame_silence = 30.0;
    c->ask_after = 0.5;
    c->stop_wait = 1.0;
    swim_faults_default(&c->faults);
}

double swim_board_now(const swim_board *b)
{
    return (double)b->avr->cycle / SWIM_AVR_HZ;
}

static double wall_clock(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void swim_board_advance_plant(swim_board *b, double t)
{
    if (b->st == SWIM_OK)
        b->st = swim_servo_model_advance(&b->servo, &b->sim, t, &b->cfg.model.observer);
}

void swim_board_fail(swim_board *b, swim_stop_reason reason, const char *fmt, ...)
{
    if (b->failure[0])
        return; /* the first fault is the one that ended the run */
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(b->failure, sizeof b->failure, fmt, ap);
    va_end(ap);
    b->reason = reason;
    if (b->st == SWIM_OK)
        b->st = SWIM_ERR_IO;
}

void swim_board_event(swim_board *b, swim_plant_event_kind kind, double value, double value2)
{
    const swim_plant_events *e = &b->cfg.events;
    if (e->on_event) {
        swim_plant_event ev = {kind, b->avr ? swim_board_now(b) : 0, value, value2, NULL};
        e->on_event(e->user, &ev);
    }
}

void swim_board_warn(swim_board *b, const char *fmt, ...)
{
    char text[300];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    if (b->n_warnings < SWIM_BOARD_WARNINGS)
        snprintf(b->warning[b->n_warnings++], sizeof b->warning[0], "%s", text);
    const swim_plant_events *e = &b->cfg.events;
    if (e->on_event) {
        swim_plant_event ev = {SWIM_EVENT_WARNING, swim_board_now(b), 0, 0, text};
        e->on_event(e->user, &ev);
    }
}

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

/* ---- the run ------------------------------------------------------------- */

static swim_status load_board(swim_board *b)
{
    if (elf_read_firmware(b->cfg.elf, &b->fw) != 0 ||
        !(b->avr = avr_make_mcu_by_name("atmega328p")) || avr_init(b->avr) != 0) {
        snprintf(b->failure, sizeof b->failure, "%s: not a program simavr can load", b->cfg.elf);
        return SWIM_ERR_IO;
    }
    avr_load_firmware(b->avr, &b->fw);
    b->avr->frequency = (uint32_t)SWIM_AVR_HZ;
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
                            swim_board_uart_byte, b);
    return SWIM_OK;
}

static swim_status board_start(void *state, swim_pose start)
{
    swim_board *b = state;
    b->wall0 = wall_clock();
    swim_status st = swim_sim_init(&b->sim, &b->cfg.model.robot, b->cfg.model.amplitude,
                                   &b->cfg.model.sim, start);
    b->sim_ready = 1; /* swim_sim_free is safe after a failed init */
    b->st = st;
    b->true_low = b->true_high = b->theta0 = start.theta;
    return st == SWIM_OK ? load_board(b) : st;
}

/* A board that stops pulsing, or swims no cycle, or a link that stops
 * carrying, ends the run, not a hang; a board that has not said HELLO, or
 * has been quiet, is asked for one. */
static void watch_link(swim_board *b, double t)
{
    const swim_sitl_config *c = &b->cfg;
    double since = fmax(b->boundary_at, b->streaming_at);
    if (t - b->last_pulse > c->silence)
        swim_board_fail(b, SWIM_STOP_FAILED, "the board has stopped: no servo pulse for %.3g s "
                        "at t = %.2f s", t - b->last_pulse, t);
    else if (b->link.hellos && t - b->link.last_byte <= c->link_silence &&
             t - since > c->frame_silence)
        swim_board_fail(b, SWIM_STOP_FAILED, "the board swims no cycle: its pulses have shown "
                        "none for %.3g s at t = %.2f s", t - since, t);
    else
        swim_host_link_watch(&b->link, t, !b->stopping);
}

typedef enum { UNTIL_PULSE, UNTIL_CYCLE, UNTIL_REPORT, UNTIL_ACK, UNTIL_CENTRED } run_until;

/* Runs the board until what is awaited comes (or, for an ACK, until t_end);
 * SWIM_ERR_IO when it crashes, halts or a fault ends the run. */
static swim_status run_board(swim_board *b, run_until until, double t_end)
{
    for (;;) {
        if (b->st != SWIM_OK)
            return b->st;
        int late = swim_board_now(b) >= t_end;
        int reported = b->fresh && b->report.cycle == (uint16_t)b->pulse_cycles;
        if ((until == UNTIL_PULSE && b->pulses) || (until == UNTIL_CYCLE && b->boundary) ||
            (until == UNTIL_REPORT && (reported || late)) ||
            (until == UNTIL_ACK && (b->link.stop_acked || late)) ||
            (until == UNTIL_CENTRED && (b->centred_since >= 0 || late)))
            return SWIM_OK;
        int running = b->avr->state == cpu_Running;
        avr_cycle_count_t c0 = b->avr->cycle;
        int state = avr_run(b->avr);
        /* a call that ran the SLEEP instruction also skipped the sleep */
        if (running)
            b->busy += state == cpu_Running ? (unsigned long)(b->avr->cycle - c0) : 1;
        if (state == cpu_Done || state == cpu_Crashed) {
            swim_board_fail(b, SWIM_STOP_FAILED, "the program %s at t = %.2f s",
                            state == cpu_Crashed ? "crashed (an invalid instruction or address)"
                                                 : "halted the board (it slept with interrupts off)",
                            swim_board_now(b));
            return SWIM_ERR_IO;
        }
        if (++b->polls % 1024 == 0) {
            swim_board_faults(b, swim_board_now(b));
            if (until == UNTIL_PULSE || until == UNTIL_CYCLE)
                watch_link(b, swim_board_now(b));
        }
    }
}

static swim_status board_advance(void *state, const swim_plant_command *cmd,
                                 swim_plant_cycle *out)
{
    swim_board *b = state;
    b->sensor_error = cmd->sensor_bias + cmd->sensor_noise;
    b->guide = cmd->guide;
    swim_status st = SWIM_OK;
    if (!b->streaming) { /* the first pulse says the program runs: the stream starts */
        st = run_board(b, UNTIL_PULSE, 0);
        b->streaming = st == SWIM_OK;
        b->streaming_at = swim_board_now(b);
        b->cycle_ref = cmd->heading_ref;
    }
    if (st == SWIM_OK) {
        swim_board_send_reference(b, cmd->heading_ref);
        st = run_board(b, UNTIL_CYCLE, 0);
    }
    /* its report comes before the pulses show the cycle's end, as a rule:
     * a little longer is waited for, then the cycle stands as it was seen */
    if (st == SWIM_OK)
        st = run_board(b, UNTIL_REPORT, b->boundary_at + 2.5 * b->servo.period);
    if (st == SWIM_OK)
        swim_board_match_report(b);
    b->wall = wall_clock() - b->wall0;
    if (st != SWIM_OK || (st = b->st) != SWIM_OK)
        return st;
    *out = b->cycle;
    b->boundary = 0;
    return SWIM_OK;
}

static double board_time(const void *state)
{
    return ((const swim_board *)state)->servo.t;
}

/* STOP, repeated until the board acknowledges it, for stop_wait at most. */
static void board_stop(void *state)
{
    swim_board *b = state;
    if (!b->avr || b->stopping)
        return;
    b->stopping = 1;
    double t0 = swim_board_now(b), t_end = t0 + b->cfg.stop_wait;
    while (!b->link.stop_acked && b->st == SWIM_OK && swim_board_now(b) < t_end) {
        swim_host_link_send(&b->link, SWIM_LINK_STOP, NULL, 0);
        run_board(b, UNTIL_ACK, fmin(swim_board_now(b) + 0.1, t_end));
    }
    if (b->link.stop_acked && b->st == SWIM_OK) /* and the pulse that centres the servo */
        run_board(b, UNTIL_CENTRED, swim_board_now(b) + 0.1);
    b->servo_centred_at = b->centred_since;
    swim_host_link_verdict(&b->link);
}

static void board_report(const void *state, swim_report *r)
{
    const swim_board *b = state;
    swim_report_number(r, "firmware_cycles", b->avr ? (double)b->avr->cycle : 0);
    swim_report_number(r, "firmware_ticks", (double)b->ticks);
    swim_report_number(r, "firmware_pulses", (double)b->pulses);
    swim_report_number(r, "firmware_max_tick_cycles", (double)b->max_tick_cycles);
    double budget = (double)lround(b->servo.period * SWIM_AVR_HZ);
    swim_report_number(r, "firmware_tick_budget_cycles", budget);
    swim_report_number(r, "firmware_max_tick_load", budget > 0 ? b->max_tick_cycles / budget : 0);
    double rms = b->err_n ? sqrt(b->err_sq / (double)b->err_n) : 0;
    swim_report_number(r, "firmware_mean_error_rms_deg", rms * 180 / M_PI);
    swim_host_link_report(&b->link, r);
    swim_report_number(r, "board_restarts", b->link.restarts);
    swim_report_number(r, "stop_acknowledged", b->link.stop_acked);
    if (b->link.stop_acked)
        swim_report_number(r, "stop_acknowledged_s", b->link.stop_acked_at);
    if (b->servo_centred_at >= 0)
        swim_report_number(r, "servo_centred_s", b->servo_centred_at);
    if (b->n_warnings) {
        swim_report_begin(r, "warnings");
        static const char *const keys[SWIM_BOARD_WARNINGS] = {"1", "2", "3", "4", "5", "6"};
        for (int i = 0; i < b->n_warnings; i++)
            swim_report_text(r, keys[i], b->warning[i]);
        swim_report_end(r);
    }
    if (b->wall > 0)
        swim_report_number(r, "realtime_factor", b->servo.t / b->wall);
}

static const char *board_failure(const void *state, swim_stop_reason *reason)
{
    const swim_board *b = state;
    *reason = b->failure[0] ? b->reason : SWIM_STOP_FAILED;
    return b->failure[0] ? b->failure : NULL;
}

static void board_free(void *state)
{
    swim_board *b = state;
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

const swim_plant_type swim_plant_board = {
    .name = "board",
    .decides = 1,
    .start = board_start,
    .advance = board_advance,
    .time = board_time,
    .stop = board_stop,
    .report = board_report,
    .failure = board_failure,
    .free = board_free,
};

swim_status swim_sitl_new(const swim_sitl_config *cfg, swim_plant **out)
{
    void *state;
    swim_status st = swim_plant_create(&swim_plant_board, sizeof(swim_board), out, &state);
    if (st != SWIM_OK)
        return st;
    swim_board *b = state;
    b->cfg = *cfg;
    b->logger = avr_global_logger_get();
    avr_global_logger_set(swim_sitl_quiet);
    swim_servo_model_init(&b->servo, cfg->max_rate, cfg->max_us * 1e-6);
    swim_rng_seed(&b->damage, (uint64_t)cfg->seed ^ 0x6c696e6b64616d61ULL);
    swim_board_link_init(b);
    b->centre_us = cfg->centre_us;
    b->us_per_pi = cfg->us_per_pi;
    b->min_us = cfg->min_us;
    b->max_us = cfg->max_us;
    b->centred_since = b->servo_centred_at = b->cycle_t0 = -1;
    b->lobe_len[0] = b->lobe_len[1] = 1; /* until the first lobes are measured */
    b->cmd_low = INFINITY;
    b->cmd_high = -INFINITY;
    swim_watch_settings ws;
    swim_watch_settings_default(&ws, cfg->map, cfg->model.amplitude);
    swim_watch_init(&b->watch, &ws);
    return SWIM_OK;
}
