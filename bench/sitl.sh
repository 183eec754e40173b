#!/bin/sh
# The board in the loop against its own table on the host: for every
# scenario with waypoints, the heading error RMS of kind = firmware over
# that of kind = table (the same table), as shipped and with the board's
# costs taken away one at a time: the 10 Hz reference stream (50 Hz:
# every tick), and a board that ticks at 100 Hz instead of 50
# (TICK_HZ=100). (A faster servo is not among them: the servo's keys are
# part of the program's identity, so a program made for 5.8 rad/s is
# refused for a scenario that says 100.) Also the
# error of the cycle means the board measures (its 10-bit ADC and 50 Hz
# sampling), how much faster than real time the run is and the busiest
# tick. Usage: bench/sitl.sh [SWIM]
set -u
SWIM=${1:-bin/swim}
D=build/bench/sitl
mkdir -p "$D"
export SWIM_CACHE_DIR=build/bench/sitl-cache
field() { sed -n "s/.*\"$2\":[[:space:]]*\"*\([^,\"]*\)\"*,*/\1/p" "$1" | head -1; }
rms() { field "$D/$1/summary.json" heading_error_rms_deg; }

echo "Heading error RMS of the board in the loop over its table's on the host (1.00: as well)"
echo
echo "| scenario | table (deg) | firmware / table | reference at 50 Hz | 100 Hz ticks | board's mean error RMS (deg) | x real time | busiest tick (AVR cycles) |"
echo "|---|---|---|---|---|---|---|---|"
for f in scenarios/*.ini; do
    grep -q '^\[waypoints\]' "$f" || continue
    grep -q '^\[fleet\]' "$f" && continue # swim fleet's
    s=$(basename "$f" .ini)
    if ! sh scripts/build-firmware.sh "$SWIM" "$f" "$D/$s-uno" >"$D/$s-uno.log" 2>&1; then
        echo "| $s | the firmware did not build | | | | | | |"
        continue
    fi
    TICK_HZ=100 sh scripts/build-firmware.sh "$SWIM" "$f" "$D/$s-uno100" >"$D/$s-uno100.log" 2>&1 ||
        echo "bench/sitl.sh: the 100 Hz firmware of $s did not build" >&2
    run() { # name, extra settings
        n=$1
        shift
        rm -rf "${D:?}/$s-$n"
        "$SWIM" run "$f" -s controller.table="$PWD/$D/$s-uno/swim_table.h" \
            -s controller.firmware="$PWD/$D/$s-uno/swim_uno.elf" -s controller.max_time_ms=0 \
            -d "$D/$s-$n" "$@" >"$D/$s-$n.log" 2>&1 ||
            [ $? -eq 3 ] || echo "bench/sitl.sh: $s $n failed: $(tail -1 "$D/$s-$n.log")" >&2
    }
    run table -s controller.kind=table
    run fw -s controller.kind=firmware
    run stream -s controller.kind=firmware -s controller.reference_hz=50
    run hz100 -s controller.kind=firmware -s controller.firmware="$PWD/$D/$s-uno100/swim_uno.elf"
    t=$(rms "$s-table")
    j="$D/$s-fw/summary.json"
    awk -v s="$s" -v t="$t" -v a="$(rms "$s-fw")" -v c="$(rms "$s-stream")" \
        -v h="$(rms "$s-hz100")" -v e="$(field "$j" firmware_mean_error_rms_deg)" \
        -v x="$(field "$j" realtime_factor)" -v m="$(field "$j" firmware_max_tick_cycles)" 'BEGIN {
        printf "| %s | %.2f | %.3f | %.3f | %.3f | %.3f | %.0f | %d |\n", s, t, a / t, c / t, h / t, e, x, m }'
done | tee "$D/rows.md"
echo
# medians of the ratios
awk -F'|' '{ for (i = 4; i <= 8; i++) v[i, NR] = $i + 0; n = NR }
    END {
        split("firmware / table,reference at 50 Hz,100 Hz ticks,board mean error (deg),x real time", name, ",")
        for (i = 4; i <= 8; i++) {
            m = 0
            for (r = 1; r <= n; r++) a[r] = v[i, r]
            for (p = 1; p <= n; p++) for (q = p + 1; q <= n; q++) if (a[q] < a[p]) { x = a[p]; a[p] = a[q]; a[q] = x }
            printf "- median %s: %.3f (min %.3f, max %.3f)\n", name[i - 3], n % 2 ? a[(n + 1) / 2] : (a[n / 2] + a[n / 2 + 1]) / 2, a[1], a[n]
        }
    }' "$D/rows.md"
