/* The host link's frames: CRC, encoder, in-place decoder with resync,
 * and the payloads' byte layouts. */
#include "swim_link.h"

uint16_t swim_link_crc(const uint8_t *p, uint8_t n)
{
    uint16_t crc = 0xFFFF;
    while (n--) {
        crc ^= (uint16_t)((uint16_t)*p++ << 8);
        for (uint8_t b = 0; b < 8; b++)
            crc = (uint16_t)(crc & 0x8000 ? (crc << 1) ^ 0x1021 : crc << 1);
    }
    return crc;
}

uint8_t swim_link_encode(const swim_link_frame *f, uint8_t *out)
{
    uint8_t len = f->len > SWIM_LINK_MAX_PAYLOAD ? SWIM_LINK_MAX_PAYLOAD : f->len;
    out[0] = SWIM_LINK_START;
    out[1] = f->type;
    out[2] = f->seq;
    out[3] = len;
    for (uint8_t i = 0; i < len; i++)
        out[4 + i] = f->payload[i];
    uint16_t crc = swim_link_crc(out + 1, (uint8_t)(3 + len));
    out[4 + len] = (uint8_t)(crc >> 8);
    out[5 + len] = (uint8_t)crc;
    return (uint8_t)(6 + len);
}

void swim_link_decoder_init(swim_link_decoder *d)
{
    uint8_t *p = (uint8_t *)d;
    for (unsigned i = 0; i < sizeof *d; i++)
        p[i] = 0;
}

void swim_link_forget(swim_link_decoder *d)
{
    for (uint8_t t = 0; t < SWIM_LINK_TYPES; t++)
        d->have_seq[t] = 0;
}

void swim_link_push(swim_link_decoder *d, uint8_t byte)
{
    uint8_t next = (uint8_t)((d->tail + 1) & (SWIM_LINK_RING - 1));
    if (next == d->head) {
        d->overruns++;
        return;
    }
    d->ring[d->tail] = byte;
    d->tail = next;
}

static uint8_t available(const swim_link_decoder *d)
{
    return (uint8_t)((d->tail - d->head) & (SWIM_LINK_RING - 1));
}

static uint8_t at(const swim_link_decoder *d, uint8_t i)
{
    return d->ring[(d->head + i) & (SWIM_LINK_RING - 1)];
}

static void drop(swim_link_decoder *d, uint8_t n)
{
    d->head = (uint8_t)((d->head + n) & (SWIM_LINK_RING - 1));
}

uint8_t swim_link_pop(swim_link_decoder *d, swim_link_frame *out)
{
    for (;;) {
        while (available(d) && at(d, 0) != SWIM_LINK_START)
            drop(d, 1);
        if (available(d) < 4)
            return 0;
        uint8_t len = at(d, 3);
        if (len > SWIM_LINK_MAX_PAYLOAD) { /* no frame starts here */
            d->rejected++;
            drop(d, 1);
            continue;
        }
        if (available(d) < (uint8_t)(6 + len))
            return 0;
        uint8_t body[3 + SWIM_LINK_MAX_PAYLOAD];
        for (uint8_t i = 0; i < 3 + len; i++)
            body[i] = at(d, (uint8_t)(1 + i));
        uint16_t crc = (uint16_t)((uint16_t)at(d, (uint8_t)(4 + len)) << 8 | at(d, (uint8_t)(5 + len)));
        if (crc != swim_link_crc(body, (uint8_t)(3 + len)) || body[0] == 0 ||
            body[0] >= SWIM_LINK_TYPES) {
            d->rejected++; /* search again from the next byte */
            drop(d, 1);
            continue;
        }
        drop(d, (uint8_t)(6 + len));
        uint8_t type = body[0], seq = body[1];
        /* a HELLO is never a repeat: a board that restarts begins its seq
         * again with one */
        if (type != SWIM_LINK_HELLO && d->have_seq[type] && d->last_seq[type] == seq) {
            d->repeats++;
            continue;
        }
        d->have_seq[type] = 1;
        d->last_seq[type] = seq;
        d->accepted++;
        out->type = type;
        out->seq = seq;
        out->len = len;
        for (uint8_t i = 0; i < len; i++)
            out->payload[i] = body[3 + i];
        return 1;
    }
}

void swim_link_put16(uint8_t *p, uint16_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
}

uint16_t swim_link_get16(const uint8_t *p)
{
    return (uint16_t)(p[0] | (uint16_t)p[1] << 8);
}

/* ---- the payloads ------------------------------------------------------- */

