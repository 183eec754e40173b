#!/bin/sh
# swim drive against the virtual tank (swim tank), both processes for real:
# the pseudo-terminal between them, the tracker's UDP datagrams on
# 127.0.0.1, at 5 x real time. What a lab meets: the square in gait and
# reference mode (against swim run), a cycle ahead and its logs fitted;
# every way a drive ends (completed, each stop reason, SIGINT, SIGTERM,
# SIGHUP, SIGQUIT, a crash, max_time) with STOP sent and acknowledged;
# hostile boards (another robot's, another link version's, one that only
# answers HELLO), a link that drops out, that loses the first ACK, that is
# slow; trackers set up wrong (no fence, a start outside it, mm read as m,
# stamps that are not Unix time, bad lines, a port taken); the tank served
# session after session. Nothing here asserts a wall-clock deadline
# (bench/drive.sh measures those): every bound is the tank's or the
# drive's own clock, loose enough for a machine busy with other work.
# Every run is bounded by timeout.
# Usage: [SWIM_SAN=path/to/sanitized/swim] tests/drive/run.sh path/to/swim OUTDIR
set -u
SWIM=$1
D=$2
rm -rf "$D"
mkdir -p "$D"
passed=0 failed=0
ok() { passed=$((passed + 1)); }
bad() { failed=$((failed + 1)); echo "FAIL: $*" >&2; }
PNG_COUNT=${PNG_COUNT:-build/plain/tests/png_count}
. tests/plots/lib.sh
. scripts/json-field.sh
export SWIM_CACHE_DIR="$D/cache"
SQ=scenarios/square.ini
CO=tests/drive/course.ini
SPEED=5
FENCE="-s tank.x_min=-3 -s tank.x_max=3 -s tank.y_min=-3 -s tank.y_max=3"

# the programs a user flashes (for the paper's robot, and for another), the
# impostors (tests/firmware/impostor.c), the JSON checker
sh scripts/build-firmware.sh "$SWIM" $SQ "$D/uno" >"$D/uno.log" 2>&1 && ok ||
    { bad "the Uno program did not build"; cat "$D/uno.log" >&2; }
sh scripts/build-firmware.sh "$SWIM" scenarios/light_drag.ini "$D/other" >"$D/other.log" 2>&1 && ok ||
    bad "the other robot's program did not build"
ELF=$(cd "$D/uno" && pwd)/swim_uno.elf
OTHER=$(cd "$D/other" && pwd)/swim_uno.elf
for m in MUTE HELLOONLY OLDLINK SHORTHELLO; do
    avr-gcc -std=c99 -mmcu=atmega328p -Os -Wall -Wextra -Werror -D$m -Ifirmware -I"$D/uno" \
        tests/firmware/impostor.c firmware/swim_fw.c firmware/swim_fw_sine.c firmware/swim_link.c \
        -o "$D/impostor-$m.elf" || bad "impostor $m did not build"
done
# shellcheck disable=SC2046
cc -std=c11 -O2 tests/drive/json_check.c $(pkg-config --cflags --libs libcjson) -o "$D/json_check" ||
    bad "json_check did not build"
json_ok() { "$D/json_check" "$1" 2>>"$D/json.err"; }

# a UDP port for each pair: the test's pid spread over 20000..39999
n_port=0
next_port() { n_port=$((n_port + 1)); PORT=$((20000 + ($$ * 13 + n_port * 97) % 20000)); }

# The tank for a pair, in the background (--once unless TANK_SERVE):
# TANK_SC (the course), TANK_ELF (the program), TANK_TO (a port of its own
# for its poses, else the drive's).
start_tank() {
    out=$1
    shift
    mkdir -p "$out"
    next_port
    once=--once
    [ -n "${TANK_SERVE:-}" ] && once=""
    # shellcheck disable=SC2086
    timeout 300 "$SWIM" tank "${TANK_SC:-$CO}" -s controller.firmware="${TANK_ELF:-$ELF}" \
        --link "$out/link" --tracker udp://127.0.0.1:${TANK_TO:-$PORT} --speed $SPEED \
        -d "$out/tank" $once "$@" >"$out/tank.out" 2>"$out/tank.err" &
    tank_pid=$!
    for i in $(seq 100); do [ -L "$out/link" ] && break; sleep 0.05; done
}

# pair NAME [drive args] [-- tank args]: the tank, then the drive in the
# foreground (its exit code in $code), both bounded; SIGNAL and
# SIGNAL_AFTER send the drive a signal that many wall seconds in.
pair() {
    name=$1
    shift
    out="$D/$name"
    dargs="" targs="" side=drive
    for a in "$@"; do
        if [ "$a" = "--" ]; then side=tank; continue; fi
        if [ $side = drive ]; then dargs="$dargs $a"; else targs="$targs $a"; fi
    done
    # shellcheck disable=SC2086
    start_tank "$out" $targs
    # (a signalled drive runs without timeout, which would take the signal
    # itself; the tank's max_time bounds it)
    bound="timeout 300"
    [ -n "${SIGNAL:-}" ] && bound=""
    # shellcheck disable=SC2086
    $bound "${DRIVE:-$SWIM}" drive "${DRIVE_SC:-$CO}" -s link.port="$out/link" \
        -s tracker.source="${SOURCE:-udp://127.0.0.1:$PORT}" -s drive.time_scale=$SPEED \
        -s tracker.timeout="${TRACKER_TIMEOUT:-3}" -d "$out/drive" \
        $dargs >"$out/drive.out" 2>"$out/drive.err" &
    drive_pid=$!
    if [ -n "${SIGNAL:-}" ]; then
        sleep "${SIGNAL_AFTER:-1.5}"
        kill -"$SIGNAL" $drive_pid
    fi
    wait $drive_pid
    code=$?
    if [ -n "${TANK_SERVE:-}" ] || [ -n "${KILL_TANK:-}" ]; then
        kill -TERM $tank_pid 2>/dev/null
    fi
    wait $tank_pid
    tank_code=$?
}
s_of() { echo "$D/$1/drive/summary.json"; }
t_of() { echo "$D/$1/tank/summary.json"; }

