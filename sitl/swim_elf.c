/* Board programs checked before they run: the ELF's header, its notes
 * and symbols (libelf), and its flash (simavr's loader). */
#include "swim_elf.h"

#include <errno.h>
#include <fcntl.h>
#include <gelf.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "swim_avr.h"

#define ATMEGA328P_FLASH 32768u
#define AVR5 5u
#define DEVICE "atmega328p"

/* avr-gcc's device note: seven uint32 (flash, SRAM and EEPROM starts and
 * sizes, a table length), one uint32 offset (of the device's name), then
 * the strings the offset points into (as avr-gcc 5.4 writes it). */
static void device_note(const unsigned char *d, size_t n, char *out, size_t size)
{
    if (n < 33)
        return;
    uint32_t name = d[28] | (uint32_t)d[29] << 8 | (uint32_t)d[30] << 16 | (uint32_t)d[31] << 24;
    size_t at = 32 + (size_t)name;
    if (name > n || at >= n)
        return;
    size_t len = strnlen((const char *)d + at, n - at);
    snprintf(out, size, "%.*s", (int)len, (const char *)d + at);
}

static void read_notes(Elf_Scn *scn, swim_program *p)
{
    Elf_Data *data = elf_getdata(scn, NULL);
    GElf_Nhdr nh;
    size_t off = 0, name_off, desc_off;
    while (data && (off = gelf_getnote(data, off, &nh, &name_off, &desc_off)) > 0)
        if (desc_off + nh.n_descsz <= data->d_size)
            device_note((const unsigned char *)data->d_buf + desc_off, nh.n_descsz, p->device,
                        sizeof p->device);
}

/* The bytes of a symbol of size n in the section it is in; NULL when the
 * program has none of that name and size. */
static const unsigned char *symbol_bytes(Elf *e, Elf_Scn *symtab, const GElf_Shdr *sh,
                                         const char *want, size_t n_want)
{
    Elf_Data *data = elf_getdata(symtab, NULL);
    size_t n = sh->sh_entsize ? sh->sh_size / sh->sh_entsize : 0;
    for (size_t i = 0; data && i < n; i++) {
        GElf_Sym sym;
        const char *name;
        if (!gelf_getsym(data, (int)i, &sym) ||
            !(name = elf_strptr(e, sh->sh_link, sym.st_name)) || strcmp(name, want) != 0 ||
            sym.st_size != n_want)
            continue;
        Elf_Scn *in = elf_getscn(e, sym.st_shndx);
        GElf_Shdr ish;
        Elf_Data *idata = in && gelf_getshdr(in, &ish) ? elf_getdata(in, NULL) : NULL;
        if (!idata || !idata->d_buf || sym.st_value < ish.sh_addr ||
            sym.st_value - ish.sh_addr + n_want > idata->d_size)
            return NULL;
        return (const unsigned char *)idata->d_buf + (sym.st_value - ish.sh_addr);
    }
    return NULL;
}

/* swim_identity (8 bytes) and swim_link_version (1), where it keeps them. */
static void read_identity(Elf *e, Elf_Scn *symtab, const GElf_Shdr *sh, swim_program *p)
{
    const unsigned char *b = symbol_bytes(e, symtab, sh, "swim_identity", 8);
    if (b) {
        p->identity = 0;
        for (int k = 7; k >= 0; k--)
            p->identity = p->identity << 8 | b[k];
        p->has_identity = 1;
    }
    if ((b = symbol_bytes(e, symtab, sh, "swim_link_version", 1)))
        p->link_version = b[0];
}

/* The header's machine and architecture, the device note, the identity. */
static swim_status read_elf(int fd, const char *path, swim_program *p, char *why, size_t size)
{
    Elf *e = elf_begin(fd, ELF_C_READ, NULL);
    GElf_Ehdr eh;
    if (!e || elf_kind(e) != ELF_K_ELF || !gelf_getehdr(e, &eh)) {
        snprintf(why, size, "%s: not an ELF file (build the program with make firmware)", path);
        elf_end(e);
        return SWIM_ERR_INVALID;
    }
    if (eh.e_ident[EI_CLASS] != ELFCLASS32 || eh.e_machine != EM_AVR || eh.e_type != ET_EXEC) {
        snprintf(why, size, "%s: an ELF file, but not an AVR program (class %u, machine %u, type "
                 "%u; the ATmega328P's is class 1, machine 83, type 2)", path,
                 eh.e_ident[EI_CLASS], eh.e_machine, eh.e_type);
        elf_end(e);
        return SWIM_ERR_INVALID;
    }
    p->arch = (unsigned)(eh.e_flags & 0x7f);
    size_t shstr;
    Elf_Scn *scn = NULL;
    if (elf_getshdrstrndx(e, &shstr) == 0)
        while ((scn = elf_nextscn(e, scn))) {
            GElf_Shdr sh;
            const char *name = gelf_getshdr(scn, &sh) ? elf_strptr(e, shstr, sh.sh_name) : NULL;
            if (sh.sh_type == SHT_NOTE && name && strcmp(name, ".note.gnu.avr.deviceinfo") == 0)
                read_notes(scn, p);
            else if (sh.sh_type == SHT_SYMTAB)
                read_identity(e, scn, &sh, p);
        }
    elf_end(e);
    return SWIM_OK;
}

/* simavr's view: its flash, and the .mmcu section where a program has one. */
static void read_flash(const char *path, swim_program *p)
{
    elf_firmware_t fw;
    memset(&fw, 0, sizeof fw);
    avr_logger_p before = avr_global_logger_get();
    avr_global_logger_set(swim_sitl_quiet);
    if (elf_read_firmware(path, &fw) == 0) {
        p->flash = fw.flashsize;
        if (fw.mmcu[0] && !p->device[0])
            snprintf(p->device, sizeof p->device, "%s", fw.mmcu);
    }
    avr_global_logger_set(before);
    swim_sitl_free_firmware(&fw);
}

swim_status swim_sitl_check_program(const char *path, swim_program *p, char *why,
                                    size_t why_size)
{
    memset(p, 0, sizeof *p);
    int fd = open(path, O_RDONLY);
    if (fd < 0) {
        snprintf(why, why_size, "%s: %s", path, strerror(errno));
        return SWIM_ERR_IO;
    }
    elf_version(EV_CURRENT);
    swim_status st = read_elf(fd, path, p, why, why_size);
    close(fd);
    if (st != SWIM_OK)
        return st;
    if (p->arch != AVR5) {
        snprintf(why, why_size, "%s: an AVR program for architecture avr%u, not the "
                 "ATmega328P's avr5 (build it with -mmcu=atmega328p)", path, p->arch);
        return SWIM_ERR_INVALID;
    }
    read_flash(path, p);
    if (p->device[0] && strcmp(p->device, DEVICE) != 0) {
        snprintf(why, why_size, "%s: built for the %s, not the ATmega328P (build it with "
                 "-mmcu=atmega328p)", path, p->device);
        return SWIM_ERR_INVALID;
    }
    if (p->flash == 0 || p->flash > ATMEGA328P_FLASH) {
        snprintf(why, why_size, "%s: an AVR program with %u bytes of flash (the ATmega328P has "
                 "1 to %u)", path, (unsigned)p->flash, ATMEGA328P_FLASH);
        return SWIM_ERR_INVALID;
    }
    return SWIM_OK;
}
