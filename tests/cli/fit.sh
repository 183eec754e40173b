#!/bin/sh
# swim fit: the worked example (its data regenerated), recovery of the
# robot that made it, positions only, the rank warning, bad input (exit 2,
# one line naming file:line, no output changed), and the road from the fit
# to a course swum by the fitted robot and its firmware.
# Usage: tests/cli/fit.sh path/to/swim path/to/tracker [road]
set -u
SWIM=$1
TRACKER=$2
ROAD=${3:-}
. tests/cli/lib.sh
# param KEY FIELD FILE: a parameter's value or stderr in fit.json
param() {
    awk -v key="\"$1\":" -v field="\"$2\":" '
        $1 == key { inside = 1; next }
        inside && $1 == field { v = $2; sub(/,$/, "", v); print v; exit }
        inside && /}/ { inside = 0 }' "$3"
}
# within KEY TRUTH REL SIGMAS FILE: |value - truth| < REL truth and < SIGMAS stderr
within() {
    v=$(param "$1" value "$5") s=$(param "$1" stderr "$5")
    if awk -v v="$v" -v s="$s" -v t="$2" -v r="$3" -v k="$4" 'BEGIN {
            d = v - t; if (d < 0) d = -d
            exit !(v != "" && d < r * t && (k == 0 || (s > 0 && d < k * s))) }'
    then ok; else bad "$1 = $v +- $s, truth $2 (within $3 and $4 sigma)"; fi
}

expect 0 "$SWIM" fit --help
grep -q "usage: swim fit FIT.ini" "$T/out" && ok || bad "fit --help"
expect 0 "$SWIM" help fit

# The worked example's tracks are what the generator makes.
mkdir -p "$T/regen"
if sh scripts/make-fit-example.sh "$SWIM" "$TRACKER" "$T/regen" 2>"$T/err"; then
    for e in straight turn sequence; do
        cmp -s "$T/regen/$e.csv" "scenarios/fit/$e.csv" && ok ||
            bad "scenarios/fit/$e.csv differs from what scripts/make-fit-example.sh makes"
    done
else
    bad "make-fit-example.sh failed"; cat "$T/err" >&2
fi

# The fit finds the robot that made them (scripts/make-fit-example.sh: TRUTH).
expect 0 "$SWIM" fit scenarios/fit/fit.ini -d "$T/fit"
J="$T/fit/fit.json"
within lift_coeff 1.45 0.03 3 "$J"
within drag_coeff 0.85 0.03 3 "$J"
within inertia_total 0.0046 0.03 3 "$J"
within inertia_ratio 0.70 0.03 3 "$J"
grep -q '"converged":[[:space:]]*true' "$J" && ok || bad "fit.json: converged"
grep -q '"warnings":[[:space:]]*\[\]' "$J" && ok || bad "fit.json: no warnings"
for k in correlation residual_rms evaluations time_s experiments; do
    grep -q "\"$k\":" "$J" && ok || bad "fit.json lacks $k"
