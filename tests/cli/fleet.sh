#!/bin/sh
# swim fleet through its command line: the station course's outputs and
# figures (its targets: no contact, separation kept, station error under
# 3 cm, the field within 3 mm/s of the shear), the same run twice alike,
# a contact counted and stop_on_contact ending the run, and bad fleets
# refused with one line naming file:line, section and key, nothing
# written. With "quick" (the sanitized build): the outputs and the
# refusals on a short course only.
# Usage: tests/cli/fleet.sh path/to/swim [quick]
set -u
SWIM=$1
QUICK=${2:-}
. tests/cli/lib.sh
export SWIM_CACHE_DIR=${SWIM_CACHE_DIR:-build/cache}
. scripts/json-field.sh

# ---- a course, its outputs ----------------------------------------------------
if [ -z "$QUICK" ]; then
    COURSE=scenarios/fleet_station.ini
    set --
else # two robots, 40 s
    COURSE=$T/pair.ini
    cat >"$COURSE" <<'INI'
[robot]
preset = paper
[fleet]
robot = -0.2 0 0
robot = 0.2 0 0
field_memory = 20
[formation pair]
slot = -0.2 0
slot = 0.2 0
[waypoints]
wp = 0 0.6 pair hold=10
[disturbance]
current_x = 0.01
current_gradient = 0 0.01 0 0
[run]
max_time = 200
INI
fi
expect 0 "$SWIM" fleet "$COURSE" -s controller.max_time_ms=0 -d "$T/f"
S="$T/f/summary.json"
n=$(json_field robots_n "$S")
grep -q "^$COURSE: completed, $n robots in [0-9.]* s; least separation [0-9.]* mm (kept 0.24 m), 0 contacts; formation error RMS [0-9.]* mm, station [0-9.]* mm; current field RMS [0-9.]* mm/s; outputs in $T/f$" "$T/out" &&
    ok || bad "the fleet's line: $(cat "$T/out")"
for k in $(seq 1 "$n"); do
    for f in cycles.csv trajectory.csv summary.json plot.svg; do
        [ -s "$T/f/robot$k/$f" ] || { bad "robot $k has no $f"; continue; }
        ok
    done
done
[ "$(ls "$T/f/robot$((n + 1))" 2>/dev/null)" = "" ] && ok || bad "a robot too many"
for f in summary.json current_field.csv plot.svg; do [ -s "$T/f/$f" ] && ok || bad "no $f"; done
awk -v c="$(json_field completed "$S")" -v k="$(json_field contacts "$S")" -v m="$(json_field min_separation_m "$S")" \
    -v s="$(json_field station_error_rms_m "$S")" -v fe="$(json_field formation_error_rms_m "$S")" \
    -v w="$(json_field current_field_rms_m_s "$S")" -v sep="$(json_field separation_m "$S")" \
    -v quick="$QUICK" 'BEGIN { exit !(c == "true" && k == 0 && m >= sep &&
        (quick != "" || (s < 0.03 && fe < 0.05 && w < 0.003))) }' &&
    ok || bad "the targets: $(tr -d '\n\t' <"$S" | cut -c1-600)"
# the field's grid: its columns, finite numbers, a standard deviation
head -1 "$T/f/current_field.csv" | grep -qx "x_m,y_m,vx_m_s,vy_m_s,true_vx_m_s,true_vy_m_s,sigma_m_s" &&
    awk -F, 'NR > 1 { rows++; for (i = 1; i <= 7; i++) if ($i !~ /^-?[0-9]/) bad = 1; if (!($7 > 0)) bad = 1 }
        END { exit bad || rows < 10 }' "$T/f/current_field.csv" && ok || bad "current_field.csv"
# each robot's summary says how it ended
grep -q '"stop_reason":[[:space:]]*"completed"' "$T/f/robot1/summary.json" && ok ||
    bad "robot 1's summary: $(grep stop_reason "$T/f/robot1/summary.json")"
