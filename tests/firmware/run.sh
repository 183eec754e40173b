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
    # the line says how fast the board ran and how busy it was, and no
    # solve time (the board does not solve): the table's line neither
    grep -q "the board at [0-9]* x real time, its busiest tick [0-9.]* % of its period" "$D/sq-fw.log" &&
        ! grep -q "solve median" "$D/sq-fw.log" && ! grep -q "solve median" "$D/sq-table.log" && ok ||
        bad "the board run's line: $(tail -1 "$D/sq-fw.log")"
    # both ends saw damaged frames and went on
    [ "$(field "$j" frames_rejected)" -gt 0 ] && [ "$(field "$j" board_frames_rejected)" -gt 0 ] && ok ||
        bad "no frame was rejected with 1 % of the bytes damaged"
    # the busiest tick within 10 % of the 50 Hz tick (320000 cycles); the ELF
    # ran (as many ticks as 50 Hz gives)
    awk -v c="$(field "$j" firmware_max_tick_cycles)" -v n="$(field "$j" firmware_ticks)" -v t="$(field "$j" time_s)" \
        'BEGIN { exit !(c > 0 && c < 32000 && n > 49 * t && n < 51 * t + 2) }' && ok ||
        bad "ticks or load out of range: $(field "$j" firmware_ticks) ticks, $(field "$j" firmware_max_tick_cycles) cycles"
    awk -v f="$(field "$j" heading_error_rms_deg)" -v t="$(field "$D/sq-table/summary.json" heading_error_rms_deg)" \
        'BEGIN { exit !(f <= 1.15 * t) }' && ok || bad "the board steers worse than 1.15 x its table"
fi

# ---- the record of the servo: the board in the loop is an experiment ----
# swim run with kind = firmware writes what the board told its servo
# (servo.csv, replayed from its CYCLEs); swim fit swims the full model
# through the servo model on it and finds the robot the board swam, the
# paper's, from a robot 15 % off: two paths (simavr's pins, the replay)
# that must agree. Without the record (ideal lobes) the same fit misses.
rm -rf "$D/rec" "$D/rec-fit" "$D/rec-ideal"
timeout 120 "$SWIM" run scenarios/square.ini -s controller.kind=firmware -s controller.firmware="$ELF" \
    -d "$D/rec" >"$D/rec.log" 2>&1 && [ -s "$D/rec/servo.csv" ] &&
    grep -q '^pulses = servo.csv$' "$D/rec/experiment.ini" && grep -q '^lost = 0$' "$D/rec/experiment.ini" &&
    ok || bad "swim run with kind = firmware wrote no record of the servo"
# the damaged link's run: its lost reports are named in its record
if grep -q '^lost = [1-9]' "$D/sq-fw/experiment.ini"; then
    grep -q '^inexact = [0-9]' "$D/sq-fw/experiment.ini" && ok || bad "lost reports, no inexact cycles named"
else
    ok
fi
printf '[robot]\npreset = paper\nlift_coeff = 1.38\ndrag_coeff = 0.85\n[fit]\nfree = lift_coeff drag_coeff time_offset\nexperiment = rec/experiment.ini rec/track.csv\n' >"$D/rec-fit.ini"
"$SWIM" fit "$D/rec-fit.ini" -d "$D/rec-fit" >"$D/rec-fit.log" 2>&1 &&
    awk -v l="$(field "$D/rec-fit/fit.json" value)" 'BEGIN { exit !(l > 1.194 && l < 1.206) }' &&
    ! grep -q "does not explain" "$D/rec-fit.log" && ok ||
    { bad "the fit of the board's record did not find lift_coeff 1.2:"; grep -E '^  |warning' "$D/rec-fit.log" >&2; }
grep -v '^\[record\]\|^pulses\|^duration\|^max_width\|^cycles\|^switched\|^lost\|^pulses_late\|^tracker_latency\|^clock_rate\|^inexact' \
    "$D/rec/experiment.ini" >"$D/rec/ideal.ini"
