#!/bin/sh
# swim drive against the virtual tank (swim tank), both processes for real:
# the pseudo-terminal between them, the tracker's UDP datagrams on
# 127.0.0.1. The square in gait and reference mode at 10 x real time, the
# tracker lost mid-course, SIGINT mid-course, a board made for another
# robot, a tracker in millimetres on a turned and moved frame, a dry run,
# a slow and lossy tracker, the road from a drive's logs to swim fit, and
# bad input. Every run is bounded by timeout.
# Usage: [SWIM_SAN=path/to/sanitized/swim] tests/drive/run.sh path/to/swim OUTDIR
set -u
SWIM=$1
D=$2
rm -rf "$D"
mkdir -p "$D"
passed=0 failed=0
ok() { passed=$((passed + 1)); }
bad() { failed=$((failed + 1)); echo "FAIL: $*" >&2; }
field() { sed -n "s/^[[:space:]]*\"$1\":[[:space:]]*\"*\([^,\"]*\)\"*,*$/\1/p" "$2" | head -1; }
export SWIM_CACHE_DIR="$D/cache"
SQ=scenarios/square.ini

# the programs a user flashes: for the square's robot, and for another
sh scripts/build-firmware.sh "$SWIM" $SQ "$D/uno" >"$D/uno.log" 2>&1 && ok ||
    { bad "the Uno program did not build"; cat "$D/uno.log" >&2; }
sh scripts/build-firmware.sh "$SWIM" scenarios/light_drag.ini "$D/other" >"$D/other.log" 2>&1 && ok ||
    bad "the other robot's program did not build"
ELF=$(cd "$D/uno" && pwd)/swim_uno.elf

# a UDP port for each pair: the test's pid spread over 20000..39999
n_port=0
next_port() { n_port=$((n_port + 1)); PORT=$((20000 + ($$ * 13 + n_port * 97) % 20000)); }

# pair NAME SPEED [drive args] [-- tank args]: the tank in the background,
# the drive in the foreground (its exit code in $code), both bounded
pair() {
    name=$1 speed=$2
    shift 2
    out="$D/$name"
    mkdir -p "$out"
    next_port
    dargs="" targs="" side=drive
    for a in "$@"; do
        if [ "$a" = "--" ]; then side=tank; continue; fi
        if [ $side = drive ]; then dargs="$dargs $a"; else targs="$targs $a"; fi
    done
    # shellcheck disable=SC2086
    timeout 300 "$SWIM" tank $SQ -s controller.firmware="$TANK_ELF" --link "$out/link" \
        --tracker udp://127.0.0.1:$PORT --speed "$speed" -d "$out/tank" $targs \
        >"$out/tank.out" 2>"$out/tank.err" &
    tank_pid=$!
    for i in $(seq 100); do [ -L "$out/link" ] && break; sleep 0.05; done
    # (signalled, the drive runs without timeout, which would take the
    # signal itself; the tank's max_time and the signal bound it)
    bound="timeout 300"
    [ -n "${SIGNAL_AFTER:-}" ] && bound=""
    # shellcheck disable=SC2086
    # (the tracker's timeout is 0.2 wall s at 10 x, not 0.05, so that a busy
    # machine's pause is not a lost tracker; the loss test sets its own)
    $bound "${DRIVE:-$SWIM}" drive $SQ -s link.port="$out/link" \
        -s tracker.source=udp://127.0.0.1:$PORT -s drive.time_scale="$speed" -d "$out/drive" \
        -s tracker.timeout="${TRACKER_TIMEOUT:-2}" $TANK_FENCE \
        $dargs >"$out/drive.out" 2>"$out/drive.err" &
    drive_pid=$!
    if [ -n "${SIGNAL_AFTER:-}" ]; then
        sleep "$SIGNAL_AFTER"
        kill -INT $drive_pid
    fi
    wait $drive_pid
    code=$?
    wait $tank_pid
    tank_code=$?
}
TANK_ELF=$ELF
TANK_FENCE="-s tank.x_min=-3 -s tank.x_max=3 -s tank.y_min=-3 -s tank.y_max=3"

# what swim run does with the same course: the MPC, and the board's table
"$SWIM" run $SQ -d "$D/run-mpc" >"$D/run-mpc.log" 2>&1 && ok || bad "swim run (mpc) failed"
"$SWIM" run $SQ -s controller.kind=firmware -s controller.firmware="$ELF" -d "$D/run-fw" \
    >"$D/run-fw.log" 2>&1 && ok || bad "swim run (firmware) failed"
mpc_cross=$(field crosstrack_rms_m "$D/run-mpc/summary.json")
mpc_time=$(field time_s "$D/run-mpc/summary.json")
fw_cross=$(field crosstrack_rms_m "$D/run-fw/summary.json")