# the same run again: the same fleet, to the bit (but its wall time)
expect 0 "$SWIM" fleet "$COURSE" -s controller.max_time_ms=0 -d "$T/g"
for f in summary.json robot1/summary.json; do
    # what the machine measures is masked
    mask='/wall_s\|solve_us\|max_rss\|"version"/d'
    sed "$mask" "$T/g/$f" >"$T/g.cmp"
    if sed "$mask" "$T/f/$f" | cmp -s - "$T/g.cmp"; then
        ok
    else
        bad "two runs of one fleet differ in $f"
    fi
done

# ---- the fleet's field shared, and a step of the water -----------------------------
if [ -z "$QUICK" ]; then
    # each robot took the fleet's current where its own was far less sure
    for k in 1 2 3 4; do
        [ "$(json_field current_shared "$T/f/robot$k/summary.json")" -gt 0 ] 2>/dev/null && ok ||
            bad "robot $k never took the fleet's current"
    done
    # the water steps at 40 s: each robot sees it once, and the field
    # forgets the old water once most of the fleet saw it (when it did not,
    # it shared the old water back to robots that had seen the new: 9 to 17
    # detections each, the field 11 mm/s off)
    expect 0 "$SWIM" fleet scenarios/fleet_station.ini -s controller.max_time_ms=0 \
        -s "disturbance.current_change=40 0.02 0.01" -d "$T/step"
    for k in 1 2 3 4; do
        [ "$(json_field current_changes "$T/step/robot$k/summary.json")" -le 2 ] 2>/dev/null && ok ||
            bad "the step: robot $k saw $(json_field current_changes "$T/step/robot$k/summary.json") changes"
    done
    awk -v w="$(json_field current_field_rms_m_s "$T/step/summary.json")" \
        -v s="$(json_field station_error_rms_m "$T/step/summary.json")" 'BEGIN { exit !(w < 0.003 && s < 0.03) }' &&
        ok || bad "the step: field $(json_field current_field_rms_m_s "$T/step/summary.json"), station $(json_field station_error_rms_m "$T/step/summary.json")"
fi

# ---- an unequal fleet: robot 2's plant has less lift; its first cycle (decided
# before any robot has moved) differs from the equal fleet's, robot 1's does not
if [ -z "$QUICK" ]; then
    expect 0 "$SWIM" fleet scenarios/fleet_station.ini -s controller.max_time_ms=0 \
        -s "fleet.plant=2 lift_coeff 0.9" -d "$T/unequal"
    first() { sed -n 2p "$1" | cut -d, -f3,4; }
    [ "$(first "$T/unequal/robot1/cycles.csv")" = "$(first "$T/f/robot1/cycles.csv")" ] &&
        [ "$(first "$T/unequal/robot2/cycles.csv")" != "$(first "$T/f/robot2/cycles.csv")" ] && ok ||
        bad "an unequal fleet: robot 1 $(first "$T/unequal/robot1/cycles.csv"), robot 2 $(first "$T/unequal/robot2/cycles.csv")"
fi

# ---- a contact: two robots swum open loop into each other ----------------------
cat >"$T/crash.ini" <<'INI'
[robot]
preset = paper
[fleet]
robot = -0.5 0 -90
robot = 0.5 0 90
separation = 0.3
[formation pair]
slot = -0.5 0
slot = 0.5 0
[waypoints]
wp = 0 1 pair
[controller]
kind = open
[run]
max_time = 60
INI
expect 3 "$SWIM" fleet "$T/crash.ini" -d "$T/crash"
awk -v k="$(json_field contacts "$T/crash/summary.json")" -v m="$(json_field min_separation_m "$T/crash/summary.json")" \
    'BEGIN { exit !(k == 1 && m < 0.16) }' && ok ||
    bad "the crash: contacts $(json_field contacts "$T/crash/summary.json"), least $(json_field min_separation_m "$T/crash/summary.json")"
