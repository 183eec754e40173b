#!/bin/sh
# Water that changes and a tracker as real as it, through swim run: the
# true current in cycles.csv steps when the scenario says, the tracker's
# noise, latency and lost poses are what the keys say, the estimator
# follows a step, the integral of integral LOS is held beside the MPC's
# estimator, and bad [disturbance] values are refused (exit 2, one line
# naming file:line and key).
# Usage: tests/cli/water.sh path/to/swim
set -u
SWIM=$1
. tests/cli/lib.sh
export SWIM_CACHE_DIR=${SWIM_CACHE_DIR:-build/cache}

# col FILE NAME: the column's number in a CSV header
col() { head -1 "$1" | tr ',' '\n' | grep -nx "$2" | cut -d: -f1; }
# same A B: two cycles.csv alike but for solve_us (a wall-clock time)
same() {
    for f in "$1" "$2"; do
        awk -F, -v s="$(col "$f" solve_us)" 'BEGIN { OFS = "," } { $s = ""; print }' "$f" >"$f.cmp"
    done
    cmp -s "$1.cmp" "$2.cmp"
}

# ---- the step: the truth in cycles.csv, the estimate following it --------
expect 0 "$SWIM" run scenarios/current_step.ini -d "$T/step"
C="$T/step/cycles.csv"
t=$(col "$C" t_s) cx=$(col "$C" current_x_m_s) cy=$(col "$C" current_y_m_s)
ex=$(col "$C" est_current_x_m_s) ey=$(col "$C" est_current_y_m_s)
awk -F, -v t="$t" -v cx="$cx" -v cy="$cy" 'NR > 1 {
        if ($t < 30 && ($cx != 0 || $cy != -0.01445)) bad = 1
        if ($t >= 30.5 && ($cx != 0.02 || $cy != 0)) bad = 1 }
    END { exit bad }' "$C" && ok || bad "the true current does not step at 30 s"
# from 20 s after the step, the estimate within 6 mm/s in the median
awk -F, -v t="$t" -v cx="$cx" -v cy="$cy" -v ex="$ex" -v ey="$ey" 'NR > 1 && $t >= 50 {
        print sqrt(($ex - $cx) ^ 2 + ($ey - $cy) ^ 2) }' "$C" | sort -g |
    awk '{ v[NR] = $1 } END { exit !(NR > 20 && v[int((NR + 1) / 2)] < 0.006) }' && ok ||
    bad "the estimate does not follow the step"

# ---- told the step ([estimator] told_changes), the detector off: the
# current opened at the step's cycle, once, and from the third cycle after
# it the estimate within 8 mm/s (median 5); untold, with the detector
# off, it is still 13 mm/s off
err_after_step() {
    awk -F, -v t="$t" -v cx="$cx" -v cy="$cy" -v ex="$ex" -v ey="$ey" '
        NR > 1 && $t >= 33 && $t < 41 { print sqrt(($ex - $cx) ^ 2 + ($ey - $cy) ^ 2) }' "$1" |
        sort -g | awk '{ v[NR] = $1 } END { print (NR > 4 ? v[int((NR + 1) / 2)] : 1) }'
}
expect 0 "$SWIM" run scenarios/current_step.ini -s estimator.change_detect=false \
    -s estimator.told_changes=true -d "$T/told"
expect 0 "$SWIM" run scenarios/current_step.ini -s estimator.change_detect=false -d "$T/untold"
grep -q '"current_changes":[[:space:]]*1,' "$T/told/summary.json" &&
    grep -q '"current_changes":[[:space:]]*0,' "$T/untold/summary.json" &&
    awk -v a="$(err_after_step "$T/told/cycles.csv")" -v b="$(err_after_step "$T/untold/cycles.csv")" \
        'BEGIN { exit !(a < 0.008 && b > 0.010) }' && ok ||
    bad "told_changes does not open the current at the step ($(err_after_step "$T/told/cycles.csv") m/s)"

# ---- the oracle: [estimator] truth = true knows the water ---------------
# from the first cycle's end on, the estimate is the true current (the
# step too) and the sensor's bias, with scales 1; the map is the plant's
# robot's (mismatch: its nominal time differs from [robot]'s)
expect 0 "$SWIM" run scenarios/current_step.ini -s estimator.truth=true \
    -s disturbance.heading_bias_deg=3 -d "$T/oracle"