# gait mode: the host's MPC decides each gait as its cycle starts
pair gait 10
s="$D/gait/drive/summary.json" t="$D/gait/tank/summary.json"
[ "$code" -eq 0 ] && [ "$(field stop_reason "$s")" = completed ] && ok ||
    bad "gait mode: drive exit $code, $(tail -1 "$D/gait/drive.err")"
[ "$tank_code" -eq 0 ] && [ "$(field ended "$t")" = stop_received ] && ok ||
    bad "gait mode: the tank ended $(field ended "$t") ($tank_code)"
[ "$(field decide "$s")" = at_start ] && [ "$(field deadline_misses "$s")" = 0 ] &&
    [ "$(field late_gaits "$s")" = 0 ] && [ "$(field stop_acknowledged "$s")" = 1 ] && ok ||
    bad "gait mode: decide $(field decide "$s"), $(field deadline_misses "$s") misses, $(field late_gaits "$s") late"
gait_cross=$(field crosstrack_rms_m "$t")
# the truth: every waypoint, swum as long as swim run swims it, the cross-track
# a few times swim run's at most (measured 1.1 to 1.3 x; a cycle's waypoint
# switch early or late makes it bimodal, docs/driving.md)
awk -v c="$gait_cross" -v m="$mpc_cross" -v tt="$(field time_s "$t")" -v tm="$mpc_time" \
    -v w="$(field waypoints_reached "$t")" -v n="$(field cycles "$t")" -v nd="$(field cycles "$s")" \
    'BEGIN { exit !(w == 4 && c > 0 && c <= 3 * m && tt > 0.9 * tm && tt < 1.15 * tm && n == nd) }' &&
    ok || bad "gait mode truth: cross-track $gait_cross (swim run $mpc_cross), time $(field time_s "$t") ($mpc_time), $(field cycles "$t") cycles"
awk -v u="$(field cpu_share "$s")" 'BEGIN { exit !(u > 0 && u < 0.05 * 10) }' && ok ||
    bad "the drive used $(field cpu_share "$s") of a core at 10 x"
# the logs are a swim fit experiment: the gaits the board reported, the poses to the last cycle
grep -q '^\[initial\]' "$D/gait/drive/experiment.ini" &&
    [ "$(grep -c '^segment = ' "$D/gait/drive/experiment.ini")" -ge 5 ] &&
    [ "$(head -2 "$D/gait/drive/track.csv" | tail -1)" = "t,x,y,theta" ] &&
    [ "$(wc -l <"$D/gait/drive/track.csv")" -gt 1500 ] && ok || bad "experiment.ini or track.csv"
grep -q "cycles began with the gait before theirs" "$D/gait/drive/experiment.ini" &&
    grep -q "for a swim fit experiment, drive with -s drive.decide=ahead" "$D/gait/drive.err" && ok ||
    bad "the mixed cycles of decide = at_start are not said"

# a cycle ahead: an exact record, which swim fit takes as its experiment:
# the paper's lift, 1.2, back within 17 % (measured 1.08 to 1.11, with a
# reduced chi-square of 20 to 40 that says why: the servo's 50 Hz steps
# and rate limit against the smooth gait the model swims)
pair ahead 10 -s drive.decide=ahead
s="$D/ahead/drive/summary.json"
[ "$code" -eq 0 ] && [ "$(field decide "$s")" = ahead ] && [ "$(field deadline_misses "$s")" = 0 ] &&
    ! grep -q "began with the gait before" "$D/ahead/drive/experiment.ini" && ok ||
    bad "decide = ahead: exit $code, $(field decide "$s"): $(tail -1 "$D/ahead/drive.err")"
printf '[robot]\npreset = paper\n[fit]\nfree = lift_coeff\nexperiment = drive/experiment.ini drive/track.csv\nposition_sigma = 0.002\nheading_sigma_deg = 2\n' \
    >"$D/ahead/FIT.ini"
timeout 300 "$SWIM" fit "$D/ahead/FIT.ini" -d "$D/ahead/fit" >"$D/ahead/fit.log" 2>&1 &&
    awk -v l="$(sed -n 's/^lift_coeff = \([0-9.e+-]*\).*/\1/p' "$D/ahead/fit/robot.ini" | head -1)" \
        'BEGIN { exit !(l > 1.0 && l < 1.4) }' && ok ||
    bad "swim fit on the drive's logs: $(tail -1 "$D/ahead/fit.log")"

