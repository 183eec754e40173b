#!/bin/sh
# The robots unlike their map, fitted: for every scenario of scenarios/ whose
# [plant] differs from its [robot] (keys other than `change`), the three
# experiments of scenarios/fit/ swum by that plant (swim simulate, 30 Hz,
# the tracker's noise 2 mm and 1 deg: bin/tracker, seeded), swim fit from
# the course's [robot] with lift_coeff drag_coeff inertia_total
# inertia_ratio flap_open_time free (the mass weighed: the plant's, since
# the fit sees mass, lift, drag and inertia only in one combination), and
# the course swum by the MPC on the fitted robot's map. Against the MPC
# on the course's own [robot] and the oracle: what calibration buys where
# the estimator's scales cannot say how the plant differs. Figures, not
# tests.
# Usage: bench/oracle_fitted.sh [SWIM] [TRACKER]
set -u
SWIM=${1:-bin/swim}
TRACKER=${2:-bin/tracker}
D=build/bench/oracle-fitted
rm -rf "$D"
mkdir -p "$D"
export SWIM_CACHE_DIR=build/bench/oracle-cache
FREE="lift_coeff drag_coeff inertia_total inertia_ratio flap_open_time"
# course SCENARIO: one robot's course in closed loop (waypoints or a plan;
# a fleet's is swim fleet's)
course() { grep -q '^\[waypoints\]\|^\[plan\]' "$1" && ! grep -q '^\[fleet\]' "$1"; }
. scripts/json-field.sh
# section FILE NAME: the key = value lines of [NAME]
section() { awk -v s="[$2]" '/^\[/ { in_s = $0 == s; next } in_s && /=/ && !/^[;#]/' "$1"; }
mpc() { # SCENARIO OUT ARGS...
    sc=$1 out=$2
    shift 2
    "$SWIM" run "$sc" -s controller.kind=mpc -s controller.max_time_ms=0 "$@" -d "$out" \
        >"$out.log" 2>&1
}
echo "| course | MPC on [robot] (mm) | MPC on the fitted robot (mm) | oracle (mm) | fitted / oracle | fit's reduced chi-square | fit's warnings |"
echo "|---|---|---|---|---|---|---|"
for sc in scenarios/*.ini; do
    name=$(basename "$sc" .ini)
    course "$sc" || continue
    plant=$(section "$sc" plant | grep -v '^change[[:space:]]*=' | tr -d ' \t')
    [ -n "$plant" ] || continue
    dir=$D/$name
    mkdir -p "$dir"
    truth=""
    for kv in $plant; do truth="$truth -s robot.$kv"; done
    seed=21
    for e in straight turn sequence; do
        cp "scenarios/fit/$e.ini" "$dir/"
        # shellcheck disable=SC2086
        "$SWIM" simulate "scenarios/fit/$e.ini" $truth -s sim.sample_dt=0.033333333333333333 \
            -o "$dir/$e.sim" 2>/dev/null &&
            "$TRACKER" --seed $seed --position-sigma 0.002 --heading-sigma-deg 1 \
                <"$dir/$e.sim" >"$dir/$e.csv"
        seed=$((seed + 1))
    done
    mass=$(echo "$plant" | sed -n 's/^mass=//p')
    {
        echo "[robot]"
        section "$sc" robot
        echo "flap_open_time = 0.05"
        [ -n "$mass" ] && echo "mass = $mass"
        echo "[fit]"
        echo "free = $FREE"
        for e in straight turn sequence; do echo "experiment = $e.ini $e.csv"; done
        echo "position_sigma = 0.002"
        echo "heading_sigma_deg = 1"
    } >"$dir/fit.ini"
    "$SWIM" fit "$dir/fit.ini" -d "$dir/fit" >"$dir/fit.log" 2>&1
    fitted=$(sed -n 's/^;   \(-s robot\..*\)$/\1/p' "$dir/fit/robot.ini" 2>/dev/null)
    [ -n "$fitted" ] || { echo "| $name | (the fit failed: $dir/fit.log) |||||| "; continue; }
    [ -n "$mass" ] && fitted="$fitted -s robot.mass=$mass"
    mpc "$sc" "$dir/own"
    # shellcheck disable=SC2086
    mpc "$sc" "$dir/fitted" $fitted
    mpc "$sc" "$dir/oracle" -s estimator.truth=true
    a=$dir/own/summary.json b=$dir/fitted/summary.json c=$dir/oracle/summary.json
    [ -s "$a" ] && [ -s "$b" ] && [ -s "$c" ] || { echo "| $name | (did not run) |||||| "; continue; }
    chi=$(sed -n 's/.*reduced chi-square \([0-9.e+-]*\).*/\1/p' "$dir/fit.log" | tail -1)
    warn=$(grep -c '^warning:' "$dir/fit.log")
    awk -v n="$name" -v ca="$(json_field crosstrack_rms_m "$a")" -v cb="$(json_field crosstrack_rms_m "$b")" \
        -v cc="$(json_field crosstrack_rms_m "$c")" -v chi="$chi" -v w="$warn" 'BEGIN {
        printf "| %s | %.1f | %.1f | %.1f | %.2f | %s | %d |\n", n, 1000 * ca, 1000 * cb,
            1000 * cc, (cc > 0 ? cb / cc : 0), chi, w }'
done