C="$T/oracle/cycles.csv"
bi=$(col "$C" est_heading_bias_deg) ss=$(col "$C" est_speed_scale)
awk -F, -v cx="$cx" -v cy="$cy" -v ex="$ex" -v ey="$ey" -v bi="$bi" -v ss="$ss" 'NR > 2 {
        if ($ex != $cx || $ey != $cy || $bi + 0 != 3 || $ss != 1) bad = 1; rows++ }
    END { exit bad || rows < 50 }' "$C" && ok || bad "the oracle's estimate is not the truth"
expect 0 "$SWIM" run scenarios/mismatch.ini -s estimator.truth=true -d "$T/oracle-plant"
expect 0 "$SWIM" run scenarios/mismatch.ini -d "$T/oracle-robot"
[ "$(grep '"nominal_time_s"' "$T/oracle-plant/summary.json")" != \
  "$(grep '"nominal_time_s"' "$T/oracle-robot/summary.json")" ] && ok ||
    bad "the oracle's map is not the plant's robot's"

# ---- a tracker noisier than position_sigma says (15 mm, 5 mm): the
# estimator measures a displacement's noise (about sqrt(2) x 15 mm), takes
# it, and the run says so, with the position_sigma to set; taken, the
# square swims in 8.5 mm with no change of the water seen (kept,
# tune_noise = false: 21.7 mm and 2 changes; 12 with the detector that
# summed squared innovations)
"$SWIM" run scenarios/square.ini -s disturbance.position_noise=0.015 -d "$T/noisy" 2>"$T/noisy.err"
S="$T/noisy/summary.json"
grep -q "position_sigma says 5 mm (the estimator took the noise it measured)" "$T/noisy.err" &&
    awk -v s="$(sed -n 's/.*"displacement_sigma_m":[[:space:]]*\([0-9.e-]*\).*/\1/p' "$S")" \
        'BEGIN { exit !(s > 0.015 && s < 0.03) }' && ok ||
    bad "a noisy tracker: $(grep -h 'noisy\|completed' "$T/noisy.err" | head -2)"
"$SWIM" run scenarios/square.ini -s disturbance.position_noise=0.015 -s estimator.tune_noise=false \
    -d "$T/noisy-kept" 2>"$T/noisy-kept.err"
changes() { sed -n 's/.*"current_changes":[[:space:]]*\([0-9]*\).*/\1/p' "$1"; }
xt() { sed -n 's/.*"crosstrack_rms_m":[[:space:]]*\([0-9.e-]*\).*/\1/p' "$1"; }
grep -q "tune_noise = false: the estimator kept the scenario's" "$T/noisy-kept.err" &&
    [ "$(changes "$S")" -le 1 ] &&
    awk -v a="$(xt "$S")" -v b="$(xt "$T/noisy-kept/summary.json")" 'BEGIN { exit !(2 * a < b) }' &&
    ok || bad "the noise taken: $(changes "$S") changes, $(xt "$S") m; kept: $(xt "$T/noisy-kept/summary.json") m"
# the simulated tracker tells its noise as a drive measures it at rest,
# and the estimator takes it from the first cycle
awk -v n="$(sed -n 's/.*"tracker_noise_at_rest_m":[[:space:]]*\([0-9.e-]*\).*/\1/p' "$S")" \
    'BEGIN { exit !(n > 0.0105 && n < 0.0195) }' && ok ||
    bad "the tracker's noise at rest: $(grep -o '"tracker_noise_at_rest_m": [^,]*' "$S")"
# a heading sensor noisier than heading_sigma_deg says (6 deg, 1)
"$SWIM" run scenarios/square.ini -s disturbance.heading_noise_deg=6 -d "$T/hnoisy" 2>"$T/hnoisy.err"
grep -q "heading_sigma_deg says 1.0 deg (the estimator took the noise it measured): set heading_sigma_deg = [3-7]" \
    "$T/hnoisy.err" && ok || bad "a noisy heading: $(grep -h 'noisy' "$T/hnoisy.err" | head -1)"
"$SWIM" run scenarios/square.ini -d "$T/quiet" 2>"$T/quiet.err"
grep -q "sigma says\|sigma_deg says" "$T/quiet.err" && bad "a quiet tracker called noisy" || ok