# reference mode: the board's table steers to the host's line of sight
pair reference 10 -s drive.mode=reference
s="$D/reference/drive/summary.json" t="$D/reference/tank/summary.json"
[ "$code" -eq 0 ] && [ "$(field mode "$s")" = reference ] && ok ||
    bad "reference mode: drive exit $code, $(tail -1 "$D/reference/drive.err")"
# (bounded, not the target: the board's table on a reference streamed over
# a pseudo-terminal at 10 x switches a waypoint a cycle early or late with
# the machine's load, one square in a few at about 10 mm against kind =
# firmware's 2.6; bench/drive.sh measures the median, 1.07 x)
awk -v c="$(field crosstrack_rms_m "$t")" -v f="$fw_cross" -v w="$(field waypoints_reached "$t")" \
    'BEGIN { exit !(w == 4 && c > 0 && c <= 6 * f) }' && ok ||
    bad "reference mode truth: cross-track $(field crosstrack_rms_m "$t") (kind = firmware $fw_cross)"

# the tracker falls silent at 20 s: STOP within its timeout and 0.1 s
TRACKER_TIMEOUT=0.5 pair lost 10 -- -s tracker.lost_at=20
s="$D/lost/drive/summary.json" t="$D/lost/tank/summary.json"
[ "$code" -eq 1 ] && [ "$(field stop_reason "$s")" = tracker_lost ] &&
    grep -q "no pose from the tracker for 0.5" "$D/lost/drive.err" && ok ||
    bad "tracker loss: exit $code, $(field stop_reason "$s"): $(tail -1 "$D/lost/drive.err")"
awk -v r="$(field stop_received_s "$t")" -v c="$(field servo_centred_s "$t")" \
    'BEGIN { exit !(r > 20 && r - 20 <= 0.5 + 0.1 && c >= r && c - r < 0.1) }' && ok ||
    bad "tracker loss: STOP at $(field stop_received_s "$t") s, centred at $(field servo_centred_s "$t") s (lost at 20)"
[ -s "$D/lost/drive/cycles.csv" ] && [ -s "$D/lost/drive/track.csv" ] && ok ||
    bad "tracker loss: the outputs so far are missing"

# SIGINT mid-course: the servo centred within 0.5 s of the signal (tank time)
SIGNAL_AFTER=2 pair interrupt 10
s="$D/interrupt/drive/summary.json" t="$D/interrupt/tank/summary.json"
[ "$code" -eq 130 ] && [ "$(field stop_reason "$s")" = interrupted ] && ok ||
    bad "SIGINT: exit $code, $(field stop_reason "$s"): $(tail -1 "$D/interrupt/drive.err")"
awk -v s="$(field interrupted_unix_s "$s")" -v c="$(field servo_centred_unix_s "$t")" \
    'BEGIN { exit !(s > 0 && c >= s && (c - s) * 10 <= 0.5) }' && ok ||
    bad "SIGINT: centred $(field servo_centred_unix_s "$t") vs signal $(field interrupted_unix_s "$s")"

# a board made for another robot: refused, both identities named, nothing written
TANK_ELF=$(cd "$D/other" && pwd)/swim_uno.elf
pair other 10
TANK_ELF=$ELF
[ "$code" -eq 2 ] && [ ! -e "$D/other/drive" ] &&
    grep -q "the board says it was made for robot [0-9a-f]*, table [0-9a-f]*; the scenario's is robot [0-9a-f]*" \
        "$D/other/drive.err" && ok || bad "another robot's board: exit $code, $(tail -1 "$D/other/drive.err")"

# the tracker in mm, its frame turned by 30 deg and moved: set right by the keys
F="-s tracker.units=mm -s tracker.rotation_deg=30 -s tracker.origin_x=0.4 -s tracker.origin_y=-0.2"
FENCE="-s tank.x_min=-1.5 -s tank.x_max=0.5 -s tank.y_min=-0.5 -s tank.y_max=1.5"
# shellcheck disable=SC2086
pair frame 10 $F $FENCE -- $F
[ "$code" -eq 0 ] && [ "$(field waypoints_reached "$D/frame/tank/summary.json")" = 4 ] && ok ||
    bad "a frame set right by the keys: exit $code, $(tail -1 "$D/frame/drive.err")"
# ... and without them the robot is 250 m away, outside the fence: stopped at once
# shellcheck disable=SC2086
pair noframe 10 $FENCE -- $F
[ "$code" -eq 1 ] && [ "$(field stop_reason "$D/noframe/drive/summary.json")" = out_of_bounds ] &&
    grep -q "outside the tank's fence" "$D/noframe/drive.err" && ok ||
    bad "a frame not set right: exit $code, $(tail -1 "$D/noframe/drive.err")"