sed 's|rec/experiment.ini|rec/ideal.ini|' "$D/rec-fit.ini" >"$D/rec-ideal.ini"
"$SWIM" fit "$D/rec-ideal.ini" -d "$D/rec-ideal" >"$D/rec-ideal.log" 2>&1 &&
    awk -v a="$(sed -n 's/.*chi-square \([0-9.e+-]*\))$/\1/p' "$D/rec-fit.log")" \
        -v b="$(sed -n 's/.*chi-square \([0-9.e+-]*\))$/\1/p' "$D/rec-ideal.log")" 'BEGIN { exit !(b > 100 * a) }' &&
    ok || bad "ideal lobes fitted the board's swim as well as its record"

# a current the experiment does not declare: robot.ini says NOT TRUSTED,
# and freed, the fit finds it
rm -rf "$D/cur" "$D/cur-fit" "$D/cur-free" "$D/slow" "$D/slow-fit"
timeout 120 "$SWIM" run scenarios/square.ini -s controller.kind=firmware -s controller.firmware="$ELF" \
    -s disturbance.current_x=0.01 -d "$D/cur" >"$D/cur.log" 2>&1 && ok || bad "the square in a current failed"
printf '[robot]\npreset = paper\n[fit]\nfree = lift_coeff drag_coeff time_offset\nexperiment = cur/experiment.ini cur/track.csv\n' >"$D/cur-fit.ini"
"$SWIM" fit "$D/cur-fit.ini" -d "$D/cur-fit" >"$D/cur-fit.log" 2>&1
grep -q "does not explain the data" "$D/cur-fit.log" && head -1 "$D/cur-fit/robot.ini" | grep -q "^; NOT TRUSTED" &&
    [ "$(grep -c "NOT TRUSTED" "$D/cur-fit/robot.ini")" -eq 3 ] &&
    grep -q '"misfit":[[:space:]]*true' "$D/cur-fit/fit.json" && grep -q '"stderr_unscaled"' "$D/cur-fit/fit.json" &&
    ok || { bad "a misfit's robot.ini did not say NOT TRUSTED:"; head -3 "$D/cur-fit/robot.ini" >&2; }
# a servo slower than [servo] says (4.8 rad/s, not 5.8): the misfit points
# to the actuator, and max_rate freed, from the datasheet's, finds its rate
# (with the robot's keys free too the fit may stop in another minimum:
# lift 1.42, max_rate 3.9 from the paper's start)
timeout 120 "$SWIM" run scenarios/square.ini -s controller.kind=firmware -s controller.firmware="$ELF" \
    -s faults.servo_max_rate=4.8 -d "$D/slow" >"$D/slow.log" 2>&1 && ok || bad "the square with a slow servo failed"
printf '[robot]\npreset = paper\n[fit]\nfree = lift_coeff drag_coeff time_offset\nexperiment = slow/experiment.ini slow/track.csv\n' >"$D/slow-fit.ini"
"$SWIM" fit "$D/slow-fit.ini" -d "$D/slow-fit" >"$D/slow-fit.log" 2>&1
grep -q "does not explain the data.*the heading misses at the gait's frequency: the actuator (free max_rate" \
    "$D/slow-fit.log" && ok || { bad "a slow servo's misfit did not point to the actuator:"; grep warning "$D/slow-fit.log" >&2; }
# the score test: the held keys whose freeing would remove most of the
# chi-square to first order (for a slow servo a current does nearly as well)
grep -q "freeing \(.* or \)*max_rate\( or .*\)* would remove most of the chi-square" "$D/slow-fit.log" &&
    grep -q "freeing current_x current_y would remove most" "$D/cur-fit.log" && ok ||
    { bad "the score test did not name max_rate and the current:"; grep -h freeing "$D/slow-fit.log" "$D/cur-fit.log" >&2; }
# a drag held 30 % low: the shape alone cannot tell (the heading misses at
# the gait's frequency too); the score test names drag_coeff
printf '[robot]\npreset = paper\ndrag_coeff = 0.7\n[fit]\nfree = time_offset\nexperiment = rec/experiment.ini rec/track.csv\n' >"$D/drag-fit.ini"
"$SWIM" fit "$D/drag-fit.ini" -d "$D/drag-fit" >"$D/drag-fit.log" 2>&1
grep -q "freeing drag_coeff would remove most of the chi-square" "$D/drag-fit.log" && ok ||
    { bad "a drag held low was not named:"; grep warning "$D/drag-fit.log" >&2; }