# ---- a robot that changes: [plant] change steps its keys; the estimator
# follows, its scales after the change those of a run worn from the start
expect 0 "$SWIM" run scenarios/plant_wear.ini -d "$T/wear"
expect 0 "$SWIM" run scenarios/plant_wear.ini -s plant.lift_coeff=0.84 -s plant.drag_coeff=1.2 \
    -d "$T/worn"
W="$T/wear/cycles.csv"
ts=$(col "$W" est_turn_scale) sp=$(col "$W" est_speed_scale) t=$(col "$W" t_s)
worn=$(tail -1 "$T/worn/cycles.csv" | cut -d, -f"$ts","$sp")
awk -F, -v t="$t" -v ts="$ts" -v sp="$sp" -v worn="$worn" 'BEGIN { split(worn, w, ",") }
    NR > 1 && $t > 20 && $t < 30 && ($ts < 0.97 || $ts > 1.03 || $sp < 0.93) { early = 1 }
    NR > 1 { last_ts = $ts; last_sp = $sp }
    END { d1 = last_ts - w[1]; d2 = last_sp - w[2]
          exit early || d1 > 0.02 || d1 < -0.02 || d2 > 0.03 || d2 < -0.03 }' "$W" && ok ||
    bad "the scales do not follow the worn robot: $(tail -1 "$W" | cut -d, -f"$ts","$sp") against $worn"
grep -q '"stop_reason":[[:space:]]*"completed"' "$T/wear/summary.json" && ok || bad "the worn robot's course"

# ---- the tracker: noise, latency and lost poses as the keys say ---------
# noise only: |measured - true| is Rayleigh, median 1.177 sigma (5 mm)
expect 0 "$SWIM" run scenarios/square.ini -s disturbance.position_noise=0.005 -d "$T/noise"
C="$T/noise/cycles.csv"
x=$(col "$C" x_m) y=$(col "$C" y_m) mx=$(col "$C" x_meas_m) my=$(col "$C" y_meas_m)
awk -F, -v x="$x" -v y="$y" -v mx="$mx" -v my="$my" 'NR > 1 { print sqrt(($mx - $x) ^ 2 + ($my - $y) ^ 2) }' "$C" |
    sort -g | awk '{ v[NR] = $1 } END { m = v[int((NR + 1) / 2)]; exit !(NR > 50 && m > 0.0045 && m < 0.0075) }' &&
    ok || bad "position_noise = 5 mm: the measured poses are not 5 mm off"
# latency only: the pose 0.1 s old, a robot at about 6 cm/s: about 6 mm behind
expect 0 "$SWIM" run scenarios/square.ini -s disturbance.position_latency=0.1 -d "$T/late"
C="$T/late/cycles.csv"
awk -F, -v x="$x" -v y="$y" -v mx="$mx" -v my="$my" 'NR > 1 { print sqrt(($mx - $x) ^ 2 + ($my - $y) ^ 2) }' "$C" |
    sort -g | awk '{ v[NR] = $1 } END { m = v[int((NR + 1) / 2)]; exit !(m > 0.002 && m < 0.012) }' &&
    ok || bad "position_latency = 0.1 s: the poses are not a tenth of a second old"
# a lost pose is an empty cell, about one cycle in five
expect 0 "$SWIM" run scenarios/square.ini -s disturbance.position_drop=0.2 -d "$T/drop"
awk -F, -v mx="$mx" 'NR > 1 { n++; if ($mx == "") lost++ } END { exit !(lost > 0.1 * n && lost < 0.3 * n) }' \
    "$T/drop/cycles.csv" && ok || bad "position_drop = 0.2: the lost poses"
grep -q '"stop_reason":[[:space:]]*"completed"' "$T/drop/summary.json" && ok || bad "the square with lost poses"
# none of it: the poses are the truth
expect 0 "$SWIM" run scenarios/square.ini -d "$T/clean"
awk -F, -v x="$x" -v y="$y" -v mx="$mx" -v my="$my" 'NR > 1 && ($mx != $x || $my != $y) { bad = 1 } END { exit bad }' \
    "$T/clean/cycles.csv" && ok || bad "without a tracker's keys the poses are the truth"

# ---- integral LOS beside the MPC's estimator: held, so no double compensation
expect 0 "$SWIM" run scenarios/current25.ini -d "$T/int"
expect 0 "$SWIM" run scenarios/current25.ini -s waypoints.integral_gain=0 -d "$T/noint"
same "$T/int/cycles.csv" "$T/noint/cycles.csv" && ok || bad "the MPC's integral LOS is not held"
# ... but PID, which does not learn the current, keeps it
expect 0 "$SWIM" run scenarios/current25.ini -s controller.kind=pid -d "$T/pint"
expect 0 "$SWIM" run scenarios/current25.ini -s controller.kind=pid -s waypoints.integral_gain=0 -d "$T/pnoint"
same "$T/pint/cycles.csv" "$T/pnoint/cycles.csv" && bad "PID lost its integral" || ok

