#!/bin/sh
# The MPC against its oracle on the project's own courses: every scenario
# of scenarios/ with kind = mpc, swum with its estimator and again with
# [estimator] truth = true (the estimate the plant's truth each cycle, the
# map the plant's robot's): the cross-track and time of each, and their
# ratios (and, for the courses with a noisy tracker, both again with a
# clean one; for the courses with noise, the means over eight seeds). What
# the estimator costs against perfect knowledge; figures, not tests.
# NLopt's time budget is off (max_time_ms = 0), as in the regression tests,
# so the figures do not depend on the machine.
# Usage: bench/oracle.sh [SWIM]
set -u
SWIM=${1:-bin/swim}
D=build/bench/oracle
rm -rf "$D"
mkdir -p "$D"
export SWIM_CACHE_DIR=build/bench/oracle-cache
# course SCENARIO: one robot's course in closed loop (waypoints or a plan;
# a fleet's is swim fleet's)
course() { grep -q '^\[waypoints\]\|^\[plan\]' "$1" && ! grep -q '^\[fleet\]' "$1"; }
. scripts/json-field.sh
# pair SCENARIO OUT [ARGS...]: the MPC into OUT and its oracle into OUT-oracle
pair() {
    sc=$1 out=$2
    shift 2
    "$SWIM" run "$sc" -s controller.kind=mpc -s controller.max_time_ms=0 "$@" -d "$out" \
        >"$out.log" 2>&1
    "$SWIM" run "$sc" -s controller.kind=mpc -s controller.max_time_ms=0 -s estimator.truth=true \
        "$@" -d "$out-oracle" >"$out-oracle.log" 2>&1
}
echo "| course | MPC cross-track (mm) | oracle (mm) | ratio | MPC time (s) | oracle (s) | ratio |"
echo "|---|---|---|---|---|---|---|"
for sc in scenarios/*.ini; do
    name=$(basename "$sc" .ini)
    course "$sc" || continue
    grep -q '^kind *= *\(pid\|open\|table\|firmware\)' "$sc" && continue
    pair "$sc" "$D/$name"
    a=$D/$name/summary.json b=$D/$name-oracle/summary.json
    [ -s "$a" ] && [ -s "$b" ] || { echo "| $name | (did not run) |||||| "; continue; }
    awk -v n="$name" -v ca="$(json_field crosstrack_rms_m "$a")" -v cb="$(json_field crosstrack_rms_m "$b")" \
        -v ta="$(json_field time_s "$a")" -v tb="$(json_field time_s "$b")" \
        -v oka="$(json_field stop_reason "$a")" -v okb="$(json_field stop_reason "$b")" 'BEGIN {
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
    course "$sc" || continue
    grep -q '^position_\(noise\|latency\|drop\)' "$sc" || continue
    # shellcheck disable=SC2086
    pair "$sc" "$D/$name-clean" $clean
    a=$D/$name-clean/summary.json b=$D/$name-clean-oracle/summary.json
    [ -s "$a" ] && [ -s "$b" ] || { echo "| $name | (did not run) |||||| "; continue; }
    awk -v n="$name" -v ca="$(json_field crosstrack_rms_m "$a")" -v cb="$(json_field crosstrack_rms_m "$b")" \
        -v ta="$(json_field time_s "$a")" -v tb="$(json_field time_s "$b")" 'BEGIN {
        printf "| %s | %.1f | %.1f | %.2f | %.1f | %.1f | %.2f |\n", n, 1000 * ca, 1000 * cb,
            (cb > 0 ? ca / cb : 0), ta, tb, (tb > 0 ? ta / tb : 0) }'
done

# The courses with noise over disturbance seeds 1 to 8 (the means): one
# seed's figures move by a fifth with which noise the robot meets.
echo
echo "| course, seeds 1 to 8 | MPC cross-track (mm) | oracle (mm) | ratio | MPC time (s) | oracle (s) | ratio |"
echo "|---|---|---|---|---|---|---|"
for sc in scenarios/*.ini; do
    name=$(basename "$sc" .ini)
    course "$sc" || continue
    grep -q '^\(position_noise\|heading_noise_deg\|position_drop\|current_turbulence\)[[:space:]]*=' "$sc" ||
        continue
    rows=$D/$name-seeds.txt
    : >"$rows"
    for seed in 1 2 3 4 5 6 7 8; do
        pair "$sc" "$D/$name-s$seed" -s disturbance.seed=$seed
        a=$D/$name-s$seed/summary.json b=$D/$name-s$seed-oracle/summary.json
        [ -s "$a" ] && [ -s "$b" ] || continue
        echo "$(json_field crosstrack_rms_m "$a") $(json_field crosstrack_rms_m "$b") $(json_field time_s "$a") $(json_field time_s "$b")" >>"$rows"
    done
    awk -v n="$name" '{ ca += $1; cb += $2; ta += $3; tb += $4 }
        END { if (NR != 8) { printf "| %s | (%d of 8 ran) |||||| \n", n, NR; exit }
              printf "| %s | %.1f | %.1f | %.2f | %.1f | %.1f | %.2f |\n", n, 1000 * ca / 8, 1000 * cb / 8,
                  (cb > 0 ? ca / cb : 0), ta / 8, tb / 8, (tb > 0 ? ta / tb : 0) }' "$rows"
done

# The courses whose current steps, over seeds 1 to 8: the MPC as it is,
# told the cycle of each step ([estimator] told_changes: a change detector
# that never waits), and the oracle. What is left between the told MPC and
# the oracle is learning the new current's size from the poses, which no
# detector can shorten.
echo
echo "| course, seeds 1 to 8 | MPC cross-track (mm) | told the steps (mm) | oracle (mm) | told / oracle | MPC time (s) | told (s) |"
echo "|---|---|---|---|---|---|---|"
for sc in scenarios/*.ini; do
    name=$(basename "$sc" .ini)
    course "$sc" || continue
    grep -q '^current_change[[:space:]]*=' "$sc" || continue
    rows=$D/$name-told.txt
    : >"$rows"
    for seed in 1 2 3 4 5 6 7 8; do
        a=$D/$name-s$seed/summary.json b=$D/$name-s$seed-oracle/summary.json
        [ -s "$a" ] && [ -s "$b" ] || pair "$sc" "$D/$name-s$seed" -s disturbance.seed=$seed
        "$SWIM" run "$sc" -s controller.kind=mpc -s controller.max_time_ms=0 \
            -s estimator.told_changes=true -s disturbance.seed=$seed -d "$D/$name-s$seed-told" \
            >"$D/$name-s$seed-told.log" 2>&1
        c=$D/$name-s$seed-told/summary.json
        [ -s "$a" ] && [ -s "$b" ] && [ -s "$c" ] || continue
        echo "$(json_field crosstrack_rms_m "$a") $(json_field crosstrack_rms_m "$c") $(json_field crosstrack_rms_m "$b") $(json_field time_s "$a") $(json_field time_s "$c")" >>"$rows"
    done
    awk -v n="$name" '{ ca += $1; cc += $2; cb += $3; ta += $4; tc += $5 }
        END { if (NR != 8) { printf "| %s | (%d of 8 ran) |||||| \n", n, NR; exit }
              printf "| %s | %.1f | %.1f | %.1f | %.2f | %.1f | %.1f |\n", n, 1000 * ca / 8,
                  1000 * cc / 8, 1000 * cb / 8, (cb > 0 ? cc / cb : 0), ta / 8, tc / 8 }' "$rows"
done

# The courses in a steady current and no noise, deterministic, again with
# the current 3 % and 1.5 % weaker and stronger: a corner's turn can start a
# cycle earlier or later for a few mm/s of difference in the estimate, so
# one course's ratio can be a knife's edge; the mean over the five says
# what the estimator costs there.
echo
echo "| course, current x 0.97 to 1.03 | MPC cross-track (mm) | oracle (mm) | ratio | the course's own ratio | ratios of the five |"
echo "|---|---|---|---|---|---|"
for sc in scenarios/*.ini; do
    name=$(basename "$sc" .ini)
    course "$sc" || continue
    grep -q '^kind *= *\(pid\|open\|table\|firmware\)' "$sc" && continue
    grep -q '^current_[xy][[:space:]]*=' "$sc" || continue
    grep -q '^\(position_noise\|position_latency\|position_drop\|heading_noise_deg\|current_turbulence\|current_change\|current_gradient\)' "$sc" &&
        continue
    cx=$(sed -n 's/^current_x[[:space:]]*=[[:space:]]*\([^[:space:];]*\).*/\1/p' "$sc" | head -1)
    cy=$(sed -n 's/^current_y[[:space:]]*=[[:space:]]*\([^[:space:];]*\).*/\1/p' "$sc" | head -1)
    rows=$D/$name-around.txt
    : >"$rows"
    for f in 0.97 0.985 1 1.015 1.03; do
        args=$(awk -v f="$f" -v x="${cx:-0}" -v y="${cy:-0}" 'BEGIN {
            printf "-s disturbance.current_x=%.10g -s disturbance.current_y=%.10g", f * x, f * y }')
        # shellcheck disable=SC2086
        pair "$sc" "$D/$name-c$f" $args
        a=$D/$name-c$f/summary.json b=$D/$name-c$f-oracle/summary.json
        [ -s "$a" ] && [ -s "$b" ] || continue
        echo "$f $(json_field crosstrack_rms_m "$a") $(json_field crosstrack_rms_m "$b")" >>"$rows"
    done
    awk -v n="$name" '{ ca += $2; cb += $3; r[NR] = ($3 > 0 ? $2 / $3 : 0); if ($1 == 1) own = r[NR] }
        END { if (NR != 5) { printf "| %s | (%d of 5 ran) ||||| \n", n, NR; exit }
              s = sprintf("%.2f", r[1]); for (i = 2; i <= 5; i++) s = s sprintf(", %.2f", r[i])
              printf "| %s | %.1f | %.1f | %.2f | %.2f | %s |\n", n, 1000 * ca / 5, 1000 * cb / 5,
                  (cb > 0 ? ca / cb : 0), own, s }' "$rows"
done
