#!/bin/sh
# A fleet on the virtual tank, both sides for real: swim tank plays one
# board a robot (each its Uno program in simavr, on its [fleet] port) and
# one tracker address that all their poses go to, each line its robot's id
# first; swim drive swims them together. What a lab meets: four robots in
# a current complete (within 1.5 x the simulated formation error), a
# board that dies stops them all (the other robot stopped and its board
# told STOP), a tracker whose ids do not match is refused before anything
# moves, SIGINT stops them all. Every run is bounded by timeout; no
# wall-clock deadline is asserted.
# Usage: tests/drive/fleet.sh path/to/swim OUTDIR
set -u
SWIM=$1
D=$2
rm -rf "$D"
mkdir -p "$D"
D=$(cd "$D" && pwd) # the scenario's ports are read relative to its folder
passed=0 failed=0
ok() { passed=$((passed + 1)); }
bad() { failed=$((failed + 1)); echo "FAIL: $*" >&2; }
. scripts/json-field.sh
export SWIM_CACHE_DIR="$D/cache"
SPEED=5
sh scripts/build-firmware.sh "$SWIM" scenarios/square.ini "$D/uno" >"$D/uno.log" 2>&1 && ok ||
    { bad "the Uno program did not build"; cat "$D/uno.log" >&2; }
ELF=$(cd "$D/uno" && pwd)/swim_uno.elf

# a UDP port for each pair: the test's pid spread over 40000..59999
n_port=0
next_port() { n_port=$((n_port + 1)); PORT=$((40000 + ($$ * 13 + n_port * 97) % 20000)); }

# course NAME: two robots 0.4 m apart, a pair formation 0.4 m up in a
# 1.5 cm/s current across (the tank's water: robot 1 drifts in it while
# robot 2 connects), each robot's port in OUTDIR/NAME, the tracker on a
# port of its own
course() {
    mkdir -p "$D/$1"
    next_port
    cat >"$D/$1/pair.ini" <<EOF
[robot]
preset = paper
[fleet]
robot = -0.2 0 0
robot = 0.2 0 0
port = 1 $D/$1/r1
port = 2 $D/$1/r2
[formation pair]
slot = -0.2 0
slot = 0.2 0
[waypoints]
wp = 0 0.4 pair
[disturbance]
current_x = 0.015
[controller]
firmware = $ELF
[tracker]
source = udp://127.0.0.1:$PORT
[drive]
time_scale = $SPEED
[tank]
x_min = -1.5
x_max = 1.5
y_min = -1.5
y_max = 1.5
[run]
max_time = 80
EOF
}

# tank NAME [ARGS]: the fleet's tank in the background, both ports made
tank() {
    name=$1
    shift
    timeout 200 "$SWIM" tank "$D/$name/pair.ini" --tracker udp://127.0.0.1:$PORT --speed $SPEED \
        --once -d "$D/$name/tank" "$@" >"$D/$name/tank.out" 2>"$D/$name/tank.err" &
    tank_pid=$!
    for i in $(seq 100); do [ -L "$D/$name/r1" ] && [ -L "$D/$name/r2" ] && break; sleep 0.05; done
}

# ---- four robots in the current complete, as they do in simulation: the
# first connected waits for three more, drifting; its start is measured
# again when it swims, so the tank keeps within 1.5 x the simulation's
# formation error, every robot completed, every board told STOP
course four
sed -i 's/^robot = -0.2 0 0$/robot = -0.2 0 0\nrobot = -0.2 -0.4 0\nrobot = 0.2 -0.4 0/;
        s/^port = 2 \(.*\)r2$/port = 2 \1r2\nport = 3 \1r3\nport = 4 \1r4/;
        s/^slot = 0.2 0$/slot = 0.2 0\nslot = -0.2 -0.4\nslot = 0.2 -0.4/' "$D/four/pair.ini"
timeout 200 "$SWIM" tank "$D/four/pair.ini" --tracker udp://127.0.0.1:$PORT --speed $SPEED \
    --once -d "$D/four/tank" >"$D/four/tank.out" 2>"$D/four/tank.err" &
tank_pid=$!
for i in $(seq 100); do [ -L "$D/four/r4" ] && break; sleep 0.05; done
timeout 150 "$SWIM" drive "$D/four/pair.ini" -d "$D/four/drive" >"$D/four/drive.out" 2>"$D/four/drive.err"
code=$?
wait $tank_pid
"$SWIM" fleet "$D/four/pair.ini" -d "$D/four/sim" >/dev/null 2>&1
awk -v c="$code" -v live="$(json_field formation_error_rms_m "$D/four/drive/summary.json")" \
    -v sim="$(json_field formation_error_rms_m "$D/four/sim/summary.json")" \
    'BEGIN { exit !(c == 0 && live > 0 && sim > 0 && live <= 1.5 * sim) }' && ok ||
    bad "four on the tank: exit $code, formation error $(json_field formation_error_rms_m "$D/four/drive/summary.json") against the simulation's $(json_field formation_error_rms_m "$D/four/sim/summary.json")"
for k in 1 2 3 4; do
    [ "$(json_field stop_reason "$D/four/drive/robot$k/summary.json")" = completed ] &&
        [ "$(json_field ended "$D/four/tank/robot$k/summary.json")" = stop_received ] && ok ||
        bad "robot $k: drive $(json_field stop_reason "$D/four/drive/robot$k/summary.json"), tank $(json_field ended "$D/four/tank/robot$k/summary.json")"
