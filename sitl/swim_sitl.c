/* The board in the loop: simavr, the servo, the sensor and the link
 * around the full model. */
#include "swim_sitl.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <avr_adc.h>
#include <avr_timer.h>
#include <avr_uart.h>
#include <sim_avr.h>
#include <sim_elf.h>

#include "swim_fw.h"
#include "swim_geom.h"
#include "swim_link.h"

#define AVR_HZ 16000000.0
#define TIMER1_PRESCALE 8.0
#define OCR1AL_ADDR 0x88    /* the ATmega328P's OCR1A, low byte then high */
#define TINY 1e-9           /* s: shorter moves are not integrated (1/16 of a cycle) */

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

typedef struct {
    const swim_sitl_config *cfg;
    const swim_course *course;
    swim_sitl_result *out;
    avr_t *avr;
    elf_firmware_t fw;
    swim_sim sim;
    swim_status st;             /* the model's, or IO for a silent board */
    int done;                   /* the run has ended */
    /* the servo */
    double t_plant;             /* s: the plant is swum up to here */
    double phi, target;         /* rad: the servo now, and its command */
    double speed;               /* rad/s: its speed towards the command */
    double period;              /* s: between the last two pulses */
    double fall_at;             /* s: when the current pulse ends, < 0: none pending */
    double fall_target;
    double fall_width;          /* s: of the current pulse */
    double last_pulse;          /* s: the last pulse the servo took */
    double last_period;         /* s: the last period's start */
    /* the sensor and the link */
    avr_irq_t *adc0, *uart_in;
    swim_rng rng;
    double sensor_error;        /* rad: bias + this cycle's noise */
    swim_link_decoder rx;
    uint8_t seq;
    double last_frame;
    /* the cycles the board reports */
    int k, target_wp, finished, hold_left;
    double cycle_t0, cycle_q0, last_measured;
    swim_goal goal;
    swim_loop_tally tally;
    swim_loop_progress progress;
    /* load: the cycles the CPU ran (not slept) in the current tick */
    unsigned long busy;
    /* the reference: sent every few ticks from where the robot is, so that
     * the board has a fresh one at its cycle boundary */
    double ref_sent, cycle_ref;
    double ref_time;            /* s: when the last one was sent */
    double err_sum, err_sq;     /* of the board's cycle means */
    long err_n;
} sitl;

static double now(const sitl *s)
{
    return (double)s->avr->cycle / AVR_HZ;
}

/* Swims the plant to t, the servo moving to its command at its rate and
 * holding there; a pulse that ends on the way changes the command. */
static void advance(sitl *s, double t)
{
    while (s->st == SWIM_OK && s->t_plant < t) {
        double until = t;
        if (s->fall_at >= 0 && s->fall_at <= t)
            until = fmax(s->fall_at, s->t_plant);
        double gap = s->target - s->phi, rate = s->speed;
        double reach = s->t_plant + fabs(gap) / rate, end = fmin(until, reach);
        double r = gap > 0 ? rate : -rate;
        if (end > s->t_plant + TINY) {
            s->st = swim_sim_follow(&s->sim, end, s->phi, r, &s->cfg->loop.observer);
            s->phi = end >= reach ? s->target : s->phi + r * (end - s->t_plant);
            s->t_plant = end;
        } else if (end >= reach) { /* there already, to round-off */
            s->phi = s->target;
        }
        if (s->st == SWIM_OK && until > s->t_plant + TINY) { /* on the command: hold */
            s->st = swim_sim_follow(&s->sim, until, s->phi, 0, &s->cfg->loop.observer);
            s->t_plant = until;
        } else if (until > s->t_plant) {
            s->t_plant = until; /* a sliver below the integrator's resolution */
        }
        if (s->fall_at >= 0 && s->fall_at <= s->t_plant) {
            /* the servo goes to the new command so as to be there when the
             * longest next pulse would end, at its rate limit at most: a
             * servo in steady motion never stops between two pulses (a
             * stop would reverse the outer body, and flip the flaps, on a
             * robot whose inner body carries most of the inertia) */
            s->target = s->fall_target;
            double to_next = s->period + s->cfg->max_us * 1e-6 - s->fall_width;
            s->speed = fmin(fabs(s->target - s->phi) / to_next, s->cfg->max_rate);
            if (!(s->speed > 0))
                s->speed = s->cfg->max_rate;
            s->fall_at = -1;
        }
    }
}

/* ---- the board's pins ------------------------------------------------- */