sed 's/^free = .*/free = time_offset max_rate/' "$D/slow-fit.ini" >"$D/slow-free.ini"
"$SWIM" fit "$D/slow-free.ini" -d "$D/slow-free" >"$D/slow-free.log" 2>&1 &&
    awk -v r="$(sed -n '/"max_rate"/,/}/p' "$D/slow-free/fit.json" | sed -n 's/^[[:space:]]*"value":[[:space:]]*\([^,]*\),*$/\1/p')" \
        'BEGIN { exit !(r > 4.79 && r < 4.81) }' && ok ||
    { bad "the slow servo's rate was not found:"; grep -E '^  |warning' "$D/slow-free.log" >&2; }
sed 's/^free = .*/free = lift_coeff drag_coeff time_offset current_x current_y/' "$D/cur-fit.ini" >"$D/cur-free.ini"
"$SWIM" fit "$D/cur-free.ini" -d "$D/cur-free" >"$D/cur-free.log" 2>&1 &&
    awk -v c="$(sed -n '/"current_x"/,/}/p' "$D/cur-free/fit.json" | sed -n 's/^[[:space:]]*"value":[[:space:]]*\([^,]*\),*$/\1/p')" \
        'BEGIN { exit !(c > 0.0099 && c < 0.0101) }' && ! grep -q "does not explain" "$D/cur-free.log" && ok ||
    { bad "the freed current was not found:"; grep -E '^  |warning' "$D/cur-free.log" >&2; }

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

# programs that are not the controller: each run ends, none hangs, and
# each is named for what it does wrong
for m in CENTRE MUTE SILENT END STALE WIDE LIAR HARDOVER WATCHDOG FLOOD HELLOONLY OLDLINK SHORTHELLO OLDELF; do
    avr-gcc -std=c99 -mmcu=atmega328p -Os -Wall -Wextra -Werror -D$m -Ifirmware -I"$D/uno" \
        tests/firmware/impostor.c firmware/swim_fw.c firmware/swim_fw_sine.c firmware/swim_link.c \
        -o "$D/impostor-$m.elf" || bad "impostor $m did not build"
done
impostor() { # mode, expected exit code, expected stop reason, words of the last line, [-s ...]
    m=$1 code_want=$2 reason=$3 words=$4
    shift 4
    rm -rf "$D/imp-$m"
    timeout 120 "$SWIM" run scenarios/square.ini -s controller.kind=firmware \
        -s controller.firmware="$PWD/$D/impostor-$m.elf" "$@" -d "$D/imp-$m" >"$D/imp-$m.log" 2>&1
    code=$?
    if [ "$code" -eq "$code_want" ] && [ "$(field "$D/imp-$m/summary.json" stop_reason)" = "$reason" ] &&
       tail -1 "$D/imp-$m.log" | grep -q "$words"; then ok
    else bad "impostor $m: exit $code, $(field "$D/imp-$m/summary.json" stop_reason): $(tail -1 "$D/imp-$m.log")"; fi
}
impostor CENTRE 1 servo_mismatch "pulses show 0"
impostor MUTE 1 link_lost "no byte from the board for 3"
impostor SILENT 1 failed "the board has stopped: no servo pulse"
impostor END 1 failed "the program halted the board"
impostor STALE 1 link_lost "repeats (it sends the same seq again and again)"
# it answers every HELLO asked and reports no cycle: no progress, link_lost
# within its table's slowest cycle (2 pi s) and 1 s, not the 30 s silence
impostor HELLOONLY 1 link_lost "no cycle reported by the board for"
awk -v t="$(field "$D/imp-HELLOONLY/summary.json" time_s)" 'BEGIN { exit !(t > 6.8 && t < 7.8) }' &&
    ok || bad "HELLOONLY caught at t = $(field "$D/imp-HELLOONLY/summary.json" time_s) s"
