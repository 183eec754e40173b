#!/bin/sh
# swim drive on the virtual tank against swim run, with the truth the tank
# keeps: for the square, current25 and mismatch_weak, the true cross-track
# RMS of gait mode (the host's MPC) over swim run's with the MPC, over
# RUNS runs each (the median: a waypoint switched a cycle early or late
# makes single runs bimodal); reference mode (the board's table) over
# swim run's kind = firmware; a slow, lossy tracker (30 % of the poses
# dropped, 150 ms late) over the clean runs; and one run at 1 x real time
# for the deadlines (the cycles the board swam without a gait of their own,
# its own count, and the margins the host saw) and the drive's share of a
# core: the wall-clock figures the tests do not assert.
# Usage: bench/drive.sh [SWIM] [RUNS]
set -u
SWIM=${1:-bin/swim}
RUNS=${2:-5}
D=build/bench/drive
rm -rf "$D"
mkdir -p "$D"
export SWIM_CACHE_DIR=build/bench/drive-cache
. scripts/json-field.sh
median() { sort -g | awk '{ v[NR] = $1 } END { print NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
n=0

# one: NAME SCENARIO SPEED [drive -s ...] [-- tank -s ...]: the true cross-track
one() {
    name=$1 scen=$2 speed=$3
    shift 3
    n=$((n + 1))
    port=$((30000 + ($$ + n * 37) % 20000))
    out="$D/$name"
    mkdir -p "$out"
    dargs="" targs="" side=d
    for a in "$@"; do
        if [ "$a" = "--" ]; then side=t; continue; fi
        if [ $side = d ]; then dargs="$dargs $a"; else targs="$targs $a"; fi
    done
    # shellcheck disable=SC2086
    timeout 900 "$SWIM" tank "$scen" -s controller.firmware="$ELF" --link "$out/link" \
        --tracker udp://127.0.0.1:$port --speed "$speed" -d "$out/tank" --once $targs \
        >/dev/null 2>"$out/tank.err" &
    for i in $(seq 100); do [ -L "$out/link" ] && break; sleep 0.05; done
    # shellcheck disable=SC2086
    timeout 900 "$SWIM" drive "$scen" -q -s link.port="$out/link" \
        -s tracker.source=udp://127.0.0.1:$port -s drive.time_scale="$speed" -d "$out/drive" \
        -s tank.x_min=-5 -s tank.x_max=5 -s tank.y_min=-5 -s tank.y_max=5 \
        $dargs >/dev/null 2>"$out/drive.err"
    wait
    json_field crosstrack_rms_m "$out/tank/summary.json"
}

echo "True cross-track RMS on the virtual tank at 10 x real time, median of $RUNS runs, over swim run's"
echo
echo "| scenario | swim run mpc (mm) | gait mode (mm) | ratio | runs (mm) |"
echo "|---|---|---|---|---|"
for s in square current25 mismatch_weak; do
    sh scripts/build-firmware.sh "$SWIM" "scenarios/$s.ini" "$D/uno-$s" >"$D/uno-$s.log" 2>&1 ||
        { echo "| $s | the firmware did not build | | | |"; continue; }
    ELF=$PWD/$D/uno-$s/swim_uno.elf
    "$SWIM" run "scenarios/$s.ini" -d "$D/run-$s" >/dev/null 2>&1
    m=$(json_field crosstrack_rms_m "$D/run-$s/summary.json")
    runs=""
    for r in $(seq "$RUNS"); do runs="$runs $(one "$s-gait-$r" "scenarios/$s.ini" 10)"; done
    g=$(echo "$runs" | tr ' ' '\n' | grep . | median)
    awk -v s="$s" -v m="$m" -v g="$g" -v r="$runs" 'BEGIN {
        printf "| %s | %.2f | %.2f | %.2f |", s, 1000 * m, 1000 * g, g / m
        k = split(r, v, " "); for (i = 1; i <= k; i++) printf " %.2f", 1000 * v[i]; print " |" }'
    [ "$s" = square ] && square_gait=$g
done

ELF=$PWD/$D/uno-square/swim_uno.elf
echo
"$SWIM" run scenarios/square.ini -s controller.kind=firmware -s controller.firmware="$ELF" \
    -d "$D/run-square-fw" >/dev/null 2>&1
f=$(json_field crosstrack_rms_m "$D/run-square-fw/summary.json")
runs=""
for r in $(seq 3); do runs="$runs $(one "square-ref-$r" scenarios/square.ini 10 -s drive.mode=reference)"; done
g=$(echo "$runs" | tr ' ' '\n' | grep . | median)
awk -v f="$f" -v g="$g" 'BEGIN { printf "- reference mode, the square: %.2f mm against swim run kind = firmware %.2f mm: %.2f x (median of 3)\n", 1000 * g, 1000 * f, g / f }'
runs=""
for r in $(seq 3); do
    runs="$runs $(one "square-slow-$r" scenarios/square.ini 10 -- -s tracker.drop=0.3 -s tracker.latency=0.15)"
done
g=$(echo "$runs" | tr ' ' '\n' | grep . | median)
awk -v c="${square_gait:-0}" -v g="$g" 'BEGIN { printf "- 30 %% of the poses dropped, 150 ms late (decide = auto goes a cycle ahead): %.2f mm against the clean %.2f mm: %.2f x (median of 3)\n", 1000 * g, 1000 * c, (c > 0 ? g / c : 0) }'
c=$(one square-1x scenarios/square.ini 1)
j="$D/square-1x/drive/summary.json"
awk -v c="$c" -v u="$(json_field cpu_share "$j")" -v d="$(json_field deadline_misses "$j")" \
    -v m="$(json_field min "$j")" 'BEGIN { printf "- the square at 1 x real time: %.2f mm, %d deadline misses (the least margin %.3f s), the drive used %.2f %% of a core\n", 1000 * c, d, m, 100 * u }'
for r in 1 2 3; do
    j="$D/square-gait-$r/drive/summary.json"
    [ -f "$j" ] && echo "- the square at 10 x, run $r: $(json_field deadline_misses "$j") deadline misses, the drive used $(awk -v u="$(json_field cpu_share "$j")" 'BEGIN { printf "%.2f", 100 * u }') % of a core"
done
