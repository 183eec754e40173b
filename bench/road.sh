#!/bin/sh
# The road from a drive to a fitted robot on the virtual tank: the tank's
# plant is scenarios/mismatch.ini's (lift 1.44, drag 1.2, inertia_total
# 3.2e-3; inertia_ratio the paper's 0.7421), its tracker 2 mm and 1 deg
# noisy at 30 Hz, a seed a run; the drive swims the square with the paper
# robot's MPC; swim fit starts from the paper preset with the four keys,
# time_offset and start_pose free, on the drive's own experiment.ini
# (the board's pulses replayed). For each speed and decide: every run's
# four keys, their errors, how many runs have the truth within 2 standard
# errors, the misfit warnings; and the same fit with the truth held
# (reduced chi-square); the same with a tracked phi (30 and 100 Hz, exact
# and 0.2 deg noisy), and on swim run with kind = firmware. Figures, not
# tests: make test asserts none of them.
# Usage: bench/road.sh [SWIM] [RUNS]
set -u
SWIM=${1:-bin/swim}
RUNS=${2:-5}
D=build/bench/road
rm -rf "$D"
mkdir -p "$D"
export SWIM_CACHE_DIR=build/bench/drive-cache
sh scripts/build-firmware.sh "$SWIM" scenarios/mismatch.ini "$D/uno" >"$D/uno.log" 2>&1 ||
    { echo "the firmware did not build"; exit 1; }
ELF=$PWD/$D/uno/swim_uno.elf
TRUTH="1.44 1.2 0.0032 0.7421"
KEYS="lift_coeff drag_coeff inertia_total inertia_ratio"
n=0

# drive NAME SPEED DECIDE SEED [TANK ARGS]: one swim of the tank, its experiment in $D/NAME/drive
drive() {
    name=$1 speed=$2 decide=$3 seed=$4
    shift 4
    n=$((n + 1))
    port=$((31000 + ($$ + n * 41) % 20000))
    out="$D/$name"
    mkdir -p "$out"
    timeout 900 "$SWIM" tank scenarios/mismatch.ini -s controller.firmware="$ELF" \
        -s tracker.noise=0.002 -s tracker.noise_deg=1 -s disturbance.seed="$seed" "$@" \
        --link "$out/link" --tracker udp://127.0.0.1:$port --speed "$speed" -d "$out/tank" --once \
        >/dev/null 2>"$out/tank.err" &
    for i in $(seq 100); do [ -L "$out/link" ] && break; sleep 0.05; done
    timeout 900 "$SWIM" drive scenarios/mismatch.ini -q -s link.port="$out/link" \
        -s tracker.source=udp://127.0.0.1:$port -s drive.time_scale="$speed" -s drive.decide="$decide" \
        -s tank.x_min=-5 -s tank.x_max=5 -s tank.y_min=-5 -s tank.y_max=5 -d "$out/drive" \
        >/dev/null 2>"$out/drive.err"
    wait
}

# fit DIR FREE [ROBOT LINES]: the fit of DIR's experiment; its log in DIR/fit.log
fit() {
    printf '[robot]\npreset = paper\n%b[fit]\nfree = %s\nexperiment = experiment.ini track.csv\n' \
        "${3:-}" "$2" >"$1/fit.ini"
    "$SWIM" fit "$1/fit.ini" -d "$1/fit" >"$1/fit.log" 2>&1
}

# the keys' values and stderrs from a fit.json, "v1 s1 v2 s2 ..."
values() {
    for k in $KEYS; do
        sed -n "/\"$k\"/,/}/p" "$1" | sed -n 's/^[[:space:]]*"\(value\|stderr\)":[[:space:]]*\([^,]*\),*$/\2/p' | tr '\n' ' '
    done
}

