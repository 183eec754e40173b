/* The board in the loop as a plant: simavr, the sensor and the link
 * around the full model, advanced from one reported cycle to the next. */
#include "swim_sitl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <avr_adc.h>
#include <avr_timer.h>
#include <avr_uart.h>

#include "swim_avr.h"
#include "swim_geom.h"
#include "swim_link.h"
#include "swim_rng.h"
#include "swim_servo_model.h"
#include "swim_table_data.h"

#define AVR_HZ 16000000.0
#define TIMER1_PRESCALE 8.0
#define OCR1AL_ADDR 0x88    /* the ATmega328P's OCR1A, low byte then high */

void swim_sitl_config_default(swim_sitl_config *c)
{
    memset(c, 0, sizeof *c);
    c->max_rate = 5.8;
    c->centre_us = 1500;
    c->us_per_pi = 2000;
    c->min_us = 500;
    c->max_us = 2500;
    c->reference_interval = 0.1;
    c->silence = 1.0;
    c->frame_silence = 15.0;
}

/* The cycle the board reported last, until the loop takes it. */
typedef struct {
    int ready;
    swim_plant_cycle cycle;
} reported;

typedef struct {
    swim_sitl_config cfg;
    avr_t *avr;
    elf_firmware_t fw;
    avr_logger_p logger;        /* simavr's, restored when the board is freed */
    swim_sim sim;
    int sim_ready;
    swim_status st;             /* the model's */
    swim_servo_model servo;
    double last_pulse;          /* s: the last pulse the servo took */
    long ticks, pulses;
    /* the sensor and the link */
    avr_irq_t *adc0, *uart_in;
    swim_rng damage;
    double sensor_error;        /* rad: bias + this cycle's noise */
    swim_link_decoder rx;
    uint8_t seq;
    double last_frame;
    long frames_sent, frames_received, frames_rejected, board_rejected;
    /* the cycles the board reports */
    const swim_plant_guide *guide;
    int started, stopping;
    long k, polls;
    double cycle_t0, cycle_q0;
    reported pending;
    /* load: the cycles the CPU ran (not slept) in the current tick */
    unsigned long busy, max_tick_cycles;
    /* the reference: sent every few ticks from where the robot is, so that
     * the board has a fresh one at its cycle boundary */
    double ref_sent, cycle_ref;
    double ref_time;            /* s: when the last one was sent */
    double err_sum, err_sq;     /* of the board's cycle means */
    long err_n;
    double wall0, wall;         /* s of the wall's clock: at the start, and spent */
    char failure[200];
} board;

static double now(const board *b)
{
    return (double)b->avr->cycle / AVR_HZ;
}

