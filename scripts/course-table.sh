#!/bin/sh
# The courses table of the README ("The MPC against the PID, course by
# course"): every closed-loop scenario but the primitives, with mpc, mpc
# without the estimator and pid, NLopt's time budget off (reproducible),
# and the checks the table is meant to show. Outputs under OUT.
set -eu
SWIM=${SWIM:-bin/swim}
OUT=${1:-out/courses}
mkdir -p "$OUT"
field() { sed -n "s/.*\"$2\":[[:space:]]*\"*\([^,\"]*\)\"*,*/\1/p" "$1" | head -1; }
# a course with a current (steady, stepped, sheared, swirling, gusting), a
# plant unlike the model, or a sensor or tracker that is noisy, biased, late
# or lossy
disturbed() {
    grep -q '^\(current_[xy]\|current_change\|current_gradient\|current_turbulence\|heading_noise_deg\|heading_bias_deg\|position_noise\|position_latency\|position_drop\)[[:space:]]*=\|^\[plant\]' "$1"
}

ROWS="$OUT/rows.txt"
: >"$ROWS"
echo "| course | disturbed | mpc: stop, time (s), cross-track (mm), heading RMS (deg) | mpc, estimator off | pid | cross-track mpc / pid |"
echo "|---|---|---|---|---|---|"
for f in scenarios/*.ini; do
    s=$(basename "$f" .ini)
    grep -q '^\[waypoints\]' "$f" || continue
    grep -q '^\[fleet\]' "$f" && continue # swim fleet's
    line=""
    for v in mpc noest pid; do
        d="$OUT/$s-$v"
        case $v in
            mpc) set -- -s controller.kind=mpc ;;
            noest) set -- -s controller.kind=mpc -s estimator.enabled=false ;;
            pid) set -- -s controller.kind=pid ;;
        esac
        code=0
        "$SWIM" run "$f" "$@" -s controller.max_time_ms=0 -d "$d" 2>"$d.log" || code=$?
        if [ "$code" -ne 0 ] && [ "$code" -ne 3 ]; then
            echo "course-table: $s ($v) failed: $(tail -1 "$d.log")" >&2
            exit 1
        fi
        j="$d/summary.json"
        line="$line $(field "$j" stop_reason) $(field "$j" time_s) $(field "$j" crosstrack_rms_m) $(field "$j" heading_error_rms_deg)"
    done
    dist=no
    if disturbed "$f"; then dist=yes; fi
    echo "$s $dist$line" >>"$ROWS"
done
awk '
    function cell(i) { return sprintf("%s, %.1f, %.1f, %.1f", $(i), $(i + 1), 1000 * $(i + 2), $(i + 3)) }
    {
        ratio = $13 > 0 ? $5 / $13 : 0
        printf "| %s | %s | %s | %s | %s | %.2f |\n", $1, $2, cell(3), cell(7), cell(11), ratio
        if ($2 == "yes") r[n++] = ratio
        if ($3 != "completed" && $11 == "completed") incomplete = incomplete " " $1
        if ($5 > $13 + 0.005) worse = worse " " $1
        if ($11 == "completed" && $4 > 1.02 * $12) slower = slower " " $1
        if ($3 == "no_progress") swept = swept sprintf(" %s (%.0f s)", $1, $4)
    }
    END {
        for (i = 0; i < n; i++) for (j = i + 1; j < n; j++) if (r[j] < r[i]) { t = r[i]; r[i] = r[j]; r[j] = t }
        med = n % 2 ? r[(n - 1) / 2] : (r[n / 2 - 1] + r[n / 2]) / 2
        printf "\n- cross-track mpc / pid, median over the %d disturbed courses: %.2f\n", n, med
        printf "- courses pid completes and mpc does not:%s\n", incomplete ? incomplete : " none"
        printf "- courses where mpc is more than 5 mm worse than pid in cross-track:%s\n", worse ? worse : " none"
        printf "- courses where mpc takes more than 1.02 x pid'"'"'s time:%s\n", slower ? slower : " none"
        printf "- mpc stopped for no progress:%s\n", swept ? swept : " none"
    }' "$ROWS"