# ---- the square, against what swim run does with it ---------------------
"$SWIM" run $SQ -d "$D/run-mpc" >"$D/run-mpc.log" 2>&1 && ok || bad "swim run (mpc) failed"
"$SWIM" run $SQ -s controller.kind=firmware -s controller.firmware="$ELF" -d "$D/run-fw" \
    >"$D/run-fw.log" 2>&1 && ok || bad "swim run (firmware) failed"
# the board's row as a user sees it: the phi its pulses commanded against
# the servo's over its hardest turn, its heading less the truth, and no
# legend for frames that were never rejected or lost
P=$D/run-fw/plot.svg
render "$P" && ok || bad "rsvg-convert: $(cat "$P.render.err")"
mark "$P.png" 70 830 530 1030 6a3d9a 300 "the board's phi commanded"
mark "$P.png" 70 830 530 1030 2a9d3a 150 "the servo's phi"
mark "$P.png" 640 830 1070 940 1f5fbf 100 "the board's heading less the truth"
grep -q '>3 cycles to the hardest turn (omega1 ' "$P" && grep -q '>board - true (deg)<' "$P" &&
    ! grep -q 'frame rejected\|frame lost' "$P" && ok || bad "the board's row: its labels and legends"
mpc_cross=$(json_field crosstrack_rms_m "$D/run-mpc/summary.json")
mpc_time=$(json_field time_s "$D/run-mpc/summary.json")
fw_cross=$(json_field crosstrack_rms_m "$D/run-fw/summary.json")

# gait mode: the host's MPC decides each gait (auto: as its cycle starts)
TANK_SC=$SQ DRIVE_SC=$SQ pair gait $FENCE
s=$(s_of gait) t=$(t_of gait)
[ "$code" -eq 0 ] && [ "$(json_field stop_reason "$s")" = completed ] && json_ok "$s" && ok ||
    bad "gait mode: drive exit $code, $(tail -1 "$D/gait/drive.err")"
[ "$tank_code" -eq 0 ] && [ "$(json_field ended "$t")" = stop_received ] &&
    [ "$(json_field stop_acknowledged "$s")" = 1 ] && [ "$(json_field decide "$s")" = at_start ] && ok ||
    bad "gait mode: the tank ended $(json_field ended "$t") ($tank_code), ack $(json_field stop_acknowledged "$s")"
# the host's deadline misses are the board's own count, whatever the machine's load
[ "$(json_field deadline_misses "$s")" = "$(json_field late_gaits "$s")" ] && ok ||
    bad "gait mode: $(json_field deadline_misses "$s") misses, the board counted $(json_field late_gaits "$s")"
# a clean run warns of no lost frames (the asks before the board's boot
# are not the board's to count)
! grep -q "the link lost" "$D/gait/drive.err" && ok ||
    bad "a clean run warns: $(grep 'the link lost' "$D/gait/drive.err")"
# the truth: every waypoint, swum as long as swim run swims it, the
# cross-track a few times swim run's at most (a cycle's waypoint switch
# early or late makes it bimodal, docs/driving.md)
gait_cross=$(json_field crosstrack_rms_m "$t")
awk -v c="$gait_cross" -v m="$mpc_cross" -v tt="$(json_field time_s "$t")" -v tm="$mpc_time" \
    -v w="$(json_field waypoints_reached "$t")" -v n="$(json_field cycles "$t")" -v nd="$(json_field cycles "$s")" \
    'BEGIN { exit !(w == 4 && c > 0 && c <= 3 * m && tt > 0.9 * tm && tt < 1.25 * tm && n == nd) }' &&
    ok || bad "gait mode truth: cross-track $gait_cross (swim run $mpc_cross), time $(json_field time_s "$t") ($mpc_time), $(json_field cycles "$t") cycles"
# a tracked heading is drawn as such, and cycles.csv's is unwrapped (the
# square's last leg at 270 deg, not jumping between -179 and 179)
grep -q '>cycle-mean heading (tracked)<' "$D/gait/drive/plot.svg" && ok ||
    bad "the drive's plot calls its tracked heading true"
# and its picture: the tracked path against the course, the waypoints
# reached, the current it estimated (there is no truth to draw)
P=$D/gait/drive/plot.svg
render "$P" && ok || bad "rsvg-convert: $(cat "$P.render.err")"
mark "$P.png" 70 50 530 660 1f5fbf 500 "the drive's path"
mark "$P.png" 70 50 530 660 b07cc6 15 "the drive's course legs"
mark "$P.png" 70 50 530 660 d6279a 60 "the drive's waypoints reached"
mark "$P.png" 70 810 1070 960 2c7fb8 150 "the drive's estimated current"
no_mark "$P.png" 70 810 1070 960 138a8a "a true current the drive does not know"
awk -F, 'NR > 2 { d = $5 - last; if (d > 90 || d < -90) jump = 1 } NR > 1 { last = $5; if ($5 > 200) far = 1 }
     END { exit jump || !far }' "$D/gait/drive/cycles.csv" && ok ||
    bad "the drive's heading_true_deg is not unwrapped"
# the logs are a swim fit experiment: the gaits the board reported, the poses to the last cycle
grep -q '^\[initial\]' "$D/gait/drive/experiment.ini" &&
    [ "$(grep -c '^segment = ' "$D/gait/drive/experiment.ini")" -ge 5 ] &&
    [ "$(head -2 "$D/gait/drive/track.csv" | tail -1)" = "t,x,y,theta" ] &&
    [ "$(wc -l <"$D/gait/drive/track.csv")" -gt 1500 ] && ok || bad "experiment.ini or track.csv"