static void refresh_reference(sitl *s);

/* OC1A rises at each period's start: the pulse of this period has the
 * width OCR1A holds now, and ends that many timer counts later. */
static void on_oc1a(struct avr_irq_t *irq, uint32_t value, void *param)
{
    (void)irq;
    sitl *s = param;
    if (!(value & 1))
        return;
    double t = now(s);
    advance(s, t);
    /* OCR1A as the timer takes it at the bottom, from the register itself */
    unsigned ocr = s->avr->data[OCR1AL_ADDR] | (unsigned)s->avr->data[OCR1AL_ADDR + 1] << 8;
    double us = ocr * TIMER1_PRESCALE / AVR_HZ * 1e6;
    if (s->last_period > 0 && t - s->last_period < 0.1)
        s->period = t - s->last_period;
    s->last_period = t;
    if (us >= s->cfg->min_us && us <= s->cfg->max_us) {
        s->fall_at = t + us * 1e-6;
        s->fall_width = us * 1e-6;
        s->fall_target = (us - s->cfg->centre_us) / s->cfg->us_per_pi * M_PI;
        s->last_pulse = t;
        s->out->pulses++;
    }
    s->out->ticks++;
    if (s->busy > s->out->max_tick_cycles)
        s->out->max_tick_cycles = s->busy;
    s->busy = 0;
    /* the first pulse says the program runs and listens: the stream starts */
    if (!s->done && (s->out->ticks == 1 ||
                     t - s->ref_time >= s->cfg->reference_interval - 1e-6))
        refresh_reference(s);
}

/* The firmware starts a conversion: A0 reads the heading now. */
static void on_adc_start(struct avr_irq_t *irq, uint32_t value, void *param)
{
    (void)irq;
    (void)value;
    sitl *s = param;
    advance(s, now(s));
    double st[SWIM_S_COUNT];
    swim_sim_state_si(&s->sim, st);
    double seen = st[SWIM_S_THETA] + s->sensor_error;
    /* the code a real ATmega328P converts, floor(1024 Vin / Vref), given
     * to simavr (which scales by 1023) as the middle of that code's step */
    double code = floor(512 + swim_wrap_angle(seen) / M_PI * 512);
    code = fmin(fmax(code, 0), 1023);
    avr_raise_irq(s->adc0, (uint32_t)lround((code + 0.5) * 5000.0 / 1023.0)); /* mV */
}

/* The sensor's error over the board's next cycle. */
static void draw_sensor_error(sitl *s)
{
    const swim_loop_settings *set = &s->cfg->loop.set;
    s->sensor_error = set->heading_bias +
                      (set->heading_noise > 0 ? set->heading_noise * swim_rng_gaussian(&s->rng) : 0);
}

static uint8_t damaged(sitl *s, uint8_t byte)
{
    if (s->cfg->link_corruption > 0 && swim_rng_uniform(&s->rng) < s->cfg->link_corruption)
        return (uint8_t)(byte ^ (1u << (swim_rng_next(&s->rng) % 8)));
    return byte;
}

static void send(sitl *s, uint8_t type, const uint8_t *payload, uint8_t len)
{
    swim_link_frame f = {type, s->seq++, len, {0}};
    if (len)
        memcpy(f.payload, payload, len);
    uint8_t b[SWIM_LINK_MAX_FRAME];
    uint8_t n = swim_link_encode(&f, b);
    for (uint8_t i = 0; i < n; i++)
        avr_raise_irq(s->uart_in, damaged(s, b[i]));
    s->out->frames_sent++;
}

static void send_reference(sitl *s, double ref)
{
    uint8_t p[2];
    int16_t q = (int16_t)lround(swim_wrap_angle(ref) / M_PI * 32768.0);
    swim_link_put16(p, (uint16_t)q);
    send(s, SWIM_LINK_REF, p, 2);
    s->ref_sent = ref;
    s->ref_time = now(s);
}

/* ---- the cycles the board reports --------------------------------------- */

static double q15_rad(int16_t q)
{
    return q / 32768.0 * M_PI;
}

static double q15_omega(int16_t q)
{
    return q / 32768.0 * SWIM_FW_OMEGA_SCALE;
}

/* The course's next goal from where the robot is; 1 once it is done. */
static int next_goal(sitl *s, double x, double y, double heading)
{
    swim_goal g;
    if (s->finished)
        return 1;
    if (s->course->next(s->course->user, x, y, heading, &g, &s->target_wp)) {
        s->finished = 1;
        s->out->loop.completed = 1;
        return 1;
    }
    s->goal = g;
    return 0;
}

