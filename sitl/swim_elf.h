/* What a board program is, read from its ELF file (with libelf) before it
 * is run: simavr's loader takes any file and would run an empty flash, or
 * a program for another chip. */
#ifndef SWIM_ELF_H
#define SWIM_ELF_H

#include <stddef.h>
#include <stdint.h>

#include "swim_status.h"

typedef struct {
    unsigned arch;          /* the AVR architecture of its e_flags (avr5: the ATmega328P's) */
    char device[64];        /* the device it was built for (its avr-gcc note, or simavr's
                             * .mmcu section); "" when it says none */
    uint32_t flash;         /* bytes of flash it fills */
    int has_identity;       /* it keeps swim_identity (a make firmware program) */
    uint64_t identity;      /* that identity (swim_identity.h) */
    int link_version;       /* the link it speaks (swim_link_version), 0: it says none (v2
                             * or older) */
} swim_program;

/* SWIM_OK when path is a program for the ATmega328P: an AVR ELF
 * executable of architecture avr5, built for the atmega328p where it says
 * (avr-gcc's .note.gnu.avr.deviceinfo, simavr's .mmcu), that fits its
 * 32 KiB of flash; *out says what it is. Else why says what it is
 * instead (SWIM_ERR_IO: it cannot be read). A program without an identity
 * passes; the caller decides what that means. */
swim_status swim_sitl_check_program(const char *path, swim_program *out, char *why,
                                    size_t why_size);

#endif
