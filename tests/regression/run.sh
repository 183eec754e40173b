#!/bin/sh
# Regression tests on heading error: every scenario in scenarios/, the
# closed-loop ones ([waypoints] or [plan]) with mpc, pid, the exported
# table and the Uno program built with that table running in simavr
# (kind = firmware), the open-loop (paper) ones with simulate, against
# tests/regression/baseline.csv.
#   tests/regression/run.sh SWIM          compare (exit 1 on a regression)
#   tests/regression/run.sh SWIM update   rewrite the baseline
# Tolerances (a change beyond them is a regression; better is reported):
#   waypoints_reached   never fewer         stop_reason   the same
#   heading RMS         +max(2 %, 0.02 deg)    heading max  +max(5 %, 0.2 deg)
#   cross-track RMS     +max(5 %, 0.5 mm)      time         +max(2 %, 0.5 s)
#   open loop           final x, y, theta within 1e-6 (m, rad)
# Runs are deterministic: NLopt's time budget is off (max_time_ms = 0), the
# map's identification does not depend on the thread count.
# A course with noise (a noisy, lossy tracker or sensor, a gust) has a
# second mpc row, NAME@8seeds: the mean over its disturbance seeds 1 to 8
# (the fewest waypoints reached, the largest heading error; completed only
# if all 8 were), since one seed's figures move by a fifth when a change
# only shifts which noise the robot meets.
set -u
SWIM=$1
MODE=${2:-compare}
D=build/regression
BASE=tests/regression/baseline.csv
mkdir -p "$D"
export SWIM_CACHE_DIR="$D/cache"
RESULTS="$D/results.csv"
echo "scenario,kind,waypoints_reached,heading_error_rms_deg,heading_error_max_deg,crosstrack_rms_m,time_s,stop_reason" >"$RESULTS.tmp"

field() { sed -n "s/.*\"$2\":[[:space:]]*\"*\([^,\"]*\)\"*,*/\1/p" "$1" | head -1; }

# One closed-loop run into the folder $1 (the rest: swim run's arguments):
# its figures, waypoints_reached to stop_reason, on stdout; 1 when it did
# not run (exit 0: completed; 3: swum but not completed, as current120
# stops on purpose), its log's last line then in $1.log.
swum() {
    out=$1
    shift
    rm -rf "$out"
    "$SWIM" run "$@" -s controller.max_time_ms=0 -d "$out" >"$out.log" 2>&1
    code=$?
    [ "$code" -eq 0 ] || [ "$code" -eq 3 ] || return 1
    j="$out/summary.json"
    echo "$(field "$j" waypoints_reached),$(field "$j" heading_error_rms_deg),$(field "$j" heading_error_max_deg),$(field "$j" crosstrack_rms_m),$(field "$j" time_s),$(field "$j" stop_reason)"
}


