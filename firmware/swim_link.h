/* The host link, version 4: small frames over a serial line, one encoder
 * and decoder for both ends (freestanding C99: the board and the host
 * compile this same file). firmware/README.md documents the bytes.
 *
 *   0xA5  type  seq  len  payload[len]  crc_hi  crc_lo
 *
 * crc: CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF) over type, seq, len
 * and the payload. seq counts the frames a sender has sent (mod 256); a
 * frame with the seq of the last one accepted of its type is a repeat and
 * is dropped (counted), but for a HELLO, which a board that restarts sends
 * first, its seq begun again. The decoder keeps the bytes received in a ring
 * (pushed one at a time, from an interrupt on the board) and parses frames
 * in place: a frame that fails its check (a corrupted byte, a truncated
 * frame followed by the next one) is rejected and counted, and the search
 * goes on from the byte after its start byte, so that a damaged frame
 * costs only itself.
 *
 * The payloads are little-endian; angles are q15 fractions of pi, gait
 * frequencies q15 fractions of 8 rad/s (SWIM_FW_OMEGA_SCALE). Each has a
 * struct and a pack/unpack pair here, so both ends read the same bytes the
 * same way. */
#ifndef SWIM_LINK_H
#define SWIM_LINK_H

#include <stdint.h>

#define SWIM_LINK_VERSION 4
#define SWIM_LINK_START 0xA5
#define SWIM_LINK_MAX_PAYLOAD 28
#define SWIM_LINK_MAX_FRAME (SWIM_LINK_MAX_PAYLOAD + 6)

enum {
    SWIM_LINK_REF = 1,   /* host -> board: int16 reference heading; the board's table decides */
    SWIM_LINK_STOP = 2,  /* host -> board: centre the servo and stop; answered by ACK */
    SWIM_LINK_CYCLE = 3, /* board -> host, at the end of each cycle: swim_link_cycle */
    SWIM_LINK_HELLO = 4, /* board -> host at boot and when asked: swim_link_hello;
                            host -> board, empty: the asking */
    SWIM_LINK_GAIT = 5,  /* host -> board: int16 omega1, omega2, and uint8 when (optional):
                            SWIM_LINK_GAIT_NEXT (or none), the cycle that starts at the next
                            boundary; SWIM_LINK_GAIT_NOW, the cycle running, if it is in its
                            first grace_ticks (else the next) */
    SWIM_LINK_ACK = 6,   /* board -> host: uint8 type, uint8 seq of the frame it acknowledges */
    SWIM_LINK_STATUS = 7,/* board -> host while it is idle (as it stops, then every second):
                            swim_link_status, so that a host tells "stopped" from "dead" */
    SWIM_LINK_KEEP = 8,  /* host -> board, empty: the host is in control; like GAIT and REF it
                            holds off the board's link timeout (nothing else does) */
    SWIM_LINK_TYPES = 9
};

typedef struct {
    uint8_t type, seq, len;
    uint8_t payload[SWIM_LINK_MAX_PAYLOAD];
} swim_link_frame;

uint16_t swim_link_crc(const uint8_t *p, uint8_t n);
/* The frame's bytes into out (SWIM_LINK_MAX_FRAME at least); their count. */
uint8_t swim_link_encode(const swim_link_frame *f, uint8_t *out);

#define SWIM_LINK_RING 128 /* a power of two above twice SWIM_LINK_MAX_FRAME */

typedef struct {
    volatile uint8_t ring[SWIM_LINK_RING];
    volatile uint8_t head, tail;      /* pop reads at head, push writes at tail */
    uint8_t have_seq[SWIM_LINK_TYPES];
    uint8_t last_seq[SWIM_LINK_TYPES];
    uint16_t accepted, rejected, repeats, overruns;
} swim_link_decoder;

void swim_link_decoder_init(swim_link_decoder *d);
/* Forgets the last seq of every type (the sender restarted: its seq began
 * again), keeping the bytes and the counts. */
void swim_link_forget(swim_link_decoder *d);
/* One byte received (an interrupt may call it); dropped and counted when
 * the ring is full. */
void swim_link_push(swim_link_decoder *d, uint8_t byte);
/* The next new, checked frame from the bytes received: 1 and *out, or 0
 * when none is complete yet. */
uint8_t swim_link_pop(swim_link_decoder *d, swim_link_frame *out);

/* Little-endian 16-bit fields of a payload. */
void swim_link_put16(uint8_t *p, uint16_t v);
uint16_t swim_link_get16(const uint8_t *p);

/* ---- the payloads ------------------------------------------------------- */

