/* Board programs checked before they run. */
#include "swim_elf.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <sim_avr.h>
#include <sim_elf.h>

#include "swim_avr.h"

#define ATMEGA328P_FLASH 32768u
#define EM_AVR_MACHINE 83

/* The ELF header's fields that say what the file is, read by hand. */
static swim_status check_header(const char *path, char *why, size_t why_size)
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
    return SWIM_OK;
}

swim_status swim_sitl_check_program(const char *path, char *why, size_t why_size)
{
    swim_status st = check_header(path, why, why_size);
    if (st != SWIM_OK)
        return st;
    elf_firmware_t fw;
    memset(&fw, 0, sizeof fw);
    avr_logger_p before = avr_global_logger_get();
    avr_global_logger_set(swim_sitl_quiet);
    int bad = elf_read_firmware(path, &fw) != 0;
    avr_global_logger_set(before);
    uint32_t size = fw.flashsize;
    swim_sitl_free_firmware(&fw);
    if (bad || size == 0 || size > ATMEGA328P_FLASH) {
        snprintf(why, why_size, "%s: an AVR program with %u bytes of flash (the ATmega328P has "
                 "1 to %u)", path, (unsigned)size, ATMEGA328P_FLASH);
        return SWIM_ERR_INVALID;
    }
    return SWIM_OK;
}
