#!/bin/sh
# make bench: runs every benchmark and writes bench/RESULTS.md with the
# machine and the commit the figures came from. Figures only: nothing here
# passes or fails on a time.
set -u
OUT=bench/RESULTS.md
TMP=$(mktemp)
{
    echo "# Benchmark results"
    echo
    echo "Written by \`make bench\` on $(date -u '+%Y-%m-%d %H:%M UTC')."
    echo
    echo "- machine: $(uname -srm), $(nproc) cores, $(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -1)"
    echo "- memory: $(awk '/MemTotal/ { printf "%.1f GiB", $2 / 1048576 }' /proc/meminfo)"
    echo "- commit: $(git rev-parse --short HEAD 2>/dev/null || echo unknown)$(git diff --quiet 2>/dev/null || echo ' (with uncommitted changes)')"
    echo "- compiler: $(${CC:-cc} --version | head -1)"
    for b in "$@"; do
        echo
        echo "## $(basename "$b")"
        echo
        "$b"
    done
    echo
    echo "## The board in the loop (bench/sitl.sh)"
    echo
    sh bench/sitl.sh bin/swim
    echo
    echo "## swim drive on the virtual tank (bench/drive.sh)"
    echo
    sh bench/drive.sh bin/swim
    echo
    echo "## The MPC against its oracle (bench/oracle.sh)"
    echo
    sh bench/oracle.sh bin/swim
    echo
    echo "## The robots unlike their map, fitted (bench/oracle_fitted.sh)"
    echo
    sh bench/oracle_fitted.sh bin/swim bin/tracker
    echo
    echo "## A fleet's cost against its size (bench/fleet.sh)"
    echo
    sh bench/fleet.sh bin/swim
    echo
    echo "## The fleets on the virtual tank (bench/fleet_tank.sh)"
    echo
    sh bench/fleet_tank.sh bin/swim
    echo
    echo "## From a drive to a fitted robot (bench/road.sh)"
    echo
    sh bench/road.sh bin/swim
    echo
    echo "## The whole job: swim run"
    echo
    export SWIM_CACHE_DIR=build/bench/cache
    rm -rf "$SWIM_CACHE_DIR" # so that the first run identifies the map
    bin/swim run scenarios/square.ini -d build/bench/first >/dev/null 2>&1
    bin/swim run scenarios/square.ini -d build/bench/second >/dev/null 2>&1
    for r in first second; do
        j=build/bench/$r/summary.json
        w=$(sed -n 's/.*"wall_s":[[:space:]]*\([^,]*\),*/\1/p' "$j")
        t=$(sed -n 's/.*"time_s":[[:space:]]*\([^,]*\),*/\1/p' "$j")
        m=$(sed -n 's/.*"max_rss_kb":[[:space:]]*\([^,]*\),*/\1/p' "$j")
        awk -v r="$r" -v w="$w" -v t="$t" -v m="$m" 'BEGIN {
            printf "- %s run of the square (mpc, %s): %.2f s wall for %.1f s swum, %.3f s wall per simulated minute, peak memory %.1f MiB\n",
                r, r == "first" ? "the map identified and cached" : "the map from the cache", w, t, w / (t / 60), m / 1024 }'
    done
} >"$TMP" 2>&1
mkdir -p bench
mv "$TMP" "$OUT"
cat "$OUT"
