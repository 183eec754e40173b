/* What a board program is, read from its ELF file before it is run:
 * simavr's loader takes any file and would run an empty flash. */
#ifndef SWIM_ELF_H
#define SWIM_ELF_H

#include <stddef.h>

#include "swim_status.h"

/* SWIM_OK when path is a program for the ATmega328P that fits its 32 KiB
 * of flash (an AVR ELF executable); else why says what it is instead. */
swim_status swim_sitl_check_program(const char *path, char *why, size_t why_size);

#endif