/* The reference from where the robot is now, as the course would give it
 * at a cycle starting here (the course itself moves on only at the cycle
 * boundaries the board reports); without a peek, the last one again. */
static void refresh_reference(sitl *s)
{
    double st[SWIM_S_COUNT];
    swim_sim_state_si(&s->sim, st);
    swim_goal g;
    int target;
    if (!s->finished && s->course->peek &&
        !s->course->peek(s->course->user, st[SWIM_S_X], st[SWIM_S_Y], s->last_measured, &g,
                         &target))
        send_reference(s, g.heading_ref);
    else
        send_reference(s, s->ref_sent);
}

static void end_run(sitl *s, swim_stop_reason why)
{
    s->out->loop.stop = why;
    s->done = 1;
}

/* A cycle ended: the row of the cycle just swum, the checks of every
 * loop, and the reference of the next cycle. */
static void on_cycle_frame(sitl *s, const swim_link_frame *f)
{
    double t = now(s);
    advance(s, t);
    double st[SWIM_S_COUNT];
    swim_sim_state_si(&s->sim, st);
    double q = swim_sim_theta_integral(&s->sim);
    double mean = t > s->cycle_t0 ? (q - s->cycle_q0) / (t - s->cycle_t0) : st[SWIM_S_THETA];
    double measured = q15_rad((int16_t)swim_link_get16(f->payload + 2));
    int holding = s->finished;
    swim_loop_cycle rec;
    memset(&rec, 0, sizeof rec);
    rec.k = s->k++;
    rec.t = t;
    rec.x = st[SWIM_S_X];
    rec.y = st[SWIM_S_Y];
    rec.heading_meas = measured;
    if (s->k > 1) { /* the first cycle's mean starts before the board's */
        double e = swim_wrap_angle(measured - s->sensor_error - mean);
        s->err_sum += e;
        s->err_sq += e * e;
        s->err_n++;
    }
    /* the cycle was decided on the reference the board had at its start */
    rec.heading_ref = s->cycle_ref;
    rec.heading_true = mean;
    rec.heading_err = swim_wrap_angle(s->cycle_ref - mean);
    rec.cross = swim_cross_track(&s->goal.leg, rec.x, rec.y);
    s->cycle_ref = s->ref_sent;
    s->last_measured = measured;
    rec.omega1 = q15_omega((int16_t)swim_link_get16(f->payload + 4));
    rec.omega2 = q15_omega((int16_t)swim_link_get16(f->payload + 6));
    rec.target = s->target_wp;
    rec.status = holding ? "hold" : "firmware";
    s->out->board_rejected = swim_link_get16(f->payload + 8);
    s->cycle_t0 = t;
    s->cycle_q0 = q;
    draw_sensor_error(s);
    if (!holding)
        swim_loop_tally_cycle(&s->tally, &rec, &s->out->loop);
    if (s->cfg->loop.on_cycle && s->cfg->loop.on_cycle(s->cfg->loop.user, &rec)) {
        s->st = SWIM_ERR_STOPPED;
        end_run(s, SWIM_STOP_FAILED);
        return;
    }
    const swim_loop_settings *set = &s->cfg->loop.set;
    if (next_goal(s, rec.x, rec.y, measured) && s->hold_left-- <= 0) {
        send(s, SWIM_LINK_STOP, NULL, 0);
        end_run(s, SWIM_STOP_COMPLETED);
    } else if (t >= set->max_time) {
        end_run(s, SWIM_STOP_MAX_TIME);
    } else if (!s->finished &&
               swim_loop_stalled(&s->progress, set, &s->goal, s->target_wp, t, &s->out->loop)) {
        end_run(s, SWIM_STOP_NO_PROGRESS);
    } else {
        send_reference(s, s->goal.heading_ref);
    }
}

static void on_uart_byte(struct avr_irq_t *irq, uint32_t value, void *param)
{
    (void)irq;
    sitl *s = param;
    swim_link_push(&s->rx, damaged(s, (uint8_t)value));
    swim_link_frame f;
    while (!s->done && swim_link_pop(&s->rx, &f)) {
        s->last_frame = now(s);
        s->out->frames_received++;
        if (f.type == SWIM_LINK_CYCLE && f.len >= 10)
            on_cycle_frame(s, &f);
    }
    s->out->frames_rejected = s->rx.rejected;
}