uint8_t swim_link_pack_hello(const swim_link_hello *h, uint8_t *p)
{
    p[0] = h->version;
    p[1] = h->reset_cause;
    p[2] = h->tick_hz;
    p[3] = h->flags;
    swim_link_put16(p + 4, h->centre_us);
    swim_link_put16(p + 6, h->us_per_pi);
    swim_link_put16(p + 8, h->min_us);
    swim_link_put16(p + 10, h->max_us);
    swim_link_put16(p + 12, h->link_timeout_ms);
    for (uint8_t i = 0; i < 8; i++)
        p[14 + i] = h->identity[i];
    p[22] = h->grace_ticks;
    swim_link_put16(p + 23, (uint16_t)h->amplitude);
    return SWIM_LINK_HELLO_LEN;
}

uint8_t swim_link_unpack_hello(const swim_link_frame *f, swim_link_hello *h)
{
    const uint8_t *p = f->payload;
    if (f->type != SWIM_LINK_HELLO || f->len < SWIM_LINK_HELLO_LEN)
        return 0;
    h->version = p[0];
    h->reset_cause = p[1];
    h->tick_hz = p[2];
    h->flags = p[3];
    h->centre_us = swim_link_get16(p + 4);
    h->us_per_pi = swim_link_get16(p + 6);
    h->min_us = swim_link_get16(p + 8);
    h->max_us = swim_link_get16(p + 10);
    h->link_timeout_ms = swim_link_get16(p + 12);
    for (uint8_t i = 0; i < 8; i++)
        h->identity[i] = p[14 + i];
    h->grace_ticks = p[22];
    h->amplitude = (int16_t)swim_link_get16(p + 23);
    return 1;
}

uint8_t swim_link_pack_cycle(const swim_link_cycle *c, uint8_t *p)
{
    const uint16_t v[10] = {c->cycle,
                            (uint16_t)c->mean,
                            (uint16_t)c->low,
                            (uint16_t)c->high,
                            (uint16_t)c->omega1,
                            (uint16_t)c->omega2,
                            c->accepted,
                            c->rejected,
                            c->repeats,
                            c->overruns};
    for (uint8_t i = 0; i < 10; i++)
        swim_link_put16(p + 2 * i, v[i]);
    p[20] = c->late;
    p[21] = c->mode;
    p[22] = c->switched;
    p[23] = c->missed;
    uint8_t len = swim_link_cycle_len(c);
    if (len > SWIM_LINK_CYCLE_LEN) {
        swim_link_put16(p + 24, (uint16_t)c->begun1);
        swim_link_put16(p + 26, (uint16_t)c->begun2);
    }
    return len;
}

uint8_t swim_link_unpack_cycle(const swim_link_frame *f, swim_link_cycle *c)
{
    const uint8_t *p = f->payload;
    if (f->type != SWIM_LINK_CYCLE || f->len < SWIM_LINK_CYCLE_LEN)
        return 0;
    c->cycle = swim_link_get16(p);
    c->mean = (int16_t)swim_link_get16(p + 2);
    c->low = (int16_t)swim_link_get16(p + 4);
    c->high = (int16_t)swim_link_get16(p + 6);
    c->omega1 = (int16_t)swim_link_get16(p + 8);
    c->omega2 = (int16_t)swim_link_get16(p + 10);
    c->accepted = swim_link_get16(p + 12);
    c->rejected = swim_link_get16(p + 14);
    c->repeats = swim_link_get16(p + 16);
    c->overruns = swim_link_get16(p + 18);
    c->late = p[20];
    c->mode = p[21];
    c->switched = p[22];
    c->missed = p[23];
    int full = f->len >= SWIM_LINK_CYCLE_MAX_LEN;
    c->begun1 = full ? (int16_t)swim_link_get16(p + 24) : c->omega1;
    c->begun2 = full ? (int16_t)swim_link_get16(p + 26) : c->omega2;
    return 1;
}

uint8_t swim_link_pack_status(const swim_link_status *s, uint8_t *p)
{
    p[0] = s->mode;
    p[1] = s->why;
    swim_link_put16(p + 2, s->cycles);
    return SWIM_LINK_STATUS_LEN;
}

uint8_t swim_link_unpack_status(const swim_link_frame *f, swim_link_status *s)
{
    if (f->type != SWIM_LINK_STATUS || f->len < SWIM_LINK_STATUS_LEN)
        return 0;
    s->mode = f->payload[0];
    s->why = f->payload[1];
    s->cycles = swim_link_get16(f->payload + 2);
    return 1;
}
