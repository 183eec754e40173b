#!/bin/sh
# The fixed-point runtime on the ATmega328P (avr-gcc -Os, run in simavr)
# against the same code built for the host: one test vector, compared bit
# for bit, and the cycle count of one table lookup against its budget.
# Usage: tests/firmware/run.sh path/to/swim OUTDIR
set -u
SWIM=$1
D=$2
mkdir -p "$D"
passed=0 failed=0
ok() { passed=$((passed + 1)); }
bad() { failed=$((failed + 1)); echo "FAIL: $*" >&2; }

# a table for the vector: a small map of the paper preset
export SWIM_CACHE_DIR="$D/cache"
printf '[map]\npoints = 11\nh0_points = 5\n' >"$D/fw.ini"
if "$SWIM" identify "$D/fw.ini" -o "$D/map.csv" 2>"$D/identify.log" &&
   "$SWIM" export "$D/fw.ini" --map "$D/map.csv" -o "$D/swim_table.h" --points 17 --asymmetries 5 2>"$D/export.log"
then ok; else bad "could not make the test table"; cat "$D/identify.log" "$D/export.log" >&2; fi

SRC="firmware/swim_fw.c firmware/swim_fw_sine.c tests/firmware/vector.c"
if cc -std=c99 -O2 -Wall -Wextra -Werror -Ifirmware -I"$D" $SRC -o "$D/vector_host" &&
   avr-gcc -std=c99 -mmcu=atmega328p -Os -Wall -Wextra -Werror -ffunction-sections \
       -fdata-sections -Wl,--gc-sections -Ifirmware -I"$D" $SRC -o "$D/vector.elf"
then ok; else bad "the vector did not build"; fi

"$D/vector_host" >"$D/host.txt" && ok || bad "host vector failed"
# simavr prints UART lines in colour, with '.' for the newline
timeout 120 simavr -m atmega328p -f 16000000 "$D/vector.elf" 2>&1 |
    sed 's/\x1b\[[0-9;]*m//g; s/\.$//' | grep -v '^$' | grep -v '^Loaded' >"$D/avr.txt"
grep -v '^cycles ' "$D/avr.txt" >"$D/avr_vector.txt"
lines=$(wc -l <"$D/host.txt")
if [ "$lines" -gt 300 ] && cmp -s "$D/host.txt" "$D/avr_vector.txt"; then ok
else bad "AVR and host outputs differ ($lines host lines):"; diff "$D/host.txt" "$D/avr_vector.txt" | head -5 >&2; fi
cycles=$(sed -n 's/^cycles //p' "$D/avr.txt")
echo "firmware: one table lookup takes ${cycles:-?} cycles on the ATmega328P (simavr)"
[ -n "$cycles" ] && [ "$cycles" -le 2000 ] && ok || bad "lookup takes ${cycles:-?} cycles (budget 2000)"

echo "firmware tests: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