# a tracker 10 mm noisy: the drive measures its noise on the poses at rest
# before the run (about 30), and the estimator is told it on the first
# cycle (a displacement's, sqrt 2 x 10 mm, is over twice position_sigma)
pair restnoise -- -s tracker.noise=0.01
s=$(s_of restnoise)
[ "$code" -eq 0 ] && awk -v n="$(json_field tracker_noise_at_rest_m "$s")" \
    'BEGIN { exit !(n > 0.007 && n < 0.013) }' && ok ||
    bad "the tracker's noise at rest: $(json_field tracker_noise_at_rest_m "$s") m, exit $code: $(tail -1 "$D/restnoise/drive.err")"

# a cycle ahead: an exact record, which swim fit takes as its experiment
# (the paper's lift, 1.2, back within 17 %: the servo's 50 Hz steps and
# rate limit against the smooth gait the model swims)
TANK_SC=$SQ DRIVE_SC=$SQ pair ahead $FENCE -s drive.decide=ahead
s=$(s_of ahead)
[ "$code" -eq 0 ] && [ "$(json_field decide "$s")" = ahead ] &&
    ! grep -q "began with the gait before" "$D/ahead/drive/experiment.ini" && ok ||
    bad "decide = ahead: exit $code, $(json_field decide "$s"): $(tail -1 "$D/ahead/drive.err")"
printf '[robot]\npreset = paper\n[fit]\nfree = lift_coeff\nexperiment = drive/experiment.ini drive/track.csv\nposition_sigma = 0.002\nheading_sigma_deg = 2\n' \
    >"$D/ahead/FIT.ini"
timeout 300 "$SWIM" fit "$D/ahead/FIT.ini" -d "$D/ahead/fit" >"$D/ahead/fit.log" 2>&1 &&
    awk -v l="$(sed -n 's/^lift_coeff = \([0-9.e+-]*\).*/\1/p' "$D/ahead/fit/robot.ini" | head -1)" \
        'BEGIN { exit !(l > 1.0 && l < 1.4) }' && ok ||
    bad "swim fit on the drive's logs: $(tail -1 "$D/ahead/fit.log")"

# the record is the tank's plant, pulse for pulse, even when the tank's
# poses come faster than its loop (1000 a second, noise-free): with the
# truth held, the replayed pulses swim the tracked path to a millimetre
# (a tank that swam its model to a pose's instant before its board sent
# that instant's pulse skipped pulses: 5 to 15 mm)
SPEED=10
TANK_SC=$SQ DRIVE_SC=$SQ pair fast $FENCE -s drive.decide=ahead -s run.max_time=30 -- \
    -s tracker.rate_hz=1000 -s tracker.phi=true -s run.max_time=30
SPEED=5
printf '[robot]\npreset = paper\n[fit]\nfree = time_offset\nexperiment = drive/experiment.ini drive/track.csv\nposition_sigma = 0.001\nheading_sigma_deg = 0.1\n' \
    >"$D/fast/FIT.ini"
timeout 300 "$SWIM" fit "$D/fast/FIT.ini" -d "$D/fast/fit" >"$D/fast/fit.log" 2>&1 &&
    awk -v r="$(sed -n 's/^residual rms: position \([0-9.e+-]*\) m.*/\1/p' "$D/fast/fit.log")" \
        'BEGIN { exit !(r != "" && r < 0.001) }' && ok ||
    bad "the record against the tank's own poses at 1000 Hz: $(grep -h 'residual rms' "$D/fast/fit.log") ($code)"
# the drive recorded the tank's phi, and swim fit swims it (the servo's
# path between the samples), from a lift 8 % off, back to the paper's 1.2
head -2 "$D/fast/drive/track.csv" | tail -1 | grep -q '^t,x,y,theta,phi$' && ok ||
    bad "the drive's track has no phi column: $(head -2 "$D/fast/drive/track.csv" | tail -1)"
printf '[robot]\npreset = paper\nlift_coeff = 1.3\n[fit]\nfree = lift_coeff time_offset\nexperiment = drive/experiment.ini drive/track.csv\nposition_sigma = 0.001\nheading_sigma_deg = 0.1\n' \
    >"$D/fast/PHI.ini"
timeout 300 "$SWIM" fit "$D/fast/PHI.ini" -d "$D/fast/phi" >"$D/fast/phi.log" 2>&1 &&
    awk -v l="$(sed -n 's/^lift_coeff = \([0-9.e+-]*\).*/\1/p' "$D/fast/phi/robot.ini" | head -1)" \
        'BEGIN { exit !(l > 1.194 && l < 1.206) }' && ! grep -q "noisy about" "$D/fast/phi.log" && ok ||
    bad "the fit on the tracked phi: $(grep -h '^  lift\|warning' "$D/fast/phi.log")"
# the same phi at 100 Hz and 0.5 deg noisy: the fit says the record alone
# would do better (its correction's knots 0.8 s apart)
awk -F, 'BEGIN { srand(5) } /^#/ || /^t,/ { print; next } NR % 10 != 0 { next }
    { u = rand(); v = rand(); n = sqrt(-2 * log(u + 1e-12)) * cos(6.2831853 * v)
      printf "%s,%s,%s,%s,%.6f\n", $1, $2, $3, $4, $5 + 0.5 * 0.0174533 * n }' \
    "$D/fast/drive/track.csv" >"$D/fast/drive/noisy.csv"