/* Why the board last started, as its MCUSR said (bits may combine). */
enum {
    SWIM_LINK_RESET_POWER = 1,      /* power-on */
    SWIM_LINK_RESET_EXTERNAL = 2,   /* the reset pin: a button, or the USB port opening */
    SWIM_LINK_RESET_BROWNOUT = 4,   /* the supply sagged (a servo drawing it down) */
    SWIM_LINK_RESET_WATCHDOG = 8    /* the program stopped resetting the watchdog */
};

/* HELLO flags */
enum {
    SWIM_LINK_HELLO_AUTOSTART = 1,  /* swims by itself after power-up, without a host */
    SWIM_LINK_HELLO_ANSWER = 2      /* answers the host's asking (not a boot) */
};

typedef struct {
    uint8_t version;        /* SWIM_LINK_VERSION */
    uint8_t reset_cause;    /* SWIM_LINK_RESET_* */
    uint8_t tick_hz;        /* servo updates a second */
    uint8_t flags;          /* SWIM_LINK_HELLO_* */
    uint16_t centre_us, us_per_pi;  /* the servo's calibration: pulse at phi = 0, and per pi */
    uint16_t min_us, max_us;        /* the pulses it clamps to */
    uint16_t link_timeout_ms;       /* without a valid frame for this long it stops */
    uint8_t identity[8];    /* the table's fingerprint and its robot's (README) */
    uint8_t grace_ticks;    /* ticks into a cycle a GAIT for it (NOW) is still taken */
    int16_t amplitude;      /* the gait's A, q15 of pi: with the CYCLEs, the host replays
                             * every pulse (swim_servo_record.h) */
} swim_link_hello;

#define SWIM_LINK_HELLO_LEN 25

/* A GAIT's when. */
enum { SWIM_LINK_GAIT_NEXT = 0, SWIM_LINK_GAIT_NOW = 1 };

/* The board's modes, in a CYCLE. */
enum { SWIM_LINK_MODE_IDLE = 0, SWIM_LINK_MODE_REFERENCE = 1, SWIM_LINK_MODE_GAIT = 2 };

typedef struct {
    uint16_t cycle;         /* cycles ended since boot */
    int16_t mean;           /* the cycle's mean heading */
    int16_t low, high;      /* its samples' least and greatest, as differences wrap */
    int16_t omega1, omega2; /* the gait it swam */
    uint16_t accepted, rejected, repeats, overruns; /* its decoder's counts so far */
    uint8_t late;           /* cycles that began with no new GAIT in gait mode (mod 256) */
    uint8_t mode;           /* SWIM_LINK_MODE_* of the cycle */
    /* what the servo was told: the tick of the cycle from which it swam
     * omega1, omega2 (a GAIT NOW in its grace; 0 when it began with them)
     * and the gait it began with, so that the host replays its pulses with
     * the board's own generator */
    uint8_t switched;
    uint8_t missed;         /* timer periods whose pulse was not updated in time (mod 256) */
    int16_t begun1, begun2; /* sent only when they are not omega1, omega2 */
} swim_link_cycle;

#define SWIM_LINK_CYCLE_LEN 24      /* the least: a cycle that began with its own gait */
#define SWIM_LINK_CYCLE_MAX_LEN 28  /* one that did not: begun1, begun2 follow */

/* The payload's length for this cycle. */
static inline uint8_t swim_link_cycle_len(const swim_link_cycle *c)
{
    return c->begun1 == c->omega1 && c->begun2 == c->omega2 ? SWIM_LINK_CYCLE_LEN
                                                             : SWIM_LINK_CYCLE_MAX_LEN;
}

/* Why an idle board is idle, in a STATUS. */
enum {
    SWIM_LINK_IDLE_BOOT = 0,        /* not told anything since it started */
    SWIM_LINK_IDLE_STOP = 1,        /* a STOP */
    SWIM_LINK_IDLE_TIMEOUT = 2      /* its link timeout: the host in control fell silent */
};

typedef struct {
    uint8_t mode;           /* SWIM_LINK_MODE_IDLE */
    uint8_t why;            /* SWIM_LINK_IDLE_* */
    uint16_t cycles;        /* cycles ended since boot */
} swim_link_status;

#define SWIM_LINK_STATUS_LEN 4

uint8_t swim_link_pack_hello(const swim_link_hello *h, uint8_t *payload);
uint8_t swim_link_unpack_hello(const swim_link_frame *f, swim_link_hello *h); /* 0: too short */
uint8_t swim_link_pack_cycle(const swim_link_cycle *c, uint8_t *payload);
uint8_t swim_link_unpack_cycle(const swim_link_frame *f, swim_link_cycle *c);
uint8_t swim_link_pack_status(const swim_link_status *s, uint8_t *payload);
uint8_t swim_link_unpack_status(const swim_link_frame *f, swim_link_status *s);

#endif
