/* What sitl/'s files share of simavr: a logger that says nothing (the
 * board's own words go over its UART) and the release of a loaded ELF. */
#ifndef SWIM_AVR_H
#define SWIM_AVR_H

#include <stdarg.h>

#include <sim_avr.h>
#include <sim_elf.h>

void swim_sitl_quiet(avr_t *avr, const int level, const char *format, va_list ap);
void swim_sitl_free_firmware(elf_firmware_t *fw);

#endif
