#!/bin/sh
# The Arduino Uno program for a scenario's robot: the MPC's table for that
# robot (swim export, on the cached map or MAP), the runtime, the host link
# and firmware/examples/uno_main.c, built with avr-gcc; prints the flash
# and RAM it takes against the Uno's budgets and where the ELF and HEX are.
# Usage: scripts/build-firmware.sh SWIM SCENARIO OUTDIR [MAP]
# TICK_HZ=100 builds a board that ticks (and pulses the servo) at 100 Hz.
set -eu
SWIM=$1
SCENARIO=$2
OUT=$3
MAP=${4:-}
FLAGS="${AVR_FLAGS:--std=c99 -mmcu=atmega328p -Os -Wall -Wextra -Werror -ffunction-sections -fdata-sections} -DSWIM_FW_TICK_HZ=${TICK_HZ:-50}"
mkdir -p "$OUT"
if [ -n "$MAP" ]; then
    "$SWIM" export "$SCENARIO" --map "$MAP" -o "$OUT/swim_table.h"
else
    "$SWIM" export "$SCENARIO" -o "$OUT/swim_table.h"
fi
# shellcheck disable=SC2086
avr-gcc $FLAGS -Wl,--gc-sections -Ifirmware -I"$OUT" firmware/swim_fw.c firmware/swim_fw_sine.c \
    firmware/swim_link.c firmware/examples/uno_main.c -o "$OUT/swim_uno.elf"
avr-objcopy -O ihex -R .eeprom "$OUT/swim_uno.elf" "$OUT/swim_uno.hex"
# text + data in flash; data + bss in RAM (the stack needs the rest)
set -- $(avr-size "$OUT/swim_uno.elf" | tail -1)
flash=$(($1 + $2)) ram=$(($2 + $3))
echo "== ATmega328P (Arduino Uno) program for $SCENARIO (${TICK_HZ:-50} Hz ticks): $flash bytes of flash (budget 8192 of the"\
     "32768), $ram bytes of static RAM (budget 512 of the 2048)"
echo "   ELF $OUT/swim_uno.elf, HEX $OUT/swim_uno.hex (avrdude -p m328p -c arduino -P /dev/ttyACM0 -U flash:w:$OUT/swim_uno.hex)"
if [ "$flash" -gt 8192 ] || [ "$ram" -gt 512 ]; then
    echo "build-firmware: over the budget" >&2
    exit 1
fi