static double wall_clock(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Swims the plant to t (the servo moving as the model says). */
static void advance_plant(board *b, double t)
{
    if (b->st == SWIM_OK)
        b->st = swim_servo_model_advance(&b->servo, &b->sim, t, &b->cfg.model.observer);
}

/* ---- the link ------------------------------------------------------------ */

static uint8_t damaged(board *b, uint8_t byte)
{
    if (b->cfg.link_corruption > 0 && swim_rng_uniform(&b->damage) < b->cfg.link_corruption)
        return (uint8_t)(byte ^ (1u << (swim_rng_next(&b->damage) % 8)));
    return byte;
}

static void send(board *b, uint8_t type, const uint8_t *payload, uint8_t len)
{
    swim_link_frame f = {type, b->seq++, len, {0}};
    if (len)
        memcpy(f.payload, payload, len);
    uint8_t bytes[SWIM_LINK_MAX_FRAME];
    uint8_t n = swim_link_encode(&f, bytes);
    for (uint8_t i = 0; i < n; i++)
        avr_raise_irq(b->uart_in, damaged(b, bytes[i]));
    b->frames_sent++;
}

static void send_reference(board *b, double ref)
{
    uint8_t p[2];
    swim_link_put16(p, (uint16_t)swim_table_angle_q15(ref));
    send(b, SWIM_LINK_REF, p, 2);
    b->ref_sent = ref;
    b->ref_time = now(b);
}

/* The reference from where the robot is now, as the course would give it
 * at a cycle starting here (the course itself moves on only at the cycle
 * boundaries the board reports); without one, the last one again. */
static void refresh_reference(board *b)
{
    double st[SWIM_S_COUNT], ref;
    swim_sim_state_si(&b->sim, st);
    const swim_plant_guide *g = b->guide;
    if (g && g->reference(g->user, st[SWIM_S_X], st[SWIM_S_Y], &ref))
        send_reference(b, ref);
    else
        send_reference(b, b->ref_sent);
}

/* A cycle ended: what it was, for the loop; the board's measurement error
 * against the true mean over the same cycle. */
static void on_cycle_frame(board *b, const swim_link_frame *f)
{
    double t = now(b);
    advance_plant(b, t);
    double st[SWIM_S_COUNT];
    swim_sim_state_si(&b->sim, st);
    double q = swim_sim_theta_integral(&b->sim);
    double mean = t > b->cycle_t0 ? (q - b->cycle_q0) / (t - b->cycle_t0) : st[SWIM_S_THETA];
    double measured = swim_table_angle_of_q15((int16_t)swim_link_get16(f->payload + 2));
    if (++b->k > 1) { /* the first cycle's mean starts before the board's */
        double e = swim_wrap_angle(measured - b->sensor_error - mean);
        b->err_sum += e;
        b->err_sq += e * e;
        b->err_n++;
    }
    swim_plant_cycle *c = &b->pending.cycle;
    c->t = t;
    c->x = st[SWIM_S_X];
    c->y = st[SWIM_S_Y];
    c->heading_meas = measured;
    /* the cycle was decided on the reference the board had at its start */
    c->heading_ref = b->cycle_ref;
    c->heading_true = mean;
    c->omega1 = swim_table_omega_of_q15((int16_t)swim_link_get16(f->payload + 4));
    c->omega2 = swim_table_omega_of_q15((int16_t)swim_link_get16(f->payload + 6));
    c->status = "firmware";
    b->pending.ready = 1;
    b->cycle_ref = b->ref_sent;
    b->board_rejected = swim_link_get16(f->payload + 8);
    b->cycle_t0 = t;
    b->cycle_q0 = q;
}

/* The frames received so far, up to a cycle's end (the rest wait). */
static void take_frames(board *b)
{
    swim_link_frame f;
    while (!b->pending.ready && !b->stopping && swim_link_pop(&b->rx, &f)) {
        b->last_frame = now(b);
        b->frames_received++;
        if (f.type == SWIM_LINK_CYCLE && f.len >= 10)
            on_cycle_frame(b, &f);
    }
    b->frames_rejected = b->rx.rejected;
}

/* ---- the board's pins ---------------------------------------------------- */

/* OC1A rises at each period's start: the pulse of this period has the
 * width OCR1A holds now, and ends that many timer counts later. */
static void on_oc1a(struct avr_irq_t *irq, uint32_t value, void *param)
{
    (void)irq;
    board *b = param;
    if (!(value & 1))
        return;
    double t = now(b);
    advance_plant(b, t);
    /* OCR1A as the timer takes it at the bottom, from the register itself */
    unsigned ocr = b->avr->data[OCR1AL_ADDR] | (unsigned)b->avr->data[OCR1AL_ADDR + 1] << 8;
    double us = ocr * TIMER1_PRESCALE / AVR_HZ * 1e6;
    swim_servo_model_period(&b->servo, t);
    if (us >= b->cfg.min_us && us <= b->cfg.max_us) {
        swim_servo_model_pulse(&b->servo, t, us * 1e-6,
                               (us - b->cfg.centre_us) / b->cfg.us_per_pi * M_PI);
        b->last_pulse = t;
        b->pulses++;
    }
    b->ticks++;
    if (b->busy > b->max_tick_cycles)
        b->max_tick_cycles = b->busy;
    b->busy = 0;
    /* the first pulse says the program runs and listens: the stream starts */
    if (!b->stopping && (b->ticks == 1 || t - b->ref_time >= b->cfg.reference_interval - 1e-6))
        refresh_reference(b);
}

/* The firmware starts a conversion: A0 reads the heading now. */
static void on_adc_start(struct avr_irq_t *irq, uint32_t value, void *param)
{
    (void)irq;
    (void)value;
    board *b = param;
    advance_plant(b, now(b));
    double st[SWIM_S_COUNT];
    swim_sim_state_si(&b->sim, st);
    double seen = st[SWIM_S_THETA] + b->sensor_error;
    /* the code a real ATmega328P converts, floor(1024 Vin / Vref), given
     * to simavr (which scales by 1023) as the middle of that code's step */
    double code = floor(512 + swim_wrap_angle(seen) / M_PI * 512);
    code = fmin(fmax(code, 0), 1023);
    avr_raise_irq(b->adc0, (uint32_t)lround((code + 0.5) * 5000.0 / 1023.0)); /* mV */
}

static void on_uart_byte(struct avr_irq_t *irq, uint32_t value, void *param)
{
    (void)irq;
    board *b = param;
    swim_link_push(&b->rx, damaged(b, (uint8_t)value));
    take_frames(b);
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

static swim_status load_board(board *b)
{
    if (elf_read_firmware(b->cfg.elf, &b->fw) != 0 ||
        !(b->avr = avr_make_mcu_by_name("atmega328p")) || avr_init(b->avr) != 0) {
        snprintf(b->failure, sizeof b->failure, "%s: not a program simavr can load", b->cfg.elf);
        return SWIM_ERR_IO;
    }
    avr_load_firmware(b->avr, &b->fw);
    b->avr->frequency = (uint32_t)AVR_HZ;
    b->avr->vcc = b->avr->avcc = b->avr->aref = 5000;
    b->avr->sleep = no_sleep;
    uint32_t flags = 0;
    avr_ioctl(b->avr, AVR_IOCTL_UART_GET_FLAGS('0'), &flags);
    flags &= ~(uint32_t)AVR_UART_FLAG_STDIO;
    avr_ioctl(b->avr, AVR_IOCTL_UART_SET_FLAGS('0'), &flags);
    avr_irq_register_notify(avr_io_getirq(b->avr, AVR_IOCTL_TIMER_GETIRQ('1'),
                                          TIMER_IRQ_OUT_COMP + 0),
                            on_oc1a, b);
    b->adc0 = avr_io_getirq(b->avr, AVR_IOCTL_ADC_GETIRQ, ADC_IRQ_ADC0);
    avr_irq_register_notify(avr_io_getirq(b->avr, AVR_IOCTL_ADC_GETIRQ, ADC_IRQ_OUT_TRIGGER),
                            on_adc_start, b);
    b->uart_in = avr_io_getirq(b->avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT);
    avr_irq_register_notify(avr_io_getirq(b->avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT),
                            on_uart_byte, b);
    return SWIM_OK;
}

static swim_status board_start(void *state, swim_pose start)
{
    board *b = state;
    b->wall0 = wall_clock();
    swim_status st = swim_sim_init(&b->sim, &b->cfg.model.robot, b->cfg.model.amplitude,
                                   &b->cfg.model.sim, start);
    b->sim_ready = 1; /* swim_sim_free is safe after a failed init */
    b->st = st;
    return st == SWIM_OK ? load_board(b) : st;
}

/* A board that stops pulsing or talking ends the run, not a hang. */
static int silent(board *b, double t)
{
    const char *what = NULL;
    if (t - b->last_pulse > b->cfg.silence)
        what = "no servo pulse";
    else if (t - b->last_frame > b->cfg.frame_silence)
        what = "no frame on the link";
    if (!what)
        return 0;
    snprintf(b->failure, sizeof b->failure, "the board has stopped: %s for %.3g s at "
             "t = %.2f s", what, t - (what[3] == 's' ? b->last_pulse : b->last_frame), t);
    return 1;
}

/* Runs the board until it reports a cycle; SWIM_ERR_IO when it crashes,
 * halts or goes silent (failure says which), or the model's status. */
static swim_status run_board(board *b)
{
    while (!b->pending.ready && b->st == SWIM_OK) {
        int running = b->avr->state == cpu_Running;
        avr_cycle_count_t c0 = b->avr->cycle;
        int state = avr_run(b->avr);
        /* a call that ran the SLEEP instruction also skipped the sleep */
        if (running)
            b->busy += state == cpu_Running ? (unsigned long)(b->avr->cycle - c0) : 1;
        if (state == cpu_Done || state == cpu_Crashed) {
            snprintf(b->failure, sizeof b->failure, "the program %s at t = %.2f s",
                     state == cpu_Crashed ? "crashed (an invalid instruction or address)"
                                          : "halted the board (it slept with interrupts off)",
                     now(b));
            return SWIM_ERR_IO;
        }
        if (++b->polls % 4096 == 0 && silent(b, now(b)))
            return SWIM_ERR_IO;
    }
    return b->st;
}

static swim_status board_advance(void *state, const swim_plant_command *cmd,
                                 swim_plant_cycle *out)
{
    board *b = state;
    b->sensor_error = cmd->sensor_bias + cmd->sensor_noise;
    b->guide = cmd->guide;
    if (!b->started) { /* the stream starts at the board's first pulse */
        b->started = 1;
        b->ref_sent = b->cycle_ref = cmd->heading_ref;
    } else {
        send_reference(b, cmd->heading_ref);
    }
    take_frames(b); /* a cycle reported with the last one */
    swim_status st = run_board(b);
    b->wall = wall_clock() - b->wall0;
    if (st != SWIM_OK)
        return st;
    *out = b->pending.cycle;
    b->pending.ready = 0;
    return SWIM_OK;
}

static double board_time(const void *state)
{
    return ((const board *)state)->servo.t;
}

static void board_stop(void *state)
{
    board *b = state;
    if (b->avr && !b->stopping)
        send(b, SWIM_LINK_STOP, NULL, 0);
    b->stopping = 1;
}

static void board_report(const void *state, swim_report *r)
{
    const board *b = state;
    swim_report_number(r, "firmware_cycles", b->avr ? (double)b->avr->cycle : 0);
    swim_report_number(r, "firmware_ticks", (double)b->ticks);
    swim_report_number(r, "firmware_pulses", (double)b->pulses);
    swim_report_number(r, "firmware_max_tick_cycles", (double)b->max_tick_cycles);
    swim_report_number(r, "firmware_tick_budget_cycles", (double)lround(b->servo.period * AVR_HZ));
    swim_report_number(r, "frames_sent", (double)b->frames_sent);
    swim_report_number(r, "frames_received", (double)b->frames_received);
    swim_report_number(r, "frames_rejected", (double)b->frames_rejected);
    swim_report_number(r, "board_frames_rejected", (double)b->board_rejected);
    double rms = b->err_n ? sqrt(b->err_sq / (double)b->err_n) : 0;
    swim_report_number(r, "firmware_mean_error_rms_deg", rms * 180 / M_PI);
    if (b->wall > 0)
        swim_report_number(r, "realtime_factor", b->servo.t / b->wall);
}

static const char *board_failure(const void *state, swim_stop_reason *reason)
{
    const board *b = state;
    *reason = SWIM_STOP_FAILED;
    return b->failure[0] ? b->failure : NULL;
}

static void board_free(void *state)
{
    board *b = state;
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
    swim_status st = swim_plant_create(&swim_plant_board, sizeof(board), out, &state);
    if (st != SWIM_OK)
        return st;
    board *b = state;
    b->cfg = *cfg;
    b->logger = avr_global_logger_get();
    avr_global_logger_set(swim_sitl_quiet);
    swim_servo_model_init(&b->servo, cfg->max_rate, cfg->max_us * 1e-6);
    swim_rng_seed(&b->damage, (uint64_t)cfg->seed ^ 0x6c696e6b64616d61ULL);
    swim_link_decoder_init(&b->rx);
    return SWIM_OK;
}