expect 3 "$SWIM" fleet "$T/crash.ini" -s fleet.stop_on_contact=true -d "$T/stop"
grep -q "(stopped on contact)" "$T/out" &&
    grep -q '"stopped_on_contact":[[:space:]]*true' "$T/stop/summary.json" &&
    grep -q '"stop_reason":[[:space:]]*"fleet_stopped"' "$T/stop/robot1/summary.json" &&
    awk -v a="$(json_field time_s "$T/stop/summary.json")" -v b="$(json_field time_s "$T/crash/summary.json")" \
        'BEGIN { exit !(a < b - 10) }' && ok || bad "stop_on_contact: $(cat "$T/out")"

# ---- refused: one line, file:line, section and key; nothing written --------------
# refuse NAME 'TEXT' SED: the course edited by SED refused with TEXT
refuse() {
    name=$1 text=$2
    shift 2
    sed "$@" scenarios/fleet_station.ini >"$T/$name.ini"
    expect 2 "$SWIM" fleet "$T/$name.ini" -d "$T/$name-out"
    one_line_error "$text"
    [ ! -e "$T/$name-out" ] && ok || bad "$name: wrote $T/$name-out"
}
refuse robot2 "$T/robot2.ini:8: [fleet] robot: '-0.25 -0.25' is not 'x y theta_deg'" \
    -e 's/^robot = -0.25 -0.25 0$/robot = -0.25 -0.25/'
refuse close "$T/close.ini:10: [fleet] robot: robots 2 and 3 start 0.0707 m apart" \
    -e 's/^robot = -0.25 0.25 0$/robot = 0.2 -0.2 0/'
refuse slots "$T/slots.ini:14: [formation square] slot: 3 slots for 4 robots" -e '/^slot = 0.25 0.25$/d'
refuse unknown "$T/unknown.ini:20: [waypoints] wp: no [formation diamond] (known: square)" \
    -e 's/^wp = 0 1 square hold=60$/wp = 0 1 diamond hold=60/'
refuse first "$T/first.ini:20: [waypoints] wp: the first waypoint names the fleet's formation" \
    -e 's/^wp = 0 1 square hold=60$/wp = 0 1/'
refuse hold "$T/hold.ini:20: [waypoints] wp: hold=soon is not a time" \
    -e 's/^wp = 0 1 square hold=60$/wp = 0 1 square hold=soon/'
refuse key "$T/key.ini:8: [fleet] robots: unknown key" -e 's/^robot = -0.25 -0.25 0$/robots = -0.25 -0.25 0/'
refuse fkey "$T/fkey.ini:16: [formation square] spot: unknown key (known: slot)" \
    -e 's/^slot = -0.25 0.25$/spot = -0.25 0.25/'
refuse sep "[fleet] separation: 0.1 m is under two [robot] radius (0.16 m)" \
    -e 's/^\[fleet\]$/[fleet]\nseparation = 0.1/'
refuse pidx "$T/pidx.ini:8: [fleet] plant: names robot 7 of 4" \
    -e 's/^\[fleet\]$/[fleet]\nplant = 7 mass 1.2/'
refuse pkey "$T/pkey.ini:8: [fleet] plant (robot 2): [plant] heft: unknown key" \
    -e 's/^\[fleet\]$/[fleet]\nplant = 2 heft 1.2/'
refuse pval "$T/pval.ini:8: [fleet] plant (robot 1): [plant] mass: -1 is out of range" \
    -e 's/^\[fleet\]$/[fleet]\nplant = 1 mass -1/'
# a fleet's file is not a single robot's course
expect 2 "$SWIM" run scenarios/fleet_station.ini -d "$T/single"
one_line_error "scenarios/fleet_station.ini: a fleet's scenario ([fleet] robots, a waypoint's formation or hold) is swum by swim fleet"
# an existing output is left as it was by a refusal
mkdir -p "$T/keep" && echo old >"$T/keep/summary.json"
expect 2 "$SWIM" fleet "$T/robot2.ini" -d "$T/keep"
[ "$(cat "$T/keep/summary.json")" = old ] && [ "$(ls "$T/keep")" = summary.json ] && ok ||
    bad "a refusal changed an existing output"

echo "fleet tests ($SWIM${QUICK:+, quick}): $passed passed, $failed failed"
[ "$failed" -eq 0 ]