sed 's|drive/track.csv|drive/noisy.csv|' "$D/fast/PHI.ini" >"$D/fast/NOISY.ini"
timeout 300 "$SWIM" fit "$D/fast/NOISY.ini" -d "$D/fast/noisy" >"$D/fast/noisy.log" 2>&1 &&
    grep -q "its tracked phi is 0.[45][0-9] deg noisy about the record's servo" "$D/fast/noisy.log" && ok ||
    bad "a noisy tracked phi was not named: $(grep -h warning "$D/fast/noisy.log")"

# kind = table in gait mode: the host swims the very table the board holds
# (its identity checked against the board's), and decides each gait by it
pair table -s controller.kind=table -s controller.table="$D/uno/swim_table.h"
s=$(s_of table)
[ "$code" -eq 0 ] && [ "$(json_field stop_reason "$s")" = completed ] &&
    [ "$(json_field controller "$s")" = table ] && [ "$(json_field mode "$s")" = gait ] && ok ||
    bad "kind = table in gait mode: exit $code, $(tail -1 "$D/table/drive.err")"

# reference mode: the board's table steers to the host's line of sight
# (bounded, not the target: bench/drive.sh measures the median, 1.07 x)
TANK_SC=$SQ DRIVE_SC=$SQ pair reference $FENCE -s drive.mode=reference
s=$(s_of reference) t=$(t_of reference)
[ "$code" -eq 0 ] && [ "$(json_field mode "$s")" = reference ] && ok ||
    bad "reference mode: drive exit $code, $(tail -1 "$D/reference/drive.err")"
awk -v c="$(json_field crosstrack_rms_m "$t")" -v f="$fw_cross" -v w="$(json_field waypoints_reached "$t")" \
    'BEGIN { exit !(w == 4 && c > 0 && c <= 6 * f) }' && ok ||
    bad "reference mode truth: cross-track $(json_field crosstrack_rms_m "$t") (kind = firmware $fw_cross)"

# ---- every way a drive ends sends STOP ----------------------------------
stopped() { # name: the tank heard a STOP and the board centred its servo
    t=$(t_of "$1")
    [ "$(json_field ended "$t")" = stop_received ] && [ "$(json_field stops_received "$t")" -ge 1 ]
}

# the tracker falls silent at 8 s: STOP within its timeout and a little
TRACKER_TIMEOUT=0.5 pair lost -- -s tracker.lost_at=8
s=$(s_of lost) t=$(t_of lost)
[ "$code" -eq 1 ] && [ "$(json_field stop_reason "$s")" = tracker_lost ] && stopped lost &&
    grep -q "no pose from the tracker for 0.5" "$D/lost/drive.err" && ok ||
    bad "tracker loss: exit $code, $(json_field stop_reason "$s"): $(tail -1 "$D/lost/drive.err")"
awk -v r="$(json_field stop_received_s "$t")" -v c="$(json_field servo_centred_s "$t")" \
    'BEGIN { exit !(r > 8 && r - 8 <= 0.5 + 1.5 && c >= r && c - r < 0.2) }' && ok ||
    bad "tracker loss: STOP at $(json_field stop_received_s "$t") s, centred at $(json_field servo_centred_s "$t") s (lost at 8)"
[ -s "$D/lost/drive/cycles.csv" ] && [ -s "$D/lost/drive/track.csv" ] && ok ||
    bad "tracker loss: the outputs so far are missing"