impostor OLDLINK 1 failed "the board speaks link v2, the host v4"
impostor SHORTHELLO 1 failed "HELLO has 24 bytes where link v4's has 25"
impostor WIDE 1 servo_out_of_range "a servo pulse of 500 us"
impostor LIAR 1 servo_out_of_range "a servo pulse of 600 us at t = 2.0[0-9] s commands phi = -81.0 deg"
impostor HARDOVER 1 servo_mismatch "the servo does not do the gait"
# restarted by its watchdog: said once, the run goes on (to no progress, for it cannot steer)
impostor WATCHDOG 3 no_progress "no progress" -s run.progress_window=15
grep -q "warning: the board restarted at t = 6.[0-9]* s (the watchdog); the run goes on" "$D/imp-WATCHDOG.log" &&
    [ "$(field "$D/imp-WATCHDOG/summary.json" board_restarts)" = 1 ] && ok ||
    bad "the watchdog's restart was not told: $(grep warning "$D/imp-WATCHDOG.log")"
# garbage between its frames: told on stderr, not only in summary.json
impostor FLOOD 3 no_progress "no progress" -s run.progress_window=15
grep -q "warning: the host rejected .* of the frames it found" "$D/imp-FLOOD.log" && ok ||
    bad "the flood was not told: $(grep warning "$D/imp-FLOOD.log")"
# the HARDOVER board is caught within 3 cycles of holding the servo (tick 400: 8 s)
awk -v t="$(field "$D/imp-HARDOVER/summary.json" time_s)" 'BEGIN { exit !(t > 8 && t < 8 + 3 * 1.6 + 0.5) }' &&
    ok || bad "HARDOVER caught late: t = $(field "$D/imp-HARDOVER/summary.json" time_s)"

# what cannot be the scenario's board is refused before anything is written
refused() { # what, program, words, [-s ...]
    what=$1 elf=$2 words=$3
    shift 3
    rm -rf "$D/ref-$what"
    "$SWIM" run scenarios/square.ini -s controller.kind=firmware -s controller.firmware="$elf" "$@" \
        -d "$D/ref-$what" >"$D/ref-$what.log" 2>&1
    code=$?
    [ "$code" -eq 2 ] && [ ! -e "$D/ref-$what" ] && [ "$(wc -l <"$D/ref-$what.log")" -eq 1 ] &&
        grep -q "$words" "$D/ref-$what.log" && ok ||
        bad "$what: exit $code, $(tail -1 "$D/ref-$what.log")"
}
refused host "$D/vector_host" "not an AVR program"
printf 'int main(void) { for (;;) ; }\n' >"$D/chip.c"
for mcu in atmega2560 attiny85 atmega168; do
    avr-gcc -mmcu=$mcu -Os "$D/chip.c" -o "$D/chip-$mcu.elf" || bad "$mcu program did not build"
done
refused atmega2560 "$D/chip-atmega2560.elf" "architecture avr6, not the ATmega328P's avr5"
refused attiny85 "$D/chip-attiny85.elf" "architecture avr25"
refused atmega168 "$D/chip-atmega168.elf" "built for the atmega168, not the ATmega328P"
avr-gcc -mmcu=atmega328p -Os "$D/chip.c" -o "$D/chip-noid.elf"
refused noid "$D/chip-noid.elf" "keeps no swim_identity"
refused oldelf "$PWD/$D/impostor-OLDELF.elf" "speaks link v2; this swimctl speaks v4: build it again with make firmware SCENARIO=scenarios/square.ini"
# a program for another robot, or with another table, names both identities
sh scripts/build-firmware.sh "$SWIM" scenarios/light_drag.ini "$D/other" >"$D/other.log" 2>&1 ||
    bad "the other robot's program did not build"
refused robot "$PWD/$D/other/swim_uno.elf" "was made for another robot (it is robot [0-9a-f]*, table [0-9a-f]*; the scenario's is robot [0-9a-f]*)"
"$SWIM" export scenarios/square.ini --points 17 -o "$D/other-table.h" >"$D/other-table.log" 2>&1 ||
    bad "the other table did not export"
refused table "$ELF" "was made for another table (it is robot [0-9a-f]*, table [0-9a-f]*; the scenario's is robot [0-9a-f]*, table [0-9a-f]*)" -s controller.table="$PWD/$D/other-table.h"

