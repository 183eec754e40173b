#!/bin/sh
# The fleets of scenarios/ on the virtual tank against swim fleet: each
# fleet_*.ini with a port a robot, one tracker on 127.0.0.1, the drive and
# the tank at 5 x real time, the boards the square's Uno program (the
# paper's robot); the formation and station errors of both, and their
# ratio (the target: within 1.5 x). Figures, not tests.
# Usage: bench/fleet_tank.sh [SWIM]
set -u
SWIM=${1:-bin/swim}
D=$(mkdir -p build/bench/fleet-tank && cd build/bench/fleet-tank && pwd)
export SWIM_CACHE_DIR=build/bench/fleet-cache
. scripts/json-field.sh
sh scripts/build-firmware.sh "$SWIM" scenarios/square.ini "$D/uno" >"$D/uno.log" 2>&1 ||
    { echo "(the Uno program did not build: $D/uno.log)"; exit 0; }
echo "| fleet | tank: formation error RMS (mm) | swim fleet (mm) | ratio | tank: station (mm) | swim fleet (mm) |"
echo "|---|---|---|---|---|---|"
port=29700
for sc in scenarios/fleet_*.ini; do
    name=$(basename "$sc" .ini)
    n=$(grep -c '^robot[[:space:]]*=' "$sc")
    port=$((port + 1))
    ports=$(awk -v n="$n" -v d="$D/$name" 'BEGIN { for (k = 1; k <= n; k++) printf "port = %d %s-r%d\\n", k, d, k }')
    sed "s|^\[fleet\]$|[fleet]\n$ports|" "$sc" >"$D/$name.ini"
    printf '\n[tracker]\nsource = udp://127.0.0.1:%d\n[drive]\ntime_scale = 5\n[tank]\nx_min = -5\nx_max = 5\ny_min = -5\ny_max = 10\n' \
        "$port" >>"$D/$name.ini"
    rm -rf "$D/$name-tank" "$D/$name-drive" "$D/$name-sim"
    timeout 600 "$SWIM" tank "$D/$name.ini" -s controller.firmware="$D/uno/swim_uno.elf" \
        --tracker udp://127.0.0.1:$port --speed 5 --once -d "$D/$name-tank" >/dev/null 2>"$D/$name-tank.log" &
    tank=$!
    for i in $(seq 200); do [ -L "$D/$name-r$n" ] && break; sleep 0.05; done
    timeout 600 "$SWIM" drive "$D/$name.ini" -d "$D/$name-drive" >"$D/$name-drive.log" 2>&1
    wait $tank
    "$SWIM" fleet "$D/$name.ini" -d "$D/$name-sim" >"$D/$name-sim.log" 2>&1
    a=$D/$name-drive/summary.json b=$D/$name-sim/summary.json
    [ -s "$a" ] && [ -s "$b" ] || { echo "| $name | (did not run: $(tail -1 "$D/$name-drive.log")) ||||| "; continue; }
    awk -v n="$name" -v fa="$(json_field formation_error_rms_m "$a")" -v fb="$(json_field formation_error_rms_m "$b")" \
        -v sa="$(json_field station_error_rms_m "$a")" -v sb="$(json_field station_error_rms_m "$b")" 'BEGIN {
        st = sa == "null" ? "-" : sprintf("%.1f", 1000 * sa); sm = sb == "null" ? "-" : sprintf("%.1f", 1000 * sb)
        printf "| %s | %.1f | %.1f | %.2f | %s | %s |\n", n, 1000 * fa, 1000 * fb, (fb > 0 ? fa / fb : 0), st, sm }'
done
