#!/bin/sh
# The fixed-point runtime on the ATmega328P (avr-gcc -Os, run in simavr)
# against the same code built for the host: one test vector, compared bit
# for bit, and the cycle count of one table lookup against its budget.
# Then the board in the loop (swim run, kind = firmware): the Uno program
# swims the square over a link that damages 1 % of its bytes, and programs
# that are not the controller (tests/firmware/impostor.c) end their runs
# as they should.
# Usage: [SWIM_SAN=path/to/sanitized/swim] tests/firmware/run.sh path/to/swim OUTDIR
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

SRC="firmware/swim_fw.c firmware/swim_fw_sine.c firmware/swim_link.c tests/firmware/vector.c"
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
if [ "$lines" -gt 300 ] && grep -q '^K ' "$D/host.txt" && cmp -s "$D/host.txt" "$D/avr_vector.txt"; then ok
else bad "AVR and host outputs differ ($lines host lines):"; diff "$D/host.txt" "$D/avr_vector.txt" | head -5 >&2; fi
cycles=$(sed -n 's/^cycles //p' "$D/avr.txt")
echo "firmware: one table lookup takes ${cycles:-?} cycles on the ATmega328P (simavr)"
[ -n "$cycles" ] && [ "$cycles" -le 2000 ] && ok || bad "lookup takes ${cycles:-?} cycles (budget 2000)"

# ---- the board in the loop ----------------------------------------------
field() { sed -n "s/.*\"$2\":[[:space:]]*\"*\([^,\"]*\)\"*,*/\1/p" "$1" | head -1; }
sh scripts/build-firmware.sh "$SWIM" scenarios/square.ini "$D/uno" >"$D/uno.log" 2>&1 && ok ||
    { bad "the Uno program did not build"; cat "$D/uno.log" >&2; }
grep -q 'bytes of flash (budget 8192' "$D/uno.log" && ok || bad "build-firmware printed no sizes"
ELF="$PWD/$D/uno/swim_uno.elf"
rm -rf "$D/sq-table" "$D/sq-fw"
"$SWIM" run scenarios/square.ini -s controller.kind=table -s controller.table="$PWD/$D/uno/swim_table.h" \
    -d "$D/sq-table" >"$D/sq-table.log" 2>&1 && ok || bad "the square with kind = table failed"
timeout 120 "$SWIM" run scenarios/square.ini -s controller.kind=firmware -s controller.firmware="$ELF" \
    -s controller.link_corruption=0.01 -d "$D/sq-fw" >"$D/sq-fw.log" 2>&1 && ok ||
    { bad "the square with kind = firmware and 1 % of the link damaged failed:"; tail -2 "$D/sq-fw.log" >&2; }
j="$D/sq-fw/summary.json"
if [ -f "$j" ]; then
    echo "firmware: the square in the loop: $(field "$j" time_s) s simulated," \
         "$(field "$j" realtime_factor) x real time, busiest tick $(field "$j" firmware_max_tick_cycles) AVR cycles;" \
         "frames sent $(field "$j" frames_sent), rejected by the host $(field "$j" frames_rejected), by the board $(field "$j" board_frames_rejected)"
    [ "$(field "$j" stop_reason)" = completed ] && ok || bad "the square did not complete"
    # both ends saw damaged frames and went on
    [ "$(field "$j" frames_rejected)" -gt 0 ] && [ "$(field "$j" board_frames_rejected)" -gt 0 ] && ok ||
        bad "no frame was rejected with 1 % of the bytes damaged"
    # every tick within the 50 Hz budget; the ELF ran (as many ticks as 50 Hz gives)
    awk -v c="$(field "$j" firmware_max_tick_cycles)" -v n="$(field "$j" firmware_ticks)" -v t="$(field "$j" time_s)" \
        'BEGIN { exit !(c > 0 && c < 320000 && n > 49 * t && n < 51 * t + 2) }' && ok ||
        bad "ticks or load out of range: $(field "$j" firmware_ticks) ticks, $(field "$j" firmware_max_tick_cycles) cycles"
    awk -v f="$(field "$j" heading_error_rms_deg)" -v t="$(field "$D/sq-table/summary.json" heading_error_rms_deg)" \
        'BEGIN { exit !(f <= 1.15 * t) }' && ok || bad "the board steers worse than 1.15 x its table"
fi

# the same under AddressSanitizer and UndefinedBehaviorSanitizer (the host
# side; libsimavr itself is not instrumented)
if [ -n "${SWIM_SAN:-}" ]; then
    rm -rf "$D/sq-fw-san"
    LSAN_OPTIONS=suppressions=$PWD/tests/firmware/simavr.lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS} \
    timeout 300 "$SWIM_SAN" run scenarios/square.ini -s controller.kind=firmware -s controller.firmware="$ELF" \
        -s controller.link_corruption=0.01 -d "$D/sq-fw-san" >"$D/sq-fw-san.log" 2>&1 &&
        cmp -s "$D/sq-fw/cycles.csv" "$D/sq-fw-san/cycles.csv" && ok ||
        { bad "the square under the sanitizers failed or swam otherwise:"; tail -3 "$D/sq-fw-san.log" >&2; }
fi

# programs that are not the controller: each run ends, none hangs
for m in CENTRE MUTE SILENT END; do
    avr-gcc -std=c99 -mmcu=atmega328p -Os -Wall -Wextra -Werror -D$m -Ifirmware tests/firmware/impostor.c \
        firmware/swim_link.c -o "$D/impostor-$m.elf" || bad "impostor $m did not build"
done
impostor() { # mode, expected exit code, expected stop reason, words of the last line
    rm -rf "$D/imp-$1"
    timeout 120 "$SWIM" run scenarios/square.ini -s controller.kind=firmware \
        -s controller.firmware="$PWD/$D/impostor-$1.elf" -d "$D/imp-$1" >"$D/imp-$1.log" 2>&1
    code=$?
    if [ "$code" -eq "$2" ] && [ "$(field "$D/imp-$1/summary.json" stop_reason)" = "$3" ] &&
       tail -1 "$D/imp-$1.log" | grep -q "$4"; then ok
    else bad "impostor $1: exit $code, $(field "$D/imp-$1/summary.json" stop_reason): $(tail -1 "$D/imp-$1.log")"; fi
}
impostor CENTRE 3 no_progress "no progress"
impostor MUTE 1 failed "the board has stopped: no frame on the link"
impostor SILENT 1 failed "the board has stopped: no servo pulse"
impostor END 1 failed "the program halted the board"
# not a program for the board: refused before anything is written
rm -rf "$D/imp-host"
"$SWIM" run scenarios/square.ini -s controller.kind=firmware -s controller.firmware="$D/vector_host" \
    -d "$D/imp-host" >"$D/imp-host.log" 2>&1
code=$?
[ "$code" -eq 2 ] && [ ! -e "$D/imp-host" ] && grep -q "not an AVR program" "$D/imp-host.log" && ok ||
    bad "a host program as firmware: exit $code, $(tail -1 "$D/imp-host.log")"

echo "firmware tests: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