row() { # NAME DIR: one run's line
    dir=$2
    fit "$dir" "$KEYS time_offset start_pose"
    v=$(values "$dir/fit/fit.json")
    misfit=$(grep -c "does not explain" "$dir/fit.log")
    noisy=$(grep -c "tracked phi is .* noisy" "$dir/fit.log")
    fit "$dir/held" "time_offset start_pose" \
        "lift_coeff = 1.44\\ndrag_coeff = 1.2\\ninertia_total = 3.2e-3\\n" 2>/dev/null
    chi=$(sed -n 's/.*reduced chi-square \([0-9.e+-]*\)).*/\1/p' "$dir/held/fit.log")
    echo "$v" | awk -v name="$1" -v truth="$TRUTH" -v misfit="$misfit" -v noisy="$noisy" -v chi="$chi" '{
        split(truth, t, " "); line = sprintf("| %s |", name); inside = 0
        for (i = 1; i <= 4; i++) {
            val = $(2 * i - 1); se = $(2 * i); err = 100 * (val - t[i]) / t[i]
            line = line sprintf(" %.4g (%+.1f %%, %.1f se) |", val, err, (val - t[i]) / se)
            inside += (val - t[i]) ^ 2 <= 4 * se * se
        }
        printf "%s %d/4 | %s%s | %s |\n", line, inside, misfit ? "yes" : "no",
            noisy ? " (phi too noisy: warned)" : "", chi }'
}

echo "The road on the virtual tank: mismatch's plant, fitted from the paper preset"
echo "(lift_coeff drag_coeff inertia_total inertia_ratio time_offset start_pose free;"
echo "the truth 1.44, 1.2, 3.2e-3, 0.7421); each key: its value (error, in standard errors)"
echo
echo "| run | lift_coeff | drag_coeff | inertia_total | inertia_ratio | within 2 se | misfit | truth held: reduced chi-square |"
echo "|---|---|---|---|---|---|---|---|"
for speed in 5 1; do
    for decide in ahead at_start; do
        [ "$speed" = 1 ] && [ "$decide" = at_start ] && continue
        for r in $(seq "$RUNS"); do
            name="$speed-x-$decide-$r"
            drive "$name" "$speed" "$decide" "$r"
            dir="$D/$name/drive"
            mkdir -p "$dir/held"
            cp "$dir/experiment.ini" "$dir/track.csv" "$dir/servo.csv" "$dir/held/"
            row "$speed x, $decide, run $r" "$dir"
        done
    done
done
# a tracked phi (the tank's [tracker] phi = true): the fit swims the
# servo's path between its samples, corrected to them
for rate in 30 100; do
    for noise in 0 0.2; do
        for r in 1 2; do
            name="phi-$rate-$noise-$r"
            drive "$name" 5 ahead "$r" -s tracker.phi=true -s tracker.rate_hz="$rate" \
                -s tracker.noise_phi_deg="$noise"
            dir="$D/$name/drive"
            mkdir -p "$dir/held"
            cp "$dir/experiment.ini" "$dir/track.csv" "$dir/servo.csv" "$dir/held/"
            row "5 x, phi at $rate Hz, $noise deg noisy, run $r" "$dir"
        done
    done
done
# the board in the loop: the same experiment from swim run, the model's own poses
"$SWIM" run scenarios/mismatch.ini -s controller.kind=firmware -s controller.firmware="$ELF" \
    -d "$D/run" >/dev/null 2>&1
mkdir -p "$D/run/held"
cp "$D/run/experiment.ini" "$D/run/track.csv" "$D/run/servo.csv" "$D/run/held/"
row "swim run, kind = firmware" "$D/run"
# the servo's rate limit: a servo slower than [servo] says, freed
"$SWIM" run scenarios/mismatch.ini -s controller.kind=firmware -s controller.firmware="$ELF" \
    -s faults.servo_max_rate=4.8 -d "$D/slow" >/dev/null 2>&1
fit "$D/slow" "$KEYS time_offset max_rate"
rate=$(sed -n '/"max_rate"/,/}/p' "$D/slow/fit/fit.json" | sed -n 's/^[[:space:]]*"value":[[:space:]]*\([^,]*\),*$/\1/p')
echo
echo "A servo at 4.8 rad/s where [servo] says 5.8 (swim run, kind = firmware, [faults] servo_max_rate): max_rate fitted $rate rad/s"