# signals: each stops the robot, exit 128 + the signal, the outputs written
for sig in INT:130 TERM:143 HUP:129 QUIT:131; do
    n=${sig%:*} want=${sig#*:}
    SIGNAL=$n pair "sig$n"
    s=$(s_of "sig$n")
    [ "$code" -eq "$want" ] && [ "$(json_field stop_reason "$s")" = interrupted ] && json_ok "$s" &&
        stopped "sig$n" && [ "$(json_field stop_acknowledged "$s")" = 1 ] && ok ||
        bad "SIG$n: exit $code (want $want), $(json_field stop_reason "$s"), tank $(json_field ended "$(t_of "sig$n")"): $(tail -1 "$D/sig$n/drive.err")"
done
# SIGINT: the servo centred within 0.5 s of the wall after the signal
awk -v s="$(json_field interrupted_unix_s "$(s_of sigINT)")" -v c="$(json_field servo_centred_unix_s "$(t_of sigINT)")" \
    'BEGIN { exit !(s > 0 && c >= s && c - s <= 0.5) }' && ok ||
    bad "SIGINT: centred $(json_field servo_centred_unix_s "$(t_of sigINT)") vs signal $(json_field interrupted_unix_s "$(s_of sigINT)")"
# a crash (a failed assertion: SIGABRT) writes STOP to the port on its way down
SIGNAL=ABRT pair crash 2>/dev/null # (the shell's "Aborted")
[ "$code" -eq 134 ] && stopped crash && ok ||
    bad "a crash: exit $code, the tank $(json_field ended "$(t_of crash)"), $(json_field stops_received "$(t_of crash)") STOPs"
# a drive killed outright cannot: the board stops by itself, and the tank
# says it heard no STOP (null, "never")
SIGNAL=KILL pair killed 2>/dev/null
t=$(t_of killed)
[ "$code" -eq 137 ] && [ "$(json_field ended "$t")" = drive_gone ] &&
    grep -q '"stop_received_s":[[:space:]]*null' "$t" && grep -q '"servo_centred_s":[[:space:]]*null' "$t" &&
    grep -q "stop received never" "$D/killed/tank.err" && json_ok "$t" && ok ||
    bad "a killed drive: the tank $(json_field ended "$t"), $(grep stop_received_s "$t"): $(tail -1 "$D/killed/tank.err")"
# SIGINT while the board has not said HELLO: 130, not a fault's 1
SIGNAL=INT SIGNAL_AFTER=1 TANK_ELF=$D/impostor-MUTE.elf KILL_TANK=1 pair hello-int -s link.hello_wait=30
[ "$code" -eq 130 ] && grep -q "interrupted" "$D/hello-int/drive.err" && ok ||
    bad "SIGINT before HELLO: exit $code: $(tail -1 "$D/hello-int/drive.err")"
# max_time: the drive ends by itself, the cycle running then cut 2 s later at most
DRIVE_SC=$SQ TANK_SC=$SQ pair maxtime $FENCE -s run.max_time=6
s=$(s_of maxtime)
[ "$code" -eq 3 ] && [ "$(json_field stop_reason "$s")" = max_time ] && stopped maxtime &&
    awk -v t="$(json_field time_s "$s")" 'BEGIN { exit !(t >= 6 && t <= 8) }' && ok ||
    bad "max_time 6: exit $code, $(json_field stop_reason "$s") at $(json_field time_s "$s") s"

# ---- hostile boards and links ---------------------------------------------
# a board made for another robot: refused, both identities named, nothing written
TANK_SC=scenarios/light_drag.ini TANK_ELF=$OTHER KILL_TANK=1 pair other
[ "$code" -eq 2 ] && [ ! -e "$D/other/drive" ] &&
    grep -q "the board says it was made for robot [0-9a-f]*, table [0-9a-f]*; the scenario's is robot [0-9a-f]*: build this scenario's program with make firmware SCENARIO=$CO and flash it" \
        "$D/other/drive.err" && ok || bad "another robot's board: exit $code, $(tail -1 "$D/other/drive.err")"
# the tank without [controller] firmware: the program kept for its robot,
# or the line that says where it looked and what builds it
"$SWIM" tank scenarios/light_drag.ini --link "$D/nolink2" --tracker udp://127.0.0.1:9 2>"$D/tkelf.err"
[ $? -eq 2 ] && grep -q "scenarios/light_drag.ini: \[controller\] firmware is not given, and this robot's Uno program is not in build/firmware/robot-[0-9a-f]*/swim_uno.elf: build it with make firmware SCENARIO=scenarios/light_drag.ini" "$D/tkelf.err" &&
    ok || bad "the tank with no program: $(cat "$D/tkelf.err")"
# ... and kept (as make firmware keeps it), the tank runs it: its port appears
kept=build/firmware/robot-$("$SWIM" identity scenarios/light_drag.ini 2>/dev/null | cut -c1-8)
sh scripts/keep-firmware.sh "$SWIM" scenarios/light_drag.ini "$D/other" >/dev/null &&
    cmp -s "$kept/swim_uno.elf" "$OTHER" && ! ls "$kept" | grep -q tmp && ok ||
    bad "keep-firmware did not keep the program in $kept"
timeout 20 "$SWIM" tank scenarios/light_drag.ini --link "$D/keptlink" --tracker udp://127.0.0.1:9 \
    >/dev/null 2>"$D/tkkept.err" &
tk=$!
i=0
while [ ! -e "$D/keptlink" ] && [ $i -lt 100 ]; do sleep 0.1; i=$((i + 1)); done
[ -e "$D/keptlink" ] && ok || bad "the tank did not run the kept program: $(cat "$D/tkkept.err")"
kill "$tk" 2>/dev/null; wait "$tk" 2>/dev/null
rm -rf "$kept"
# boards of another link version: refused (exit 2), named
TANK_ELF=$D/impostor-OLDLINK.elf KILL_TANK=1 pair oldlink
[ "$code" -eq 2 ] && grep -q "the board speaks link v2, the host v4" "$D/oldlink/drive.err" && ok ||
    bad "a v2 board: exit $code, $(tail -1 "$D/oldlink/drive.err")"
TANK_ELF=$D/impostor-SHORTHELLO.elf KILL_TANK=1 pair shorthello
[ "$code" -eq 2 ] && grep -q "HELLO has 24 bytes where link v4's has 25" "$D/shorthello/drive.err" && ok ||
    bad "a 22-byte HELLO: exit $code, $(tail -1 "$D/shorthello/drive.err")"
# a board that answers HELLO and swims no cycle: link_lost long before max_time
TANK_ELF=$D/impostor-HELLOONLY.elf KILL_TANK=1 pair helloonly
s=$(s_of helloonly)
[ "$code" -eq 1 ] && [ "$(json_field stop_reason "$s")" = link_lost ] &&
    grep -q "no cycle reported by the board" "$D/helloonly/drive.err" &&
    awk -v t="$(json_field time_s "$s")" 'BEGIN { exit !(t < 15) }' && stopped helloonly && ok ||
    bad "a board that only says HELLO: exit $code, $(json_field stop_reason "$s") at $(json_field time_s "$s") s: $(tail -1 "$D/helloonly/drive.err")"
# the link toward the board drops out for 2.2 s: the board stops by itself
# at its 2 s timeout and says so; the drive ends link_lost, its STOP heard
# once the link is back
{ cat $CO; printf '[faults]\nlink_cut_at = 5 2.2\nlink_cut = to_board\n'; } >"$D/dropout.ini"
TANK_SC=$D/dropout.ini pair dropout
s=$(s_of dropout)
[ "$code" -eq 1 ] && [ "$(json_field stop_reason "$s")" = link_lost ] &&
    grep -q "the board says it stopped by itself (its link timeout" "$D/dropout/drive.err" &&
    [ "$(json_field stop_acknowledged "$s")" = 1 ] && awk -v t="$(json_field time_s "$s")" 'BEGIN { exit !(t < 10) }' &&
    ok || bad "a dropout toward the board: exit $code, $(json_field stop_reason "$s") at $(json_field time_s "$s") s: $(tail -1 "$D/dropout/drive.err")"
# the board's first ACK lost on the way: STOP is sent again, and acknowledged
pair acklost -- -s faults.acks_lost=1
s=$(s_of acklost) t=$(t_of acklost)
[ "$code" -eq 0 ] && [ "$(json_field stop_acknowledged "$s")" = 1 ] && [ "$(json_field stops_received "$t")" -ge 2 ] &&
    ok || bad "the first ACK lost: exit $code, ack $(json_field stop_acknowledged "$s"), $(json_field stops_received "$t") STOPs"
# a slow radio (0.15 s each way, over the board's 0.1 s grace) with each
# gait decided as its cycle starts: every gait late, and the host's count
# of misses is the board's
pair late -s drive.decide=at_start -- -s faults.link_delay=0.15
s=$(s_of late)
awk -v m="$(json_field deadline_misses "$s")" -v l="$(json_field late_gaits "$s")" -v n="$(json_field cycles "$s")" \
    'BEGIN { exit !(m == l && m >= n / 2 && n > 5) }' && { [ "$code" -eq 0 ] || [ "$code" -eq 3 ]; } && ok ||
    bad "a slow radio: exit $code, $(json_field deadline_misses "$s") misses, the board $(json_field late_gaits "$s") late, $(json_field cycles "$s") cycles"

# ---- poses checked before they are believed --------------------------------
# no fence: refused before the port is opened (the tank sees no drive)
DRIVE_SC=$SQ KILL_TANK=1 pair nofence
[ "$code" -eq 2 ] && [ "$(wc -l <"$D/nofence/drive.err")" -eq 1 ] &&
    grep -q "\[tank\] x_min, x_max, y_min and y_max are needed to move the robot" "$D/nofence/drive.err" &&
    ! grep -q "session" "$D/nofence/tank.err" && ok || bad "no fence: exit $code: $(cat "$D/nofence/drive.err")"
# -d naming a file: refused before the port is opened
printf 'keep me\n' >"$D/afile"
KILL_TANK=1 pair dfile -d "$D/afile"
[ "$code" -eq 2 ] && [ "$(cat "$D/afile")" = "keep me" ] && ! grep -q "session" "$D/dfile/tank.err" &&
    grep -q "is not a folder" "$D/dfile/drive.err" && ok || bad "-d a file: exit $code: $(cat "$D/dfile/drive.err")"
# the tracker in mm, its frame turned by 30 deg and moved: set right by the keys
F="-s tracker.units=mm -s tracker.rotation_deg=30 -s tracker.origin_x=0.4 -s tracker.origin_y=-0.2"
# shellcheck disable=SC2086
pair frame $F -- $F
[ "$code" -eq 0 ] && [ "$(json_field waypoints_reached "$(t_of frame)")" = 2 ] && ok ||
    bad "a frame set right by the keys: exit $code, $(tail -1 "$D/frame/drive.err")"
# ... and without them the robot is 250 m away, outside the fence: nothing moves
# shellcheck disable=SC2086
pair noframe -- $F
[ "$code" -eq 1 ] && [ "$(json_field stop_reason "$(s_of noframe)")" = out_of_bounds ] &&
    grep -q "outside the tank's fence.*nothing was moved" "$D/noframe/drive.err" &&
    [ "$(json_field cycles "$(t_of noframe)")" = 0 ] && stopped noframe && ok ||
    bad "a frame not set right: exit $code, $(tail -1 "$D/noframe/drive.err")"
# mm read as m (the robot starts at the origin, where both agree): stopped
# as soon as it swims, within 2 s
pair mm -- -s tracker.units=mm
s=$(s_of mm)
[ "$code" -eq 1 ] && [ "$(json_field stop_reason "$s")" = tracker_implausible ] && stopped mm &&
    grep -q "a tracker in mm read as m" "$D/mm/drive.err" &&
    awk -v t="$(json_field time_s "$s")" 'BEGIN { exit !(t <= 2) }' && ok ||
    bad "mm read as m: exit $code, $(json_field stop_reason "$s") at $(json_field time_s "$s") s: $(tail -1 "$D/mm/drive.err")"
# stamps that cannot be Unix time, from a tracker of its own: named at the
# start with the key that fixes it (the tank's poses go elsewhere)
fake_tracker() { # port, stamp (since: s since it began; ahead: Unix + 1 s), seconds
    bash -c 'p=$1 how=$2 n=$(($3 * 30)) t0=$(date +%s.%N)
        for i in $(seq $n); do
            awk -v now="$(date +%s.%N)" -v t0="$t0" -v how="$how" \
                "BEGIN { printf \"%.6f,0,0,0\\n\", how == \"since\" ? now - t0 : now + 1 }" \
                >/dev/udp/127.0.0.1/$p
            sleep 0.033
        done' fake "$@" 2>/dev/null &
}
next_port
CLOCK_PORT=$PORT
for how in since ahead; do
    fake_tracker $CLOCK_PORT $how 8
    fake=$!
    TANK_TO=9 SOURCE=udp://127.0.0.1:$CLOCK_PORT KILL_TANK=1 pair "clock-$how" -s tracker.timeout=3
    kill $fake 2>/dev/null
    wait $fake 2>/dev/null
    [ "$code" -eq 2 ] && grep -q "set \[tracker\] clock = tracker" "$D/clock-$how/drive.err" && ok ||
        bad "stamps $how: exit $code: $(tail -1 "$D/clock-$how/drive.err")"
done
grep -q "behind the host's Unix time" "$D/clock-since/drive.err" &&
    grep -q "ahead of the host's Unix time" "$D/clock-ahead/drive.err" && ok || bad "the clock's messages"
# bad lines and a pose from the past among the tracker's: counted, the
# first kept, summary.json valid JSON (it was garbage once)
inject() {
    sleep 1
    bash -c 'p=$1
        printf "\377\376,0\n" >/dev/udp/127.0.0.1/$p
        printf "1.0,,2\n" >/dev/udp/127.0.0.1/$p
        printf "nan,0,0\n" >/dev/udp/127.0.0.1/$p
        printf "1000.0,0.1,0.1,0\n" >/dev/udp/127.0.0.1/$p' inject "$1" 2>/dev/null
}
next_port
BAD_PORT=$((PORT + 1))
(inject $BAD_PORT) &
TANK_TO=$BAD_PORT SOURCE=udp://127.0.0.1:$BAD_PORT pair badlines
s=$(s_of badlines)
[ "$code" -eq 0 ] && json_ok "$s" && [ "$(json_field bad_lines "$s")" = 3 ] &&
    [ "$(json_field out_of_order "$s")" = 1 ] && ok ||
    bad "bad tracker lines: exit $code, $(json_field bad_lines "$s") bad, $(json_field out_of_order "$s") out of order; $(cat "$D/json.err" 2>/dev/null | tail -1)"
# (the bytes that are not text kept as escapes: \xff in the file, \\xff in its JSON)
grep -q '"first_bad_line":[[:space:]]*"\\\\xff\\\\xfe,0"' "$s" && ok || bad "first_bad_line: $(grep first_bad "$s")"
# two drives on one tracker port: the second is refused before it opens its port
out="$D/twice"
start_tank "$out"
timeout 60 "$SWIM" drive $CO -s link.port="$out/link" -s tracker.source=udp://127.0.0.1:$PORT \
    --dry-run >"$out/first.out" 2>"$out/first.err" &
first=$!
sleep 0.3
timeout 60 "$SWIM" drive $CO -s link.port="$out/link" -s tracker.source=udp://127.0.0.1:$PORT \
    -s drive.time_scale=$SPEED -d "$out/second" >"$out/second.out" 2>"$out/second.err"
code=$?
wait $first
wait $tank_pid
[ "$code" -eq 2 ] && grep -q "Address already in use (another swim drive" "$out/second.err" &&
    [ "$(json_field port_opens "$out/tank/summary.json")" = 1 ] && ok ||
    bad "two drives, one tracker port: exit $code: $(cat "$out/second.err")"

# a dry run without a fence says so; nothing moves
DRIVE_SC=$SQ pair dry --dry-run
[ "$code" -eq 0 ] && [ ! -e "$D/dry/drive" ] &&
    grep -q "speaks link v4, ticks at 50 Hz, started by its reset pin" "$D/dry/drive.err" &&
    grep -q "no fence: a swim would be refused" "$D/dry/drive.err" &&
    grep -q "dry run: nothing was moved" "$D/dry/drive.err" && [ "$(json_field cycles "$(t_of dry)")" = 0 ] && ok ||
    bad "dry run: exit $code: $(cat "$D/dry/drive.err")"
awk -v r="$(sed -n 's/.*): \([0-9.]*\) poses a second.*/\1/p' "$D/dry/drive.err")" \
    'BEGIN { exit !(r > 27 && r < 33) }' && ok || bad "dry run: the tracker's rate"
# the simulation's keys do nothing to a drive: named once, every pose used
pair simkeys -s disturbance.position_drop=0.9 -s disturbance.heading_noise_deg=5
s=$(s_of simkeys)
[ "$code" -eq 0 ] && grep -q "warning: \[disturbance\] position_drop, heading_noise_deg: the simulation's" \
    "$D/simkeys/drive.err" &&
    awk -F, 'NR > 1 && ($21 == "" || $21 == "nan") { lost++ } END { exit !(NR > 5 && lost == 0) }' \
        "$D/simkeys/drive/cycles.csv" && ok ||
    bad "simulated keys in a drive: exit $code: $(grep warning "$D/simkeys/drive.err")"
# a slow, lossy tracker (30 % dropped, 150 ms late): a cycle ahead, completed
pair slow -- -s tracker.drop=0.3 -s tracker.latency=0.15
s=$(s_of slow)
[ "$code" -eq 0 ] && [ "$(json_field decide "$s")" = ahead ] &&
    awk -v l="$(json_field latency_p50_s "$s")" 'BEGIN { exit !(l > 0.14 && l < 0.2) }' && ok ||
    bad "slow tracker: exit $code, decide $(json_field decide "$s"), latency $(json_field latency_p50_s "$s")"

# ---- the tank: a fixture a lab reuses ---------------------------------------
# one tank, two sessions (a dry run, then the swim), each from the start
TANK_SERVE=1 start_tank "$D/serve"
timeout 60 "$SWIM" drive $CO -s link.port="$D/serve/link" -s tracker.source=udp://127.0.0.1:$PORT \
    -s drive.time_scale=$SPEED --dry-run >/dev/null 2>"$D/serve/dry.err"
timeout 120 "$SWIM" drive $CO -s link.port="$D/serve/link" -s tracker.source=udp://127.0.0.1:$PORT \
    -s drive.time_scale=$SPEED -s tracker.timeout=3 -d "$D/serve/drive" >/dev/null 2>"$D/serve/drive.err"
code=$?
sleep 0.5
kill -TERM $tank_pid
wait $tank_pid
tank_code=$?
t="$D/serve/tank/summary.json"
[ "$code" -eq 0 ] && [ "$tank_code" -eq 0 ] && [ "$(json_field session "$t")" = 2 ] &&
    [ "$(json_field ended "$t")" = stop_received ] && [ "$(json_field waypoints_reached "$t")" = 2 ] &&
    grep -q "session 1 stop_received" "$D/serve/tank.err" && ok ||
    bad "a tank serving two sessions: drive $code, tank $tank_code, session $(json_field session "$t") $(json_field ended "$t"): $(tail -1 "$D/serve/tank.err")"
# it removes only the link it made: another tank's, made since, stays
TANK_SERVE=1 start_tank "$D/own"
a=$tank_pid
timeout 30 "$SWIM" tank $CO -s controller.firmware="$ELF" --link "$D/own/link" \
    --tracker udp://127.0.0.1:9 --speed $SPEED -d "$D/own/b" >/dev/null 2>"$D/own/b.err" &
b=$!
sleep 0.5
kill -TERM $a
wait $a
[ -L "$D/own/link" ] && ok || bad "a tank removed another tank's link"
kill -TERM $b
wait $b
[ ! -e "$D/own/link" ] && [ ! -L "$D/own/link" ] && ok || bad "a tank left its own link"
# refusals: one line each, exit 2, no banner
refuse() { # name, words, then the tank's arguments
    n=$1 words=$2
    shift 2
    timeout 30 "$SWIM" tank "$@" >/dev/null 2>"$D/refuse-$n.err"
    c=$?
    [ "$c" -eq 2 ] && [ "$(wc -l <"$D/refuse-$n.err")" -eq 1 ] && grep -q "$words" "$D/refuse-$n.err" && ok ||
        bad "tank refusal $n: exit $c: $(cat "$D/refuse-$n.err")"
}
printf 'keep me\n' >"$D/regular"
refuse regular "not a symlink" $SQ -s controller.firmware="$ELF" --link "$D/regular" --tracker udp://127.0.0.1:9
[ "$(cat "$D/regular")" = "keep me" ] && ok || bad "the tank changed a regular file"
refuse nofolder "its folder is not there" $SQ -s controller.firmware="$ELF" --link "$D/no/such/link" \
    --tracker udp://127.0.0.1:9
refuse notracker "\-\-link PATH and --tracker udp://HOST:PORT are both needed" $SQ -s controller.firmware="$ELF" \
    --link "$D/l"
refuse otherrobot "was made for another robot.*make firmware SCENARIO=scenarios/square.ini" $SQ \
    -s controller.firmware="$OTHER" --link "$D/l" --tracker udp://127.0.0.1:9

# the sanitized build drives the course too
if [ -n "${SWIM_SAN:-}" ]; then
    DRIVE=$SWIM_SAN pair san
    [ "$code" -eq 0 ] && ! grep -q "runtime error\|AddressSanitizer" "$D/san/drive.err" && ok ||
        bad "the sanitized drive: exit $code, $(grep -m1 'runtime error\|Sanitizer' "$D/san/drive.err")"
fi

# swim run names the virtual tank's [tracker] keys it does not use
"$SWIM" run $CO -s tracker.noise=0.01 -s tracker.latency=0.1 -d "$D/runwarn" >/dev/null 2>"$D/runwarn.err"
grep -q "warning: \[tracker\] noise, latency: the virtual tank's (swim tank); swim run's tracker is \[disturbance\]" \
    "$D/runwarn.err" && ok || bad "swim run and the tank's tracker keys: $(cat "$D/runwarn.err")"

# bad input: one line, exit 2, nothing written
timeout 30 "$SWIM" drive $SQ -s tracker.source=udp://127.0.0.1:9 -d "$D/bad1" >/dev/null 2>"$D/bad1.err"
[ $? -eq 2 ] && [ "$(wc -l <"$D/bad1.err")" -eq 1 ] && grep -q "\[link\] port: is not given" "$D/bad1.err" &&
    [ ! -e "$D/bad1" ] && ok || bad "no port: $(cat "$D/bad1.err")"
timeout 30 "$SWIM" drive $SQ -s link.port=/dev/null -s tracker.source=udp://tracker.lab:9 -d "$D/bad2" \
    >/dev/null 2>"$D/bad2.err"
[ $? -eq 2 ] && grep -q "'tracker.lab' is not an IPv4 address (such as 127.0.0.1) or localhost" "$D/bad2.err" &&
    ok || bad "a host name as the source: $(cat "$D/bad2.err")"
# localhost is this machine: taken as 127.0.0.1 (the drive goes on to the port)
timeout 30 "$SWIM" drive $SQ -s link.port=/dev/null -s tracker.source=udp://localhost:9 $FENCE \
    -d "$D/bad2b" >/dev/null 2>"$D/bad2b.err"
! grep -q "localhost" "$D/bad2b.err" && grep -q "/dev/null: not a serial port" "$D/bad2b.err" && ok ||
    bad "localhost as the source: $(cat "$D/bad2b.err")"
# the tank's --tracker: what was given and what is wanted
"$SWIM" tank $SQ --link "$D/nolink" --tracker 127.0.0.1:9000 2>"$D/tk1.err"
[ $? -eq 2 ] && grep -q "^swim tank: --tracker: '127.0.0.1:9000' is not udp://HOST:PORT (the tank sends its poses over UDP: write udp://127.0.0.1:9000)$" "$D/tk1.err" &&
    ok || bad "the tank's --tracker without udp://: $(cat "$D/tk1.err")"
"$SWIM" tank $SQ --link "$D/nolink" --tracker udp://localhost 2>"$D/tk2.err"
[ $? -eq 2 ] && grep -q "'udp://localhost' is not udp://HOST:PORT (HOST an IPv4 address or localhost, PORT in 1..65535)" "$D/tk2.err" &&
    ok || bad "the tank's --tracker without a port: $(cat "$D/tk2.err")"
# shellcheck disable=SC2086
timeout 30 "$SWIM" drive $SQ -s link.port=/dev/null -s tracker.source=udp://127.0.0.1:9 $FENCE -d "$D/bad3" \
    >/dev/null 2>"$D/bad3.err"
[ $? -eq 1 ] && grep -q "/dev/null: not a serial port" "$D/bad3.err" && [ ! -e "$D/bad3" ] && ok ||
    bad "not a serial port: $(cat "$D/bad3.err")"

echo "drive tests: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