done
grep -q '^fit: start 4/4, stage 3/3' "$T/err" && ok || bad "a progress line per start and stage"
# each experiment: the model's path and theta, and three residual lines;
# the measured path and theta as dots
tail -1 "$T/fit/fit.svg" | grep -q '</svg>' && [ "$(grep -c '<polyline' "$T/fit/fit.svg")" -ge 15 ] &&
    [ "$(grep -c 'fill="#555555"/>' "$T/fit/fit.svg")" -ge 300 ] &&
    ok || bad "fit.svg: 3 experiments of 5 lines and 100 dots or more"
ls "$T/fit" | grep -q tmp && bad "temporaries left" || ok
# robot.ini: every key, usable as it is
[ "$(grep -c '^[a-z_]* = ' "$T/fit/robot.ini")" -eq 14 ] && ok || bad "robot.ini has every robot key"
lift=$(sed -n 's/^lift_coeff = //p' "$T/fit/robot.ini")
awk -v a="$lift" -v b="$(param lift_coeff value "$J")" 'BEGIN { d = a - b; exit !(d < 1e-8 && d > -1e-8) }' &&
    ok || bad "robot.ini and fit.json agree on lift_coeff"
{ cat "$T/fit/robot.ini"; printf '[gait]\ncycles = 2\n'; } >"$T/with_robot.ini"
expect 0 "$SWIM" simulate "$T/with_robot.ini" -o "$T/with_robot.csv"
over=$(sed -n 's/^; *//p' "$T/fit/robot.ini" | grep -e '-s robot.lift_coeff=')
# shellcheck disable=SC2086
expect 0 "$SWIM" simulate scenarios/fit/straight.ini $over -s gait.cycles=2 -o "$T/over.csv"
# the overrides hold the fitted keys only; the others are the preset's in both
cmp -s "$T/over.csv" "$T/with_robot.csv" && ok || bad "robot.ini's overrides and its section differ"


# Positions only: lift and drag within 10 %.
mkdir -p "$T/pos"
cp scenarios/fit/*.ini "$T/pos/"
TRACK_OPTS=--no-theta sh scripts/make-fit-example.sh "$SWIM" "$TRACKER" "$T/pos"
head -3 "$T/pos/turn.csv" | grep -qx 't,x,y' && ok || bad "positions-only tracks"
expect 0 "$SWIM" fit "$T/pos/fit.ini" -d "$T/pos/out"
within lift_coeff 1.45 0.10 0 "$T/pos/out/fit.json"
within drag_coeff 0.85 0.10 0 "$T/pos/out/fit.json"
grep -q '"heading_deg":[[:space:]]*null' "$T/pos/out/fit.json" && ok || bad "no heading residual without theta"

# flap_arm and inertia_total: only their ratio is seen.
expect 0 "$SWIM" fit scenarios/fit/fit.ini -s 'fit.free=flap_arm inertia_total' -d "$T/rank"
grep -q 'warning: nearly rank-deficient: the data see .*flap_arm.*inertia_total\|warning: nearly rank-deficient: the data see .*inertia_total.*flap_arm' "$T/err" &&
    ok || { bad "rank warning"; cat "$T/err" >&2; }
grep -q 'rank-deficient' "$T/rank/fit.json" && ok || bad "rank warning in fit.json"

# ---- a fit you can trust: each check on data made to need it ----------
# tracks NAME SEED TRACKER-OPTS...: the example's three experiments, swum by
# its robot (make-fit-example.sh's TRUTH) and tracked as the options say,
# with a FIT.ini $T/NAME/fit.ini using them
TRUTH="-s robot.lift_coeff=1.45 -s robot.drag_coeff=0.85 -s robot.inertia_total=0.0046 -s robot.inertia_ratio=0.70"
tracks() {
    name=$1 seed=$2
    shift 2
    mkdir -p "$T/$name"
    cp scenarios/fit/*.ini "$T/$name/"
    for e in straight turn sequence; do
        [ -s "$T/$e.sim" ] ||
            # shellcheck disable=SC2086
            "$SWIM" simulate scenarios/fit/$e.ini $TRUTH -s sim.sample_dt=0.033333333333333333 \
                -o "$T/$e.sim" 2>/dev/null
        seed=$((seed + 1))
        "$TRACKER" --seed $seed "$@" <"$T/$e.sim" >"$T/$name/$e.csv"
    done
}
# warned FILE TEXT: fit.json's warnings hold TEXT
warned() { grep -A30 '"warnings"' "$1" | grep -qF -- "$2"; }
no_warnings() { grep -q '"warnings":[[:space:]]*\[\]' "$1"; }
if [ -n "$ROAD" ]; then
    # a tracker whose clock runs 0.05 s behind: without time_offset the fit
    # says it misfits, in time-correlated residuals ...
    tracks clock 20 --clock-behind 0.05
    expect 0 "$SWIM" fit "$T/clock/fit.ini" -d "$T/clock/plain"
    J="$T/clock/plain/fit.json"
    warned "$J" "the model does not explain the data" && warned "$J" "heading, " &&
        warned "$J" "the residuals are correlated in time" && ok ||
        bad "a clock 0.05 s behind, fitted without time_offset: no misfit warning"
    grep -q "^warning: the model does not explain the data" "$T/err" && ok || bad "the misfit warning on stderr"
    # ... and with it the clock is found (within 10 ms) and the robot too
    expect 0 "$SWIM" fit "$T/clock/fit.ini" \
        -s 'fit.free=lift_coeff drag_coeff inertia_total inertia_ratio time_offset' -d "$T/clock/free"
    J="$T/clock/free/fit.json"
    within lift_coeff 1.45 0.03 3.5 "$J"
    within drag_coeff 0.85 0.03 3.5 "$J"
    within inertia_total 0.0046 0.03 3.5 "$J"
    within time_offset 0.05 0.2 3.5 "$J"
    no_warnings "$J" && ok || bad "time_offset free: warnings $(grep -A3 '"warnings"' "$J")"
    grep -q "^; the tracker's clock: time_offset = 0.0[45]" "$T/clock/free/robot.ini" &&
        ! grep -q "robot.time_offset" "$T/clock/free/robot.ini" && ok ||
        bad "robot.ini: the clock as a comment, not a robot key"
    # one clock for each experiment, bounded together
    expect 0 "$SWIM" fit "$T/clock/fit.ini" -s 'fit.free=lift_coeff drag_coeff time_offset_each' \
        -s 'fit.bound=time_offset -0.2 0.2' -d "$T/clock/each"
    J="$T/clock/each/fit.json"
    for k in time_offset_1 time_offset_2 time_offset_3; do within $k 0.05 0.2 0 "$J"; done
    grep -A6 '"time_offset_2":' "$J" | grep -q '"bound":[[:space:]]*\[-0.2, 0.2\]' && ok ||
        bad "bound = time_offset bounds every experiment's offset"

    # a sigma stated 5 x too small: white residuals, a misfit that says so
    expect 0 "$SWIM" fit scenarios/fit/fit.ini -s fit.position_sigma=0.0004 \
        -s fit.heading_sigma_deg=0.2 -d "$T/sigma"
    J="$T/sigma/fit.json"
    warned "$J" "the model does not explain the data" && warned "$J" "its residuals are white" &&
        ! warned "$J" "correlated in time" && ok || bad "an understated sigma: $(grep -A3 '"warnings"' "$J")"
    awk -v p="$(sed -n 's/.*"p_value":[[:space:]]*\([0-9.e+-]*\).*/\1/p' "$J")" \
        -v q="$(sed -n 's/.*"p_value":[[:space:]]*\([0-9.e+-]*\).*/\1/p' "$T/fit/fit.json")" \
        'BEGIN { exit !(p < 1e-3 && q > 1e-3 && q <= 1) }' && ok || bad "p_value: understated sigma vs the example"

    # the truth (lift 1.45) outside its bound: held there, the others keep
    # their errors, no rank or unseen warning from it
    expect 0 "$SWIM" fit scenarios/fit/fit.ini -s 'fit.bound=lift_coeff 0.5 1.3' -d "$T/bound"
    J="$T/bound/fit.json"
    warned "$J" "lift_coeff ended at its bound (0.5, 1.3)" && ! warned "$J" "rank-deficient" &&
        ! warned "$J" "do not see" && ok || bad "truth outside the bound: $(grep -A4 '"warnings"' "$J")"
    [ "$(param lift_coeff stderr "$J")" = null ] && [ "$(param lift_coeff status "$J")" = '"at_bound"' ] &&
        ok || bad "the pinned key: stderr $(param lift_coeff stderr "$J"), $(param lift_coeff status "$J")"
    for k in drag_coeff inertia_total inertia_ratio; do
        awk -v s="$(param $k stderr "$J")" 'BEGIN { exit !(s > 0) }' && ok || bad "$k lost its stderr"
    done
    grep -A5 '"drag_coeff":' "$J" | grep -q '"inertia_total":[[:space:]]*-*[0-9]' && ok ||
        bad "the others' correlations"

    # fit.svg says it all: the table, the chi-square, every warning, bands
    V="$T/bound/fit.svg"
    grep -q '>estimate<' "$V" && grep -q '>held: at its bound<' "$V" && grep -q 'reduced 1.1' "$V" &&
        grep -q '>warning: lift_coeff ended at its bound' "$V" && grep -q 'fill-opacity' "$V" &&
        grep -q '+-1 sigma (2 mm)' "$V" && grep -q '>position residual<' "$V" && ok || bad "fit.svg's numbers"
fi

# one short symmetric track seen in positions only, a 10 mm tracker: weak keys named
mkdir -p "$T/weak"
printf '[gait]\nomega1 = 5.0\nomega2 = 5.0\ncycles = 3\n' >"$T/weak/short.ini"
# shellcheck disable=SC2086
"$SWIM" simulate "$T/weak/short.ini" $TRUTH -s sim.sample_dt=0.033333333333333333 -o "$T/weak/short.sim" 2>/dev/null
"$TRACKER" --seed 3 --no-theta --position-sigma 0.01 <"$T/weak/short.sim" >"$T/weak/short.csv"
printf '[robot]\npreset = paper\ninertia_ratio = 0.7\n[fit]\nexperiment = short.ini short.csv\nposition_sigma = 0.01\n' \
    >"$T/weak/fit.ini"
expect 0 "$SWIM" fit "$T/weak/fit.ini" -d "$T/weak/out"
grep -q "^fit: 1 experiment, [0-9]* values, " "$T/err" && ok || bad "one experiment: $(head -1 "$T/err")"
warned "$T/weak/out/fit.json" "the data determine inertia_total only weakly" && ok ||
    bad "weak data: $(grep -A3 '"warnings"' "$T/weak/out/fit.json")"
# ... and the example, well seen, warns of none
no_warnings "$T/fit/fit.json" && ok || bad "the example warns"

# --suggest: the menu ranked, mirror gaits alike, the table and suggest.csv
if [ -n "$ROAD" ]; then
    expect 0 "$SWIM" fit scenarios/fit/fit.ini --suggest -d "$T/suggest"
    C="$T/suggest/suggest.csv"
    [ "$(wc -l <"$C")" -eq 28 ] && head -1 "$C" | grep -q '^rank,omega1,omega2,cycles,duration_s,det_ratio' &&
        grep -q "^   1 " "$T/out" && grep -q '^omega1 = ' "$T/out" && ok || bad "suggest.csv and the table"
    awk -F, 'NR > 1 { if ($6 <= 0 || $6 >= 1 || $6 < prev) bad = 1; prev = $6 } END { exit bad }' "$C" &&
        ok || bad "det ratios in (0, 1), smallest first"
    # a gait and its mirror (omega1 and omega2 swapped) see the robot alike
    awk -F, 'NR > 1 && $2 != $3 { r[$2 "," $3 "," $4] = $6 }
        END { for (k in r) { split(k, a, ","); m = r[a[2] "," a[1] "," a[3]]
              q = r[k] / m; if (q > 1.5 || q < 1 / 1.5) exit 1 } }' "$C" && ok ||
        bad "mirror gaits rank far apart"
    # longer is better: each gait's 24 cycles shrink more than its 6
    awk -F, 'NR > 1 { r[$2 "," $3 "," $4] = $6 }
        END { for (k in r) { split(k, a, ","); if (a[3] == 24 && r[k] >= r[a[1] "," a[2] ",6"]) exit 1 } }' "$C" &&
        ok || bad "a longer experiment should shrink the errors more"
fi

# ---- a fit that did not happen: exit 1, one line, nothing written -------
mkdir -p "$T/none/out"
echo keep >"$T/none/out/robot.ini"
for sig in position_sigma=1e-300 position_sigma=1e-7 heading_sigma_deg=1e-9; do
    expect 1 "$SWIM" fit scenarios/fit/fit.ini -s "fit.$sig" -d "$T/none/out"
    one_line_error "below what a tracker resolves"
    [ "$(cat "$T/none/out/robot.ini")" = keep ] && [ "$(ls "$T/none/out")" = robot.ini ] && ok ||
        bad "a fit that did not happen wrote ($sig)"
done
expect 1 "$SWIM" fit scenarios/fit/fit.ini -s fit.position_sigma=1e-300 -d "$T/none/new"
[ ! -e "$T/none/new" ] && ok || bad "a fit that did not happen made its folder"

# ---- bad input: exit 2, one line, nothing written or changed -----------
B="$T/bad"
mkdir -p "$B"
cp scenarios/fit/*.ini scenarios/fit/*.csv "$B/"
mkdir -p "$B/out"
echo keep >"$B/out/robot.ini"
fails() { # TEXT ARGS...: exit 2, one line with TEXT, the old robot.ini kept, no other output
    text=$1; shift
    expect 2 "$SWIM" fit "$@" -d "$B/out"
    one_line_error "$text"
    [ "$(cat "$B/out/robot.ini")" = keep ] && [ "$(ls "$B/out")" = robot.ini ] && ok ||
        bad "a failed fit changed its outputs: $text"
}
data() { # NAME CONTENT: a data file and a fit file using it for the straight
    printf "$2" >"$B/$1.csv"
    sed "s|^experiment = straight.ini straight.csv|experiment = straight.ini $1.csv|" \
        "$B/fit.ini" >"$B/$1.ini"
}
data back 't,x,y\n0,0,0\n0.5,0,0.01\n0.4,0,0.02\n'
fails "back.csv:4: t = 0.4 s does not increase" "$B/back.ini"
data nan 't,x,y,theta\n0,0,0,0\n0.5,nan,0.01,0\n'
fails "nan.csv:3: x: 'nan' is not a finite decimal number" "$B/nan.ini"
data nox 't,y,theta\n0,0,0\n'
fails "nox.csv:1: no column 'x'" "$B/nox.ini"
data long '# 12 cycles at 5 rad/s last 15.08 s\nt,x,y\n0,0,0\n15.0,0,0.5\n16.0,0,0.6\n'
fails "long.csv:5: t = 16 s is after the end of the gait" "$B/long.ini"
data unk 't,x,y,heading\n0,0,0,0\n'
fails "unk.csv:1: unknown column 'heading'" "$B/unk.ini"
data short 't,x,y,theta\n0,0,0,0\n0.1,0,0\n'
fails "short.csv:3: fewer cells where the header has 4" "$B/short.ini"
data not 't,x,y\n0,0,0\n,1,1\n'
fails "not.csv:3: t is missing" "$B/not.ini"
fails "-s fit.free: [fit] free: 'lift' is not a numeric robot key" "$B/fit.ini" -s 'fit.free=lift drag_coeff'
fails "[fit] free: 'preset' is not a numeric robot key" "$B/fit.ini" -s 'fit.free=preset'
fails "[fit] bound: (-1, 2) reaches outside the range of lift_coeff" "$B/fit.ini" -s 'fit.bound=lift_coeff -1 2'
fails "[fit] bound: mass is not a free key" "$B/fit.ini" -s 'fit.bound=mass 0.5 2'
fails "the start value 1.2 of lift_coeff is not inside its bound (1.3, 2)" "$B/fit.ini" -s 'fit.bound=lift_coeff 1.3 2'
fails "[fit] experiment: $B/gone.ini: cannot open" "$B/fit.ini" -s "fit.experiment=$B/gone.ini $B/straight.csv"
fails "[fit] experiment: $B/gone.csv: cannot open" "$B/fit.ini" -s "fit.experiment=$B/straight.ini $B/gone.csv"
# positions in mm (and in cm) read as m: refused, naming the file
awk -F, '/^#/ || $1 == "t" { print; next } { printf "%s,%.3f,%.3f,%s\n", $1, 1000 * $2, 1000 * $3, $4 }' \
    "$B/straight.csv" >"$B/mm.csv"
sed 's|^experiment = straight.ini straight.csv|experiment = straight.ini mm.csv|' "$B/fit.ini" >"$B/mm.ini"
fails "mm.csv: the robot would swim 44" "$B/mm.ini"
grep -q "mm.ini:11: \[fit\] experiment: .*are the positions in mm or cm? DATA.csv holds metres" "$T/err" &&
    ok || bad "the mm message"
awk -F, '/^#/ || $1 == "t" { print; next } { printf "%s,%.4f,%.4f,%s\n", $1, 100 * $2, 100 * $3, $4 }' \
    "$B/straight.csv" >"$B/cm.csv"
sed 's|^experiment = straight.ini straight.csv|experiment = straight.ini cm.csv|' "$B/fit.ini" >"$B/cm.ini"
fails "cm.csv: the robot would swim 4.4" "$B/cm.ini"
fails "[fit] free: time_offset and time_offset_each: name one" "$B/fit.ini" -s 'fit.free=lift_coeff time_offset time_offset_each'
fails "[fit] bound: (-9, 1) reaches outside the range of time_offset, -5..5" "$B/fit.ini" -s 'fit.free=lift_coeff time_offset' -s 'fit.bound=time_offset -9 1'
fails "the start value 0 of time_offset is not inside its bound (0.1, 0.3): give [fit] time_offset" "$B/fit.ini" -s 'fit.free=lift_coeff time_offset' -s 'fit.bound=time_offset 0.1 0.3'
fails "[fit] experiment: 'a.ini' is not 'SCENARIO.ini DATA.csv'" "$B/fit.ini" -s "fit.experiment=a.ini"
fails "[fit] speed: unknown key" "$B/fit.ini" -s "fit.speed=2"
fails "[fit] position_sigma: -1 is out of range: need > 0" "$B/fit.ini" -s "fit.position_sigma=-1"
printf '[robot]\npreset = paper\n[fit]\nfree = mass\nfree = mass\nexperiment = straight.ini straight.csv\n' >"$B/dup.ini"
fails "dup.ini:5: [fit] free: duplicate key (first given at" "$B/dup.ini"
printf '[robot]\npreset = paper\n' >"$B/none.ini"
fails "none.ini: [fit]: no experiment" "$B/none.ini"
printf '[waypoints]\nwp = 0 1\n[fit]\nexperiment = straight.ini straight.csv\n' >"$B/sec.ini"
fails "sec.ini:2: [waypoints]: unknown section" "$B/sec.ini"
printf '[robot]\nmass = -1\n[fit]\nexperiment = straight.ini straight.csv\n' >"$B/neg.ini"
fails "neg.ini:2: [robot] mass: " "$B/neg.ini"
printf '[robot]\nlift_coeff = 2\n[gait]\ncycles = 2\n' >"$B/exp_robot.ini"
fails "exp_robot.ini:2: [robot]: the robot is the fit file's" "$B/fit.ini" -s "fit.experiment=$B/exp_robot.ini $B/straight.csv"
printf '[gait]\ncycles = 12\n[disturbance]\nheading_noise_deg = 2\n' >"$B/exp_noise.ini"
fails "exp_noise.ini:4: [disturbance] heading_noise_deg: only current_x and current_y" "$B/fit.ini" -s "fit.experiment=$B/exp_noise.ini $B/straight.csv"
printf '[initial]\nx = 0\n' >"$B/exp_nogait.ini"
fails "has no [gait]" "$B/fit.ini" -s "fit.experiment=$B/exp_nogait.ini $B/straight.csv"
fails "expected one FIT.ini file" "$B/fit.ini" "$B/fit.ini"

# ---- the road: fit, a course with the fitted robot, its map, the run, the firmware
if [ -n "$ROAD" ]; then
    R="$T/road"
    mkdir -p "$R"
    { cat "$T/fit/robot.ini"; grep -v '^\[robot\]\|^preset' scenarios/square.ini; } >"$R/course.ini"
    expect 0 "$SWIM" identify "$R/course.ini" -o "$R/map.csv"
    expect 0 "$SWIM" run "$R/course.ini" --map "$R/map.csv" -d "$R/run"
    grep -q '"stop_reason":[[:space:]]*"completed"' "$R/run/summary.json" && ok || bad "the fitted robot swims the square"
    if sh scripts/build-firmware.sh "$SWIM" "$R/course.ini" "$R/fw" "$R/map.csv" >"$R/fw.log" 2>&1; then
        ok
        expect 0 "$SWIM" run "$R/course.ini" --map "$R/map.csv" -s controller.kind=firmware \
            -s "controller.firmware=$R/fw/swim_uno.elf" -d "$R/board"
        grep -q '"stop_reason":[[:space:]]*"completed"' "$R/board/summary.json" && ok ||
            bad "the fitted robot's firmware swims the square"
    else
        bad "build-firmware.sh for the fitted robot"; cat "$R/fw.log" >&2
    fi
fi

echo "fit tests ($SWIM): $passed passed, $failed failed"
[ "$failed" -eq 0 ]
