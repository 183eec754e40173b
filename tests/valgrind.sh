#!/bin/sh
# The unit tests and a closed loop of every command under valgrind
# (memcheck: invalid accesses, uninitialised values, definite leaks). One
# OpenMP thread: libgomp's thread pool is never freed, by design.
# Usage: tests/valgrind.sh SWIM TEST...
set -u
SWIM=$1
shift
export OMP_NUM_THREADS=1
export SWIM_UNDER_VALGRIND=1 # the longest statistical unit tests skip themselves
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
VG="valgrind -q --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite,indirect --suppressions=tests/firmware/simavr.valgrind.supp"
passed=0 failed=0
check() {
    if $VG "$@" >"$T/out" 2>"$T/err"; then passed=$((passed + 1))
    elif [ $? -eq 99 ]; then failed=$((failed + 1)); echo "valgrind: errors in $*" >&2; head -30 "$T/err" >&2
    else failed=$((failed + 1)); echo "valgrind: $* failed" >&2; tail -5 "$T/err" >&2; fi
}
for t in "$@"; do check "$t"; done
export SWIM_CACHE_DIR="$T/cache"
printf '[waypoints]\nwp = 0 0.3\nwp = -0.3 0.3\n[map]\npoints = 6\nh0_points = 4\n[run]\nmax_time = 30\n' >"$T/s.ini"
check "$SWIM" simulate scenarios/paper_fig6_fast.ini -s gait.cycles=3 -o "$T/t.csv" --svg "$T/t.svg"
check "$SWIM" sweep scenarios/paper_fig4.ini -s gait.cycles=3 -p robot.inertia_ratio --from 0.5 --to 1 --steps 2 -o "$T/s.csv" --svg "$T/s.svg"
check "$SWIM" identify "$T/s.ini" -o "$T/map.csv" --validate --cycles 5
check "$SWIM" run "$T/s.ini" --map "$T/map.csv" -d "$T/run"
check "$SWIM" export "$T/s.ini" --map "$T/map.csv" -o "$T/tab.h" --points 9 --asymmetries 3
check "$SWIM" run "$T/s.ini" --map "$T/map.csv" -s controller.kind=table -s controller.table="$T/tab.h" -d "$T/run2"
sh scripts/build-firmware.sh "$SWIM" "$T/s.ini" "$T/uno" "$T/map.csv" >"$T/uno.log" 2>&1 ||
    { echo "valgrind: the Uno program did not build" >&2; cat "$T/uno.log" >&2; }
check "$SWIM" run "$T/s.ini" --map "$T/map.csv" -s controller.kind=firmware -s controller.firmware="$T/uno/swim_uno.elf" \
    -s controller.link_corruption=0.01 -d "$T/run3"
check "$SWIM" campaign "$T/s.ini" -n 1 --map "$T/map.csv" -o "$T/c.csv"
check "$SWIM" fit scenarios/fit/fit.ini -s fit.starts=1 -s fit.stages=1 -s 'fit.free=lift_coeff drag_coeff time_offset' \
    -s fit.bound='lift_coeff 0.5 1.3' -d "$T/fit"
echo "valgrind: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
