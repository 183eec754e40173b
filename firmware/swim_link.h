/* The host link: small frames over a serial line, one encoder and decoder
 * for both ends (freestanding C99: the board and the host compile this
 * same file). firmware/README.md documents the bytes.
 *
 *   0xA5  type  seq  len  payload[len]  crc_hi  crc_lo
 *
 * crc: CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF) over type, seq, len
 * and the payload. seq counts the frames a sender has sent (mod 256); a
 * frame with the seq of the last one accepted of its type is a repeat and
 * is dropped. The decoder keeps the bytes received in a ring (pushed one
 * at a time, from an interrupt on the board) and parses frames in place:
 * a frame that fails its check (a corrupted byte, a truncated frame
 * followed by the next one) is rejected and counted, and the search goes
 * on from the byte after its start byte, so that a damaged frame costs
 * only itself. */
#ifndef SWIM_LINK_H
#define SWIM_LINK_H

#include <stdint.h>

#define SWIM_LINK_START 0xA5
#define SWIM_LINK_MAX_PAYLOAD 12
#define SWIM_LINK_MAX_FRAME (SWIM_LINK_MAX_PAYLOAD + 6)

enum {
    SWIM_LINK_REF = 1,   /* host -> board: int16 reference heading (q15 of pi) */
    SWIM_LINK_STOP = 2,  /* host -> board: centre the servo and stop */
    SWIM_LINK_CYCLE = 3, /* board -> host, at the end of each cycle: uint16 cycle,
                            int16 its mean heading (q15 of pi), int16 omega1, int16
                            omega2 it swam (q15 of SWIM_FW_OMEGA_SCALE), uint16 frames
                            the board has rejected */
    SWIM_LINK_TYPES = 4
};

typedef struct {
    uint8_t type, seq, len;
    uint8_t payload[SWIM_LINK_MAX_PAYLOAD];
} swim_link_frame;

uint16_t swim_link_crc(const uint8_t *p, uint8_t n);
/* The frame's bytes into out (SWIM_LINK_MAX_FRAME at least); their count. */
uint8_t swim_link_encode(const swim_link_frame *f, uint8_t *out);

#define SWIM_LINK_RING 32 /* a power of two above SWIM_LINK_MAX_FRAME */

typedef struct {
    volatile uint8_t ring[SWIM_LINK_RING];
    volatile uint8_t head, tail;      /* pop reads at head, push writes at tail */
    uint8_t have_seq[SWIM_LINK_TYPES];
    uint8_t last_seq[SWIM_LINK_TYPES];
    uint16_t accepted, rejected, repeats, overruns;
} swim_link_decoder;

void swim_link_decoder_init(swim_link_decoder *d);
/* One byte received (an interrupt may call it); dropped and counted when
 * the ring is full. */
void swim_link_push(swim_link_decoder *d, uint8_t byte);
/* The next new, checked frame from the bytes received: 1 and *out, or 0
 * when none is complete yet. */
uint8_t swim_link_pop(swim_link_decoder *d, swim_link_frame *out);

/* Little-endian 16-bit fields of a payload. */
void swim_link_put16(uint8_t *p, uint16_t v);
uint16_t swim_link_get16(const uint8_t *p);

#endif
