#!/bin/sh
# The MPC against its oracle on the project's own courses: every scenario
# of scenarios/ with kind = mpc, swum with its estimator and again with
# [estimator] truth = true (the estimate the plant's truth each cycle, the
# map the plant's robot's): the cross-track and time of each, and their
# ratios (and, for the courses with a noisy tracker, both again with a
# clean one). What the estimator costs against perfect knowledge; figures,
# not tests.
# Usage: bench/oracle.sh [SWIM]
set -u
SWIM=${1:-bin/swim}
D=build/bench/oracle
rm -rf "$D"
mkdir -p "$D"
export SWIM_CACHE_DIR=build/bench/oracle-cache
field() { sed -n "s/^[[:space:]]*\"$1\":[[:space:]]*\"*\([^,\"]*\)\"*,*$/\1/p" "$2" | head -1; }
echo "| course | MPC cross-track (mm) | oracle (mm) | ratio | MPC time (s) | oracle (s) | ratio |"
echo "|---|---|---|---|---|---|---|"
for sc in scenarios/*.ini; do
    name=$(basename "$sc" .ini)
    grep -q '^\[waypoints\]\|^\[plan\]' "$sc" || continue
    grep -q '^kind *= *\(pid\|open\|table\|firmware\)' "$sc" && continue
    "$SWIM" run "$sc" -s controller.kind=mpc -d "$D/$name" >"$D/$name.log" 2>&1
    "$SWIM" run "$sc" -s controller.kind=mpc -s estimator.truth=true -d "$D/$name-oracle" \
        >"$D/$name-oracle.log" 2>&1
    a=$D/$name/summary.json b=$D/$name-oracle/summary.json
    [ -s "$a" ] && [ -s "$b" ] || { echo "| $name | (did not run) |||||| "; continue; }
    awk -v n="$name" -v ca="$(field crosstrack_rms_m "$a")" -v cb="$(field crosstrack_rms_m "$b")" \
        -v ta="$(field time_s "$a")" -v tb="$(field time_s "$b")" \
        -v oka="$(field stop_reason "$a")" -v okb="$(field stop_reason "$b")" 'BEGIN {
        fa = oka == "completed" ? "" : " (" oka ")"; fb = okb == "completed" ? "" : " (" okb ")"
        printf "| %s | %.1f%s | %.1f%s | %.2f | %.1f | %.1f | %.2f |\n", n, 1000 * ca, fa,
            1000 * cb, fb, (cb > 0 ? ca / cb : 0), ta, tb, (tb > 0 ? ta / tb : 0) }'
done

# The courses whose tracker is noisy, late or lossy, again with a clean
# tracker: the oracle is given the truth, the MPC only the poses, so the
# gap there is partly the tracker's, not the estimator's.
echo
echo "| course, clean tracker | MPC cross-track (mm) | oracle (mm) | ratio | MPC time (s) | oracle (s) | ratio |"
echo "|---|---|---|---|---|---|---|"
clean="-s disturbance.position_noise=0 -s disturbance.position_latency=0 -s disturbance.position_drop=0"
for sc in scenarios/*.ini; do
    name=$(basename "$sc" .ini)
    grep -q '^\[waypoints\]\|^\[plan\]' "$sc" || continue
    grep -q '^position_\(noise\|latency\|drop\)' "$sc" || continue
    # shellcheck disable=SC2086
    "$SWIM" run "$sc" -s controller.kind=mpc $clean -d "$D/$name-clean" >"$D/$name-clean.log" 2>&1
    # shellcheck disable=SC2086
    "$SWIM" run "$sc" -s controller.kind=mpc -s estimator.truth=true $clean \
        -d "$D/$name-clean-oracle" >"$D/$name-clean-oracle.log" 2>&1
    a=$D/$name-clean/summary.json b=$D/$name-clean-oracle/summary.json
    [ -s "$a" ] && [ -s "$b" ] || { echo "| $name | (did not run) |||||| "; continue; }
    awk -v n="$name" -v ca="$(field crosstrack_rms_m "$a")" -v cb="$(field crosstrack_rms_m "$b")" \
        -v ta="$(field time_s "$a")" -v tb="$(field time_s "$b")" 'BEGIN {
        printf "| %s | %.1f | %.1f | %.2f | %.1f | %.1f | %.2f |\n", n, 1000 * ca, 1000 * cb,
            (cb > 0 ? ca / cb : 0), ta, tb, (tb > 0 ? ta / tb : 0) }'
done
