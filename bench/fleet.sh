#!/bin/sh
# A fleet's cost against its size: N = 1, 3, 10, 30, 100 robots in a grid
# 0.4 m apart, crossing 3 m in a 2 cm/s current across, the MPC each (its
# time budget off), every output written: the time swum, the wall time
# (without the outputs' writing), how much faster than real time, the
# wall time per robot and simulated second, and the fleet's figures.
# Figures, not tests. Usage: bench/fleet.sh [SWIM]
set -u
SWIM=${1:-bin/swim}
D=build/bench/fleet
rm -rf "$D"
mkdir -p "$D"
export SWIM_CACHE_DIR=build/bench/fleet-cache
. scripts/json-field.sh
# course N: the fleet of N robots
course() {
    awk -v n="$1" 'BEGIN {
        c = int(sqrt(n)); if (c * c < n) c++; r = int((n + c - 1) / c)
        print "[robot]\npreset = paper\n[fleet]"
        for (i = 0; i < n; i++) printf "robot = %.2f %.2f 0\n", 0.4 * (i % c) - 0.2 * (c - 1), -0.4 * int(i / c)
        print "[formation grid]"
        for (i = 0; i < n; i++) printf "slot = %.2f %.2f\n", 0.4 * (i % c) - 0.2 * (c - 1), -0.4 * int(i / c) + 0.2 * (r - 1)
        print "[waypoints]\nwp = 0 3 grid\n[disturbance]\ncurrent_x = 0.02\n[run]\nmax_time = 400" }'
}
course 1 >"$D/warm.ini" # the map identified once, before any figure
"$SWIM" fleet "$D/warm.ini" -d "$D/warm" >/dev/null 2>&1
echo "| robots | swum (s) | wall (s) | x real time | wall per robot and simulated s (ms) | least separation (m) | contacts | formation error RMS (mm) |"
echo "|---|---|---|---|---|---|---|---|"
for n in 1 3 10 30 100; do
    course "$n" >"$D/n$n.ini"
    "$SWIM" fleet "$D/n$n.ini" -s controller.max_time_ms=0 -d "$D/n$n" >"$D/n$n.log" 2>&1
    j=$D/n$n/summary.json
    [ -s "$j" ] || { echo "| $n | (did not run: $(tail -1 "$D/n$n.log")) |||||||"; continue; }
    awk -v n="$n" -v t="$(json_field time_s "$j")" -v w="$(json_field wall_s "$j")" \
        -v m="$(json_field min_separation_m "$j")" -v k="$(json_field contacts "$j")" \
        -v f="$(json_field formation_error_rms_m "$j")" 'BEGIN {
        printf "| %d | %.1f | %.2f | %.0f | %.3f | %s | %d | %.1f |\n", n, t, w, t / w,
            1000 * w / (n * t), m == "null" ? "-" : sprintf("%.3f", m), k, 1000 * f }'
done