# ---- the gust and the gradient: seeded, reproducible; the plot draws the current
expect 0 "$SWIM" run scenarios/current_gust.ini -d "$T/g1"
expect 0 "$SWIM" run scenarios/current_gust.ini -d "$T/g2"
same "$T/g1/cycles.csv" "$T/g2/cycles.csv" && ok || bad "the gust is not reproducible"
expect 0 "$SWIM" run scenarios/current_gust.ini -s disturbance.seed=8 -d "$T/g3"
same "$T/g1/cycles.csv" "$T/g3/cycles.csv" && bad "another seed, the same gust" || ok
grep -q ' m/s: the current<' "$T/g1/plot.svg" && grep -q '>current (mm/s)<' "$T/g1/plot.svg" && ok ||
    bad "plot.svg does not draw the current"
grep -q 'm/s: the current' "$T/clean/plot.svg" && bad "a course in still water draws a current" || ok

# ---- bad [disturbance] values: exit 2, one line naming file:line and key
mkdir -p "$T/bad"
refuse_in() { # SECTION TEXT LINES...: a scenario of the lines in SECTION after a waypoint
    section=$1 text=$2; shift 2
    { printf '[waypoints]\nwp = 0 1\n[%s]\n' "$section"; printf '%s\n' "$@"; } >"$T/bad/w.ini"
    expect 2 "$SWIM" run "$T/bad/w.ini" -d "$T/bad/out"
    one_line_error "$text"
    [ ! -e "$T/bad/out" ] && ok || bad "a refused scenario wrote outputs"
}
refuse() { refuse_in disturbance "$@"; }
refuse "w.ini:4: [disturbance] current_change: '5 0.1' is not 'T VX VY'" "current_change = 5 0.1"
refuse "w.ini:5: [disturbance] current_change: T = 5 s is not after the change before (at 10 s)" \
    "current_change = 10 0.01 0" "current_change = 5 0 0"
refuse "w.ini:4: [disturbance] current_change: '-1 0 0' is not 'T VX VY'" "current_change = -1 0 0"
refuse "w.ini:4: [disturbance] current_gradient: '0 0.1 0' is not 'DUX_DX DUX_DY DUY_DX DUY_DY'" \
    "current_gradient = 0 0.1 0"
refuse "w.ini:4: [disturbance] current_gradient: '0 nan 0 0' is not" "current_gradient = 0 nan 0 0"
refuse "w.ini:4: [disturbance] current_turbulence: '0.01 0' is not 'SIGMA TAU'" "current_turbulence = 0.01 0"
refuse "w.ini:5: [disturbance] current_gradient: duplicate key" "current_gradient = 0 0 0 0" \
    "current_gradient = 0 0 0 0"
refuse "w.ini:4: [disturbance] position_drop: 1.5 is out of range" "position_drop = 1.5"
refuse "w.ini:4: [disturbance] position_noise: -0.01 is out of range" "position_noise = -0.01"
refuse_plant() { refuse_in plant "$@"; }
refuse_plant "w.ini:4: [plant] change: 'lift' is not a robot key (mass," "change = 10 lift 1"
refuse_plant "w.ini:4: [plant] change: '10 0.8' is not 'T KEY VALUE'" "change = 10 0.8"
refuse_plant "w.ini:5: [plant] change: T = 5 s is before the change before (at 10 s)" \
    "change = 10 lift_coeff 1" "change = 5 lift_coeff 1"
refuse_plant "w.ini:4: [plant] change: flap_open_time cannot change" "change = 10 flap_open_time 0.1"
refuse_plant "w.ini:4: [plant] change: the robot it makes from 10 s on: flap_open_deg:" \
    "change = 10 flap_open_deg 70"
refuse_plant "w.ini:4: [plant] change: a robot that changes needs [sim] form = dimensional" \
    "change = 10 lift_coeff 1" "[sim]" "form = nondimensional"

echo "water tests ($SWIM): $passed passed, $failed failed"
[ "$failed" -eq 0 ]