static void no_sleep(avr_t *avr, avr_cycle_count_t cycles)
{
    (void)avr;
    (void)cycles; /* simulated time, not the wall's */
}

static void quiet(avr_t *avr, const int level, const char *format, va_list ap)
{
    (void)avr;
    (void)level;
    (void)format;
    (void)ap;
}

/* ---- the run ---------------------------------------------------------------- */

#define ATMEGA328P_FLASH 32768u
#define EM_AVR_MACHINE 83

/* The ELF header's fields that say what the file is, read by hand: simavr's
 * loader takes any file and would run an empty flash. */
swim_status swim_sitl_check_program(const char *path, char *why, size_t why_size)
{
    FILE *f = fopen(path, "rb");
    if (!f) {
        snprintf(why, why_size, "%s: %s", path, strerror(errno));
        return SWIM_ERR_IO;
    }
    unsigned char h[52];
    size_t got = fread(h, 1, sizeof h, f);
    fclose(f);
    if (got < sizeof h || memcmp(h, "\177ELF", 4) != 0) {
        snprintf(why, why_size, "%s: not an ELF file (build the program with make firmware)",
                 path);
        return SWIM_ERR_INVALID;
    }
    unsigned machine = h[18] | (unsigned)h[19] << 8, type = h[16] | (unsigned)h[17] << 8;
    if (h[4] != 1 || h[5] != 1 || machine != EM_AVR_MACHINE || type != 2) {
        snprintf(why, why_size, "%s: an ELF file, but not an AVR program (class %u, machine %u, "
                 "type %u; the ATmega328P's is class 1, machine 83, type 2)", path, h[4],
                 machine, type);
        return SWIM_ERR_INVALID;
    }
    elf_firmware_t fw;
    memset(&fw, 0, sizeof fw);
    avr_global_logger_set(quiet);
    int bad = elf_read_firmware(path, &fw) != 0;
    uint32_t size = fw.flashsize;
    free(fw.flash);
    free(fw.eeprom);
    free(fw.fuse);
    free(fw.lockbits);
    for (uint32_t i = 0; fw.symbol && i < fw.symbolcount; i++)
        free(fw.symbol[i]);
    free(fw.symbol);
    if (bad || size == 0 || size > ATMEGA328P_FLASH) {
        snprintf(why, why_size, "%s: an AVR program with %u bytes of flash (the ATmega328P has "
                 "1 to %u)", path, (unsigned)size, ATMEGA328P_FLASH);
        return SWIM_ERR_INVALID;
    }
    return SWIM_OK;
}

static swim_status load_board(sitl *s)
{
    avr_global_logger_set(quiet);
    if (elf_read_firmware(s->cfg->elf, &s->fw) != 0 ||
        !(s->avr = avr_make_mcu_by_name("atmega328p")) || avr_init(s->avr) != 0) {
        snprintf(s->out->failure, sizeof s->out->failure, "%s: not a program simavr can load",
                 s->cfg->elf);
        return SWIM_ERR_IO;
    }
    avr_load_firmware(s->avr, &s->fw);
    s->avr->frequency = (uint32_t)AVR_HZ;
    s->avr->vcc = s->avr->avcc = s->avr->aref = 5000;
    s->avr->sleep = no_sleep;
    uint32_t flags = 0;
    avr_ioctl(s->avr, AVR_IOCTL_UART_GET_FLAGS('0'), &flags);
    flags &= ~(uint32_t)AVR_UART_FLAG_STDIO;
    avr_ioctl(s->avr, AVR_IOCTL_UART_SET_FLAGS('0'), &flags);
    avr_irq_register_notify(avr_io_getirq(s->avr, AVR_IOCTL_TIMER_GETIRQ('1'),
                                          TIMER_IRQ_OUT_COMP + 0),
                            on_oc1a, s);
    s->adc0 = avr_io_getirq(s->avr, AVR_IOCTL_ADC_GETIRQ, ADC_IRQ_ADC0);
    avr_irq_register_notify(avr_io_getirq(s->avr, AVR_IOCTL_ADC_GETIRQ, ADC_IRQ_OUT_TRIGGER),
                            on_adc_start, s);
    s->uart_in = avr_io_getirq(s->avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_INPUT);
    avr_irq_register_notify(avr_io_getirq(s->avr, AVR_IOCTL_UART_GETIRQ('0'), UART_IRQ_OUTPUT),
                            on_uart_byte, s);
    return SWIM_OK;
}

