#!/bin/sh
# Regression tests of the fleets: every scenarios/*.ini with a [fleet],
# swum by swim fleet, against tests/regression/fleet_baseline.csv.
#   tests/regression/fleet.sh SWIM          compare (exit 1 on a regression)
#   tests/regression/fleet.sh SWIM update   rewrite the baseline
# Tolerances (a change beyond them is a regression; better is reported):
#   completed               the same          contacts   never more
#   min_separation_m        -max(2 %, 2 mm)   time_s     +max(2 %, 0.5 s)
#   formation, station error RMS  +max(5 %, 1 mm)
#   current field RMS       +max(10 %, 0.2 mm/s)
# Runs are deterministic (NLopt's time budget off, max_time_ms = 0).
set -u
SWIM=$1
MODE=${2:-compare}
D=build/regression/fleet
BASE=tests/regression/fleet_baseline.csv
mkdir -p "$D"
export SWIM_CACHE_DIR=build/regression/cache
RESULTS="$D/results.csv"
COLS="scenario,completed,contacts,min_separation_m,formation_error_rms_m,station_error_rms_m,current_field_rms_m_s,time_s"
echo "$COLS" >"$RESULTS.tmp"
. scripts/json-field.sh
failures=0
for f in scenarios/*.ini; do
    grep -q '^\[fleet\]' "$f" || continue
    s=$(basename "$f" .ini)
    rm -rf "$D/$s"
    "$SWIM" fleet "$f" -s controller.max_time_ms=0 -d "$D/$s" >"$D/$s.log" 2>&1
    code=$?
    j="$D/$s/summary.json"
    if { [ "$code" -ne 0 ] && [ "$code" -ne 3 ]; } || [ ! -s "$j" ]; then
        echo "regression: fleet $s failed (exit $code): $(tail -1 "$D/$s.log")" >&2
        failures=$((failures + 1))
        continue
    fi
    row="$s"
    for k in completed contacts min_separation_m formation_error_rms_m station_error_rms_m \
             current_field_rms_m_s time_s; do
        v=$(json_field "$k" "$j")
        [ "$v" = null ] && v=nan
        row="$row,$v"
    done
    echo "$row" >>"$RESULTS.tmp"
done
mv "$RESULTS.tmp" "$RESULTS"
if [ "$MODE" = update ]; then
    [ "$failures" -eq 0 ] || { echo "regression: $failures fleets failed; the baseline is left as it was" >&2; exit 1; }
    cp "$RESULTS" "$BASE"
    echo "regression: fleet baseline rewritten ($(($(wc -l <"$BASE") - 1)) rows) in $BASE"
    exit 0
fi
[ -f "$BASE" ] || { echo "regression: no baseline $BASE (make regress-update)" >&2; exit 1; }
awk -F, '
    function num(v) { return v ~ /^-?[0-9]+(\.[0-9]*)?([eE][-+]?[0-9]+)?$/ }
    function worse(now, was, rel, abs_) { if (was == "nan") return now != "nan" ? 0 : 0
        d = now - was; lim = rel * (was < 0 ? -was : was); if (lim < abs_) lim = abs_; return d > lim }
    function head() { if (!shown++) { print "what got worse:"; print "| fleet | metric | baseline | now |"; print "|---|---|---|---|" } }
    function bad_row(n, what, a, b) { head(); printf "| %s | %s | %s | %s |\n", n, what, a, b; bad = 1 }
    NR == FNR { if (FNR > 1) base[$1] = $0; next }
    FNR == 1 { next }
    {
        total++; seen[$1] = 1; bad = 0
        if (!($1 in base)) { bad_row($1, "new, not in the baseline", "", ""); failed++; next }
        split(base[$1], b, ",")
        for (i = 3; i <= 8; i++)
            if (!num($i) && !($i == "nan" && b[i] == "nan")) bad_row($1, "column " i " not a number", b[i], $i)
        if (bad) { failed++; next }
        if ($2 != b[2]) bad_row($1, "completed", b[2], $2)
        if ($3 > b[3]) bad_row($1, "contacts", b[3], $3)
        lim = 0.02 * b[4]; if (lim < 0.002) lim = 0.002
        if (b[4] - $4 > lim) bad_row($1, "min_separation_m", b[4], $4)
        if (worse($5, b[5], 0.05, 0.001)) bad_row($1, "formation_error_rms_m", b[5], $5)
        if (b[6] != "nan" && worse($6, b[6], 0.05, 0.001)) bad_row($1, "station_error_rms_m", b[6], $6)
        if (b[7] != "nan" && worse($7, b[7], 0.10, 0.0002)) bad_row($1, "current_field_rms_m_s", b[7], $7)
        if (worse($8, b[8], 0.02, 0.5)) bad_row($1, "time_s", b[8], $8)
        failed += bad
    }
    END {
        for (k in base) if (!(k in seen)) { bad_row(k, "in the baseline, no result now", "", ""); failed++; total++ }
        printf "regression: fleets %d passed, %d failed\n", total - failed, failed
        exit failed > 0
    }' "$BASE" "$RESULTS" || exit 1
[ "$failures" -eq 0 ] || { echo "regression: $failures fleets failed" >&2; exit 1; }