# [faults]: what a tank does to a robot, at set times
faulted() { # name, expected exit, reason, then -s ...
    n=$1 code_want=$2 reason=$3
    shift 3
    rm -rf "$D/f-$n"
    timeout 120 "$SWIM" run scenarios/square.ini -s controller.kind=firmware -s controller.firmware="$ELF" \
        -s controller.table="$PWD/$D/uno/swim_table.h" "$@" -d "$D/f-$n" >"$D/f-$n.log" 2>&1
    code=$?
    [ "$code" -eq "$code_want" ] && [ "$(field "$D/f-$n/summary.json" stop_reason)" = "$reason" ] && ok ||
        bad "fault $n: exit $code, $(field "$D/f-$n/summary.json" stop_reason): $(tail -1 "$D/f-$n.log")"
}
faulted cut-short 0 completed -s "faults.link_cut_at=30 1.5"
faulted burst 0 completed -s "faults.link_burst_at=30 1"
faulted cut-to-board 1 link_lost -s faults.link_cut_at=30 -s faults.link_cut=to_board
# centred within link_timeout (2 s) and one tick of the cut
awk -v t="$(field "$D/f-cut-to-board/summary.json" servo_centred_s)" 'BEGIN { exit !(t >= 31.9 && t <= 32.02) }' &&
    ok || bad "the board centred its servo at $(field "$D/f-cut-to-board/summary.json" servo_centred_s) s after a cut at 30 s"
faulted cut-to-host 1 link_lost -s faults.link_cut_at=30 -s faults.link_cut=to_host
# a host whose loop has died and whose link still asks for HELLO: the asks
# do not hold the board's timeout off; it stops 2 s after the last REF and
# says so (the run ends link_lost, not 30 s of swimming open loop)
faulted control-lost 1 link_lost -s faults.control_lost_at=30
awk -v t="$(field "$D/f-control-lost/summary.json" servo_centred_s)" 'BEGIN { exit !(t >= 31.9 && t <= 32.1) }' &&
    grep -q "the board says it stopped by itself (its link timeout" "$D/f-control-lost.log" && ok ||
    bad "a host that only asks: centred at $(field "$D/f-control-lost/summary.json" servo_centred_s) s: $(tail -1 "$D/f-control-lost.log")"
faulted reset 0 completed -s faults.board_reset_at=30
grep -q "warning: the board restarted at t = 30.[0-9]* s (its reset pin); the run goes on" "$D/f-reset.log" && ok ||
    bad "the reset was not told: $(grep warning "$D/f-reset.log")"
faulted servo 1 servo_mismatch -s faults.servo_stuck_at=30
faulted sensor 1 sensor_fault -s faults.sensor_stuck_at=30
# within 3 cycles of the stuck servo and 5 of the stuck sensor (at most 1.6 s each here)
awk -v a="$(field "$D/f-servo/summary.json" time_s)" -v b="$(field "$D/f-sensor/summary.json" time_s)" \
    'BEGIN { exit !(a < 30 + 3 * 1.6 + 0.5 && b < 30 + 5 * 1.6 + 0.5) }' && ok ||
    bad "stuck servo caught at $(field "$D/f-servo/summary.json" time_s) s, stuck sensor at $(field "$D/f-sensor/summary.json" time_s) s (both from 30 s)"

# a damaged link: 1, 2 and 5 % of the bytes, 10 seeds each, every run completes
for c in 0.01 0.02 0.05; do
    done_ok=0
    for seed in 1 2 3 4 5 6 7 8 9 10; do
        rm -rf "$D/c"
        timeout 120 "$SWIM" run scenarios/square.ini -s controller.kind=firmware -s controller.firmware="$ELF" \
            -s controller.link_corruption=$c -s disturbance.seed=$seed -s controller.max_time_ms=0 \
            -d "$D/c" >"$D/c.log" 2>&1 && done_ok=$((done_ok + 1))
    done
    [ "$done_ok" -eq 10 ] && ok || bad "with $c of the link's bytes damaged $done_ok of 10 seeds completed"
done
grep -q "warning: the link lost" "$D/c.log" && ok || bad "5 % damage was not told: $(grep warning "$D/c.log")"

echo "firmware tests: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