# A run that fails writes no row: it is counted here and fails the suite
# (the comparison below also names every baseline row without a result).
failures=0
for f in scenarios/*.ini; do
    s=$(basename "$f" .ini)
    grep -q '^\[fleet\]' "$f" && continue # tests/regression/fleet.sh's
    if grep -q '^\[waypoints\]\|^\[plan\]' "$f"; then
        # kind = table runs the scenario's own table (its robot, its map)
        # the table, and the Uno program built with it (scripts/build-firmware.sh)
        if ! "$SWIM" export "$f" -o "$D/$s-table.h" 2>"$D/$s-export.log" ||
           ! sh scripts/build-firmware.sh "$SWIM" "$f" "$D/$s-fw" >"$D/$s-fw.log" 2>&1; then
            echo "regression: could not export the table of $s or build its firmware:" >&2
            tail -1 "$D/$s-export.log" "$D/$s-fw.log" >&2
            failures=$((failures + 1))
        fi
        for k in mpc pid table firmware; do
            if row=$(swum "$D/$s-$k" "$f" -s controller.kind=$k \
                -s controller.table="$PWD/$D/$s-table.h" \
                -s controller.firmware="$PWD/$D/$s-fw/swim_uno.elf"); then
                echo "$s,$k,$row" >>"$RESULTS.tmp"
            else
                echo "regression: $s $k failed:" >&2; tail -1 "$D/$s-$k.log" >&2
                failures=$((failures + 1))
            fi
        done
    else
        rm -f "$D/$s.csv"
        if "$SWIM" simulate "$f" -o "$D/$s.csv" >"$D/$s.log" 2>&1; then
            tail -1 "$D/$s.csv" | awk -F, -v s="$s" '{ printf "%s,simulate,0,%s,%s,%s,%s,open_loop\n", s, $2, $3, $4, $1 }' >>"$RESULTS.tmp"
        else
            echo "regression: simulate $s failed:" >&2; tail -1 "$D/$s.log" >&2
            failures=$((failures + 1))
        fi
    fi
done
# the noisy courses over 8 seeds
for f in scenarios/*.ini; do
    s=$(basename "$f" .ini)
    grep -q '^\[waypoints\]\|^\[plan\]' "$f" || continue
    grep -q '^\[fleet\]' "$f" && continue
    grep -q '^\(position_noise\|heading_noise_deg\|position_drop\|current_turbulence\)[[:space:]]*=' "$f" || continue
    rows="$D/$s-seeds.csv"
    : >"$rows"
    for seed in 1 2 3 4 5 6 7 8; do
        out="$D/$s-mpc-seed$seed"
        if row=$(swum "$out" "$f" -s controller.kind=mpc -s disturbance.seed=$seed); then
            echo "$row" >>"$rows"
        else
            echo "regression: $s mpc seed $seed failed:" >&2; tail -1 "$out.log" >&2
            failures=$((failures + 1))
        fi
    done
    [ "$(wc -l <"$rows")" -eq 8 ] || continue
    awk -F, -v s="$s" '
        NR == 1 || $1 < wp { wp = $1 }
        NR == 1 || $3 > hmax { hmax = $3 }
        { h += $2; x += $4; t += $5; if ($6 != "completed" && stop == "") stop = $6 }
        END { printf "%s@8seeds,mpc,%d,%.17g,%.17g,%.17g,%.17g,%s\n", s, wp, h / NR, hmax, x / NR, t / NR, stop == "" ? "completed" : stop }' \
        "$rows" >>"$RESULTS.tmp"
done
mv "$RESULTS.tmp" "$RESULTS"
if [ "$MODE" = update ] && [ "$failures" -gt 0 ]; then
    echo "regression: $failures runs failed; the baseline is left as it was" >&2
    exit 1
fi

if [ "$MODE" = update ]; then
    cp "$RESULTS" "$BASE"
    echo "regression: baseline rewritten ($(($(wc -l <"$BASE") - 1)) rows) in $BASE"
    exit 0
fi
if [ ! -f "$BASE" ]; then
    echo "regression: no baseline $BASE (make regress-update)" >&2
    exit 1
fi

# For simulate rows the columns hold x, y, theta, t.
awk -F, '
    function worse(now, was, rel, abs_) { d = now - was; lim = rel * (was < 0 ? -was : was); if (lim < abs_) lim = abs_; return d > lim }
    function moved(now, was) { d = now - was; return d > 1e-6 || d < -1e-6 }
    function head() { if (!shown++) { print "what got worse:"; print "| scenario | metric | baseline | now | change |"; print "|---|---|---|---|---|" } }
    NR == FNR { if (FNR > 1) base[$1 "," $2] = $0; next }
    FNR == 1 { next }
    {
        key = $1 "," $2; total++; seen[key] = 1
        if (!(key in base)) { head(); printf "| %s | %s | new, not in the baseline | | |\n", $1, $2; next }
        split(base[key], b, ","); bad = 0
        # a figure the run did not give is a failure, never a 0 (which would read as better)
        for (i = 3; i <= 7; i++)
            if ($i !~ /^-?[0-9]+(\.[0-9]*)?([eE][-+]?[0-9]+)?$/) {
                head(); printf "| %s | %s | column %d missing or not a number: \"%s\" | | |\n", $1, $2, i, $i; bad = 1 }
        if (NF != 8 || $8 == "") { head(); printf "| %s | %s | no stop reason | | |\n", $1, $2; bad = 1 }
        if (bad) { failed++; next }
        if ($2 == "simulate") {
            if (moved($4, b[4]) || moved($5, b[5]) || moved($6, b[6])) {
                head(); printf "| %s | open-loop final pose | %s, %s, %s | %s, %s, %s | moved |\n", $1, b[4], b[5], b[6], $4, $5, $6; bad = 1 }
        } else {
            if ($8 != b[8]) { head(); printf "| %s | %s stop_reason | %s | %s | |\n", $1, $2, b[8], $8; bad = 1 }
            if ($3 < b[3]) { head(); printf "| %s | %s waypoints_reached | %s | %s | %d |\n", $1, $2, b[3], $3, $3 - b[3]; bad = 1 }
            if (worse($4, b[4], 0.02, 0.02)) { head(); printf "| %s | %s heading_error_rms_deg | %s | %s | %+.3f |\n", $1, $2, b[4], $4, $4 - b[4]; bad = 1 }
            if (worse($5, b[5], 0.05, 0.2)) { head(); printf "| %s | %s heading_error_max_deg | %s | %s | %+.3f |\n", $1, $2, b[5], $5, $5 - b[5]; bad = 1 }
            if (worse($6, b[6], 0.05, 0.0005)) { head(); printf "| %s | %s crosstrack_rms_m | %s | %s | %+.5f |\n", $1, $2, b[6], $6, $6 - b[6]; bad = 1 }
            if (worse($7, b[7], 0.02, 0.5)) { head(); printf "| %s | %s time_s | %s | %s | %+.2f |\n", $1, $2, b[7], $7, $7 - b[7]; bad = 1 }
            if (!bad && ($4 < b[4] - 1e-9 || $6 < b[6] - 1e-12 || $7 < b[7] - 1e-9)) better++
        }
        failed += bad
    }
    END {
        for (key in base) if (!(key in seen)) {
            head(); split(key, k, ","); printf "| %s | %s | in the baseline, no result now | | |\n", k[1], k[2]; failed++; total++ }
        if (better) printf "regression: %d rows improved on the baseline (make regress-update to keep them)\n", better
        printf "regression: %d passed, %d failed\n", total - failed, failed
        exit failed > 0
    }' "$BASE" "$RESULTS" || exit 1
[ "$failures" -eq 0 ] || { echo "regression: $failures runs failed" >&2; exit 1; }
