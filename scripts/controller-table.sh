#!/bin/sh
# Runs every closed-loop scenario with mpc, pid and open and prints the
# Markdown table of the README (summary.json figures). Outputs under OUT.
set -eu
SWIM=${SWIM:-bin/swim}
OUT=${1:-out/compare}
SCENARIOS="hold square zigzag figure8 out_and_back primitives current mismatch noise"
mkdir -p "$OUT"
field() { sed -n "s/.*\"$2\":[[:space:]]*\"*\([^,\"]*\)\"*,*/\1/p" "$1" | head -1; }
echo "| scenario | controller | reached | worst miss (m) | stop reason | time (s) | nominal (s) | lower bound (s) | heading RMS (deg) | heading RMS from cycle 5 (deg) | heading max (deg) | cross-track RMS (m) | solve median (us) |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|"
for s in $SCENARIOS; do
    for k in mpc pid open; do
        d="$OUT/$s-$k"
        "$SWIM" run "scenarios/$s.ini" -s controller.kind=$k -d "$d" 2>/dev/null || true
        j="$d/summary.json"
        done_=$(field "$j" waypoints_reached) total=$(field "$j" waypoints_total)
        if grep -q plan_steps_total "$j"; then  # a [plan]: its steps
            done_="steps $(field "$j" plan_steps_done)" total=$(field "$j" plan_steps_total)
        fi
        printf '| %s | %s | %s/%s | %.2f | %s | %.1f | %.1f | %.1f | %.2f | %.2f | %.1f | %.3f | %.0f |\n' \
            "$s" "$k" "$done_" "$total" \
            "$(field "$j" waypoint_miss_max_m)" "$(field "$j" stop_reason)" "$(field "$j" time_s)" \
            "$(field "$j" nominal_time_s)" "$(field "$j" lower_bound_time_s)" \
            "$(field "$j" heading_error_rms_deg)" "$(field "$j" heading_error_rms_settled_deg)" \
            "$(field "$j" heading_error_max_deg)" "$(field "$j" crosstrack_rms_m)" \
            "$(field "$j" solve_us_median)"
    done
done
