/* The host link's frames: CRC, encoder, in-place decoder with resync. */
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
        if (d->have_seq[type] && d->last_seq[type] == seq) {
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