done
grep -q "completed, 4 robots in " "$D/four/drive.out" && ok || bad "the drive's line: $(cat "$D/four/drive.out")"
# the field has no truth on a real tank
awk -F, 'NR > 1 && $5 != "nan" { bad = 1 } END { exit bad }' "$D/four/drive/current_field.csv" && ok ||
    bad "a drive's current_field.csv claims a true current"
# robot 1's current after its first cycle: within 12 mm/s of the water's
# 15 (about 9 off: its last second at rest averaged while it drifts; from
# its start at connection, about 19)
awk -F, 'NR == 2 { e = $15 - 0.015; exit !(e < 0.012 && e > -0.012) }' "$D/four/drive/robot1/cycles.csv" &&
    ok || bad "robot 1's first current estimate: $(awk -F, 'NR == 2 { print $15 }' "$D/four/drive/robot1/cycles.csv") m/s"

# ---- swim fleet with the boards in the loop (kind = firmware): each robot's
# program in a simavr of its own, completing the pair; the warning that
# the boards keep the formation loosely
course pair
"$SWIM" fleet "$D/pair/pair.ini" -s controller.kind=firmware -d "$D/pair/boards" \
    >"$D/pair/boards.out" 2>"$D/pair/boards.err"
code=$?
[ "$code" -eq 0 ] && [ "$(json_field completed "$D/pair/boards/summary.json")" = true ] &&
    [ "$(json_field plant "$D/pair/boards/robot1/summary.json")" = board ] &&
    [ "$(json_field plant "$D/pair/boards/robot2/summary.json")" = board ] &&
    grep -q "kind = firmware: each robot's board steers the heading" "$D/pair/boards.err" && ok ||
    bad "a fleet of boards: exit $code: $(tail -1 "$D/pair/boards.err")"

# ---- robot 2's board dies: both stop (exit 1, as a link lost is for one robot) ----
course dies
tank dies
timeout 150 "$SWIM" drive "$D/dies/pair.ini" -d "$D/dies/drive" >"$D/dies/drive.out" 2>"$D/dies/drive.err" &
drive_pid=$!
sleep 3
# the second of the tank's robots (timeout, swim tank, a process a robot):
# its board's process killed outright
victim=$(pgrep -P "$(pgrep -P $tank_pid | head -1)" | sed -n 2p)
[ -n "$victim" ] && kill -KILL "$victim"
wait $drive_pid
code=$?
kill -TERM $tank_pid 2>/dev/null
wait $tank_pid
S=$D/dies/drive/summary.json
r1=$(json_field stop_reason "$D/dies/drive/robot1/summary.json")
r2=$(json_field stop_reason "$D/dies/drive/robot2/summary.json")
[ "$code" -eq 1 ] && [ "$(json_field completed "$S")" = false ] && [ "$r1" = interrupted ] &&
    [ "$r2" = link_lost ] && ok || bad "a board that dies: exit $code, robot 1 $r1, robot 2 $r2"
[ "$(json_field ended "$D/dies/tank/robot1/summary.json")" = stop_received ] && ok ||
    bad "robot 1's board was not told STOP: $(json_field ended "$D/dies/tank/robot1/summary.json")"

# ---- a tracker whose ids are not the robots': refused, nothing moved -------------------
course ids
tank ids
timeout 60 "$SWIM" drive "$D/ids/pair.ini" -s "tracker.ids=1 7" -d "$D/ids/drive" \
    >"$D/ids/drive.out" 2>"$D/ids/drive.err"
code=$?
kill -TERM $tank_pid 2>/dev/null
wait $tank_pid
[ "$code" -ne 0 ] && [ "$(grep -vc "warning" "$D/ids/drive.err")" -eq 1 ] &&
    grep -v warning "$D/ids/drive.err" | grep -q "robot 2: no pose from the tracker" &&
    [ ! -e "$D/ids/drive/summary.json" ] && ok || bad "ids 1 7: exit $code: $(cat "$D/ids/drive.err")"
for k in 1 2; do
    [ "$(json_field cycles "$D/ids/tank/robot$k/summary.json")" = 0 ] && ok ||
        bad "ids 1 7: robot $k swam $(json_field cycles "$D/ids/tank/robot$k/summary.json") cycles"
done
timeout 60 "$SWIM" drive "$D/ids/pair.ini" -s "tracker.ids=1 2 3" -d "$D/ids/three" \
    >"$D/ids/three.out" 2>"$D/ids/three.err"
[ $? -eq 2 ] && grep -q "\[tracker\] ids: 3 ids for 2 robots" "$D/ids/three.err" && ok ||
    bad "three ids for two robots: $(cat "$D/ids/three.err")"

# ---- SIGINT: both stop, their boards told so -------------------------------------------
course sigint
tank sigint
"$SWIM" drive "$D/sigint/pair.ini" -d "$D/sigint/drive" >"$D/sigint/drive.out" 2>"$D/sigint/drive.err" &
drive_pid=$!
sleep 3
kill -INT $drive_pid
wait $drive_pid
code=$?
wait $tank_pid
[ "$code" -eq 130 ] && ok || bad "SIGINT: exit $code: $(tail -1 "$D/sigint/drive.err")"
for k in 1 2; do
    [ "$(json_field stop_reason "$D/sigint/drive/robot$k/summary.json")" = interrupted ] &&
        [ "$(json_field ended "$D/sigint/tank/robot$k/summary.json")" = stop_received ] && ok ||
        bad "SIGINT: robot $k $(json_field stop_reason "$D/sigint/drive/robot$k/summary.json"), its board $(json_field ended "$D/sigint/tank/robot$k/summary.json")"
done

echo "fleet drive tests ($SWIM): $passed passed, $failed failed"
[ "$failed" -eq 0 ]