/* A board that stops pulsing or talking ends the run, not a hang. */
static int silent(sitl *s, double t)
{
    const char *what = NULL;
    if (t - s->last_pulse > s->cfg->silence)
        what = "no servo pulse";
    else if (t - s->last_frame > s->cfg->frame_silence)
        what = "no frame on the link";
    if (!what)
        return 0;
    snprintf(s->out->failure, sizeof s->out->failure, "the board has stopped: %s for %.3g s at "
             "t = %.2f s", what, t - (what[3] == 's' ? s->last_pulse : s->last_frame), t);
    return 1;
}

swim_status swim_sitl_run(const swim_sitl_config *cfg, const swim_course *course,
                          swim_sitl_result *out)
{
    static sitl zero;
    sitl *s = malloc(sizeof *s);
    if (!s)
        return SWIM_ERR_NOMEM;
    *s = zero;
    memset(out, 0, sizeof *out);
    s->cfg = cfg;
    s->course = course;
    s->out = out;
    s->fall_at = -1;
    s->period = 0.02;
    s->speed = cfg->max_rate;
    s->hold_left = cfg->loop.set.hold_cycles;
    s->progress = (swim_loop_progress){-1, INFINITY, 0};
    out->loop.stop = SWIM_STOP_FAILED;
    swim_rng_seed(&s->rng, (uint64_t)cfg->loop.set.seed);
    swim_link_decoder_init(&s->rx);
    draw_sensor_error(s);
    struct timespec w0, w1;
    clock_gettime(CLOCK_MONOTONIC, &w0);
    swim_status st = swim_sim_init(&s->sim, &cfg->loop.plant, cfg->loop.amplitude, &cfg->loop.sim,
                                   cfg->loop.start);
    s->st = st;
    if (st == SWIM_OK && (st = load_board(s)) == SWIM_OK) {
        next_goal(s, cfg->loop.start.x, cfg->loop.start.y, cfg->loop.start.theta);
        s->last_measured = cfg->loop.start.theta;
        s->ref_sent = s->cycle_ref = s->goal.heading_ref;
        long n = 0;
        while (!s->done && s->st == SWIM_OK) {
            int running = s->avr->state == cpu_Running;
            avr_cycle_count_t c0 = s->avr->cycle;
            int state = avr_run(s->avr);
            /* a call that ran the SLEEP instruction also skipped the sleep */
            if (running)
                s->busy += state == cpu_Running ? (unsigned long)(s->avr->cycle - c0) : 1;
            if (state == cpu_Done || state == cpu_Crashed) {
                snprintf(out->failure, sizeof out->failure, "the program %s at t = %.2f s",
                         state == cpu_Crashed ? "crashed (an invalid instruction or address)"
                                              : "halted the board (it slept with interrupts off)",
                         now(s));
                st = SWIM_ERR_IO;
                break;
            }
            if (++n % 4096 == 0 && silent(s, now(s))) {
                st = SWIM_ERR_IO;
                break;
            }
        }
        if (st == SWIM_OK)
            st = s->st;
        if (st == SWIM_ERR_STOPPED || (st != SWIM_OK && st != SWIM_ERR_IO))
            out->loop.stop = SWIM_STOP_FAILED;
        out->avr_cycles = s->avr->cycle;
        out->tick_cycles = (unsigned long)lround(s->period * AVR_HZ);
    }
    if (st != SWIM_OK)
        out->loop.stop = SWIM_STOP_FAILED;
    out->loop.status = st;
    out->loop.time = s->t_plant;
    out->loop.target = s->target_wp;
    out->loop.distance = s->finished ? NAN : s->goal.distance;
    swim_loop_tally_finish(&s->tally, &out->loop);
    if (s->err_n) {
        out->mean_error_bias = s->err_sum / (double)s->err_n;
        out->mean_error_rms = sqrt(s->err_sq / (double)s->err_n);
    }
    clock_gettime(CLOCK_MONOTONIC, &w1);
    out->wall_s = (double)(w1.tv_sec - w0.tv_sec) + 1e-9 * (double)(w1.tv_nsec - w0.tv_nsec);
    if (s->avr) {
        avr_terminate(s->avr);
        free(s->avr);
    }
    free(s->fw.flash);
    free(s->fw.eeprom);
    free(s->fw.fuse);
    free(s->fw.lockbits);
    for (uint32_t i = 0; s->fw.symbol && i < s->fw.symbolcount; i++)
        free(s->fw.symbol[i]);
    free(s->fw.symbol);
    swim_sim_free(&s->sim);
    free(s);
    return st;
}