# a dry run: the board's HELLO and the tracker's rate and latency; nothing moves
pair dry 10 --dry-run
[ "$code" -eq 0 ] && [ ! -e "$D/dry/drive" ] &&
    grep -q "speaks link v2, ticks at 50 Hz, started by its reset pin" "$D/dry/drive.err" &&
    grep -q "poses a second" "$D/dry/drive.err" && grep -q "dry run: nothing was moved" "$D/dry/drive.err" &&
    [ "$(field cycles "$D/dry/tank/summary.json")" = 0 ] && ok ||
    bad "dry run: exit $code: $(cat "$D/dry/drive.err")"
awk -v r="$(sed -n 's/.*): \([0-9.]*\) poses a second.*/\1/p' "$D/dry/drive.err")" \
    'BEGIN { exit !(r > 27 && r < 33) }' && ok || bad "dry run: the tracker's rate"

# a slow, lossy tracker (30 % dropped, 150 ms late): the drive decides a
# cycle ahead and completes (measured 1.1 to 1.2 x the clean cross-track)
pair slow 10 -- -s tracker.drop=0.3 -s tracker.latency=0.15
s="$D/slow/drive/summary.json" t="$D/slow/tank/summary.json"
[ "$code" -eq 0 ] && [ "$(field decide "$s")" = ahead ] && ok ||
    bad "slow tracker: exit $code, decide $(field decide "$s"): $(tail -1 "$D/slow/drive.err")"
awk -v c="$(field crosstrack_rms_m "$t")" -v g="$gait_cross" -v l="$(field latency_p50_s "$s")" \
    -v p="$(field poses_dropped "$t")" -v q="$(field poses_sent "$t")" \
    'BEGIN { exit !(c > 0 && c <= 2.5 * g && l > 0.14 && l < 0.17 && p / (p + q) > 0.25 && p / (p + q) < 0.35) }' &&
    ok || bad "slow tracker: cross-track $(field crosstrack_rms_m "$t") (clean $gait_cross), latency $(field latency_p50_s "$s")"

# the sanitized build drives the square too
if [ -n "${SWIM_SAN:-}" ]; then
    DRIVE=$SWIM_SAN pair san 10
    [ "$code" -eq 0 ] && ! grep -q "runtime error\|AddressSanitizer" "$D/san/drive.err" && ok ||
        bad "the sanitized drive: exit $code, $(grep -m1 'runtime error\|Sanitizer' "$D/san/drive.err")"
fi

# bad input: one line, exit 2, nothing written
timeout 30 "$SWIM" drive $SQ -s tracker.source=udp://127.0.0.1:9 -d "$D/bad1" >/dev/null 2>"$D/bad1.err"
[ $? -eq 2 ] && [ "$(wc -l <"$D/bad1.err")" -eq 1 ] && grep -q "\[link\] port: is not given" "$D/bad1.err" &&
    [ ! -e "$D/bad1" ] && ok || bad "no port: $(cat "$D/bad1.err")"
timeout 30 "$SWIM" drive $SQ -s link.port=/dev/null -s tracker.source=udp://localhost:9 -d "$D/bad2" \
    >/dev/null 2>"$D/bad2.err"
[ $? -eq 2 ] && grep -q "'localhost' is not an IPv4 address" "$D/bad2.err" && ok ||
    bad "a host name as the source: $(cat "$D/bad2.err")"
timeout 30 "$SWIM" drive $SQ -s link.port=/dev/null -s tracker.source=udp://127.0.0.1:9 -d "$D/bad3" \
    >/dev/null 2>"$D/bad3.err"
[ $? -eq 1 ] && grep -q "/dev/null: not a serial port" "$D/bad3.err" && [ ! -e "$D/bad3" ] && ok ||
    bad "not a serial port: $(cat "$D/bad3.err")"
printf 'keep me\n' >"$D/regular"
timeout 30 "$SWIM" tank $SQ -s controller.firmware="$ELF" --link "$D/regular" --tracker udp://127.0.0.1:9 \
    -d "$D/bad4" >/dev/null 2>"$D/bad4.err"
[ $? -eq 2 ] && grep -q "not a symlink" "$D/bad4.err" && [ "$(cat "$D/regular")" = "keep me" ] && ok ||
    bad "a tank over a regular file: $(cat "$D/bad4.err")"
timeout 30 "$SWIM" tank $SQ -s controller.firmware="$ELF" --link "$D/l" -d "$D/bad5" >/dev/null 2>"$D/bad5.err"
[ $? -eq 2 ] && grep -q "\-\-link PATH and --tracker udp://HOST:PORT are both needed" "$D/bad5.err" && ok ||
    bad "a tank without --tracker: $(cat "$D/bad5.err")"

echo "drive tests: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
