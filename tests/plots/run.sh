#!/bin/sh
# Every figure the commands write, rendered to PNG as a user sees it
# (rsvg-convert) and its marks counted by colour where they belong: the
# run's path against the course's legs with the waypoints reached, the
# current's arrows with their key in m/s, the current estimated against
# the true one, a heading that would run away wrapped, the result in the
# title; simulate's legend, the sweep's units, fit.svg's measured dots on
# top of the model, the campaign's columns, the fleet's panels; and the
# docs' figures (docs/img) byte for byte what their commands draw. The
# board's row is checked by tests/drive, where its program is built.
# Usage: tests/plots/run.sh path/to/swim path/to/png_count
set -u
SWIM=$1
PNG_COUNT=$2
. tests/cli/lib.sh
. tests/plots/lib.sh
export SWIM_CACHE_DIR="$T/cache"
has() { grep -qF -- "$2" "$1" && ok || bad "$1 lacks '$2'"; }
lacks() { grep -qF -- "$2" "$1" && bad "$1 has '$2'" || ok; }

# ---- a run in a vortex: course, water and the estimate -------------------
expect 0 "$SWIM" run scenarios/current_vortex.ini -d "$T/vortex"
P=$T/vortex/plot.svg
render "$P" && ok || bad "rsvg-convert: $(cat "$P.render.err")"
has "$P" "(mpc): completed, 4/4 waypoints in "
has "$P" ">0.02 m/s: the current<"
has "$P" ">course legs<"
has "$P" ">where each was reached<"
has "$P" ">current (mm/s)<"
# the path panel
mark "$P.png" 70 50 530 660 1f5fbf 500 "the path"
mark "$P.png" 70 50 530 660 b07cc6 40 "the course's legs"
mark "$P.png" 70 50 530 660 e08a00 40 "the waypoints"
mark "$P.png" 70 50 530 660 d6279a 60 "the waypoints reached"
mark "$P.png" 70 50 530 660 138a8a 150 "the current's arrows"
mark "$P.png" 70 50 530 660 c8322d 100 "the heading's arrows"
# the water row: true and estimated, both axes
mark "$P.png" 70 810 1070 960 138a8a 300 "the true current x"
mark "$P.png" 70 810 1070 960 2c7fb8 150 "the estimated current x"
mark "$P.png" 70 810 1070 960 e08a00 300 "the true current y"
mark "$P.png" 70 810 1070 960 a6611a 150 "the estimated current y"
# the right panels
mark "$P.png" 640 60 1070 190 c8322d 200 "the heading"
mark "$P.png" 640 375 1070 470 2a9d3a 150 "the cross-track"

# ---- still water with the PID: no water to draw, no arrows --------------
expect 0 "$SWIM" run scenarios/square.ini -s controller.kind=pid -d "$T/pid"
P=$T/pid/plot.svg
render "$P" && ok || bad "rsvg-convert: $(cat "$P.render.err")"
has "$P" 'height="770"'
lacks "$P" "m/s: the current"
no_mark "$P.png" 70 50 530 660 138a8a "arrows of a current that is not there"
has "$P" "(pid): completed, 4/4 waypoints"

# ---- two laps: the heading would run to 630 deg, so it is wrapped ---------
printf '[waypoints]\nwp = 0 1\nwp = -1 1\nwp = -1 0\nwp = 0 0\nwp = 0 1\nwp = -1 1\nwp = -1 0\nwp = 0 0\n[run]\nmax_time = 400\n' >"$T/laps.ini"
expect 0 "$SWIM" run "$T/laps.ini" -d "$T/laps"
P=$T/laps/plot.svg
render "$P" && ok || bad "rsvg-convert: $(cat "$P.render.err")"
has "$P" ">heading (deg, wrapped)<"
has "$P" ">1, 5<"   # a waypoint visited twice is numbered for both visits
mark "$P.png" 640 60 1070 190 c8322d 200 "the wrapped heading"
has "$T/vortex/plot.svg" ">heading (deg)<"
# wrapped, no tick beyond +-200 deg; unwrapped, cycles.csv keeps going on
awk '/<text/ && /text-anchor="end"/ { sub(/.*">/, ""); sub(/<.*/, ""); if ($0 + 0 > 200 || $0 + 0 < -200) bad = 1 }
     END { exit bad }' "$P" && ok || bad "a wrapped heading's ticks run beyond 200 deg"
awk -F, 'NR > 1 && $5 > 600 { big = 1 } END { exit !big }' "$T/laps/cycles.csv" && ok ||
    bad "cycles.csv's heading is not unwrapped"

# ---- simulate: every legend entry has its mark ---------------------------
expect 0 "$SWIM" simulate scenarios/paper_fig3.ini -s gait.cycles=2 -o "$T/t.csv" --svg "$T/t.svg"
render "$T/t.svg" && ok || bad "rsvg-convert: simulate"
mark "$T/t.svg.png" 400 690 420 710 222222 15 "simulate's legend: the end's dot"
mark "$T/t.svg.png" 330 690 350 710 2a9d3a 15 "simulate's legend: the start's dot"

# ---- the sweep's x axis has its unit --------------------------------------
expect 0 "$SWIM" sweep scenarios/paper_fig4.ini -s gait.cycles=4 -p gait.omega1 --from 4 --to 6 --steps 3 -o "$T/s.csv" --svg "$T/s.svg"
has "$T/s.svg" ">gait.omega1 (rad/s)<"
render "$T/s.svg" && ok || bad "rsvg-convert: sweep"
mark "$T/s.svg.png" 90 45 730 195 1f5fbf 100 "the sweep's first series"

# ---- fit.svg: the measured dots over the model's line ---------------------
expect 0 "$SWIM" fit scenarios/fit/fit.ini -d "$T/fit"
P=$T/fit/fit.svg
render "$P" && ok || bad "rsvg-convert: fit"
mark "$P.png" 0 0 2000 2000 555555 1500 "fit.svg's measured dots"
line_of() { grep -n -m1 -- "$2" "$1" | cut -d: -f1; }
first_fit=$(line_of "$P" 'polyline fill="none" stroke="#1f5fbf"')
first_dot=$(line_of "$P" 'fill="#555555"')
[ -n "$first_fit" ] && [ -n "$first_dot" ] && [ "$first_dot" -gt "$first_fit" ] && ok ||
    bad "fit.svg: the measured dots are not drawn over the model (lines $first_dot, $first_fit)"
lacks "$P" 'stroke="#555555" stroke-width="2.4"'

# ---- the campaign: each kind's column --------------------------------------
printf '[map]\npoints = 15\nh0_points = 6\n' >"$T/c.ini"
expect 0 "$SWIM" campaign "$T/c.ini" -n 8 --seed 3 -q -o "$T/c.csv" --svg "$T/c.svg"
render "$T/c.svg" && ok || bad "rsvg-convert: campaign"
for c in 1f5fbf 2a9d3a e08a00; do mark "$T/c.svg.png" 80 60 520 480 $c 12 "the campaign's column #$c"; done
has "$T/c.svg" ">a variant not completed (0)<"

# ---- a fleet: its paths and slots, its separations, its field ----------------
expect 0 "$SWIM" fleet scenarios/fleet_station.ini -s controller.max_time_ms=0 -d "$T/fleet"
P=$T/fleet/plot.svg
render "$P" && ok || bad "rsvg-convert: $(cat "$P.render.err")"
has "$P" "4 robots, completed in "
has "$P" ">1 square<"
for hue in 1f5fbf e08a00 2a9d3a d6279a; do # the tank: each robot's path
    mark "$P.png" 60 90 620 580 "$hue" 150 "robot #$hue's path"
done
mark "$P.png" 60 90 620 580 b07cc6 100 "the slots and the reference's path"
mark "$P.png" 690 90 1070 270 1f5fbf 150 "the least separation over time"
mark "$P.png" 690 90 1070 270 2a9d3a 60 "the separation kept"
mark "$P.png" 690 90 1070 270 d62728 60 "the contact line"
mark "$P.png" 690 370 1070 580 e08a00 100 "the estimated field's arrows"
mark "$P.png" 690 370 1070 580 bbbbbb 100 "the true field's arrows"

# ---- the docs' figures are what these commands draw (NLopt's budget off) ----
cmp -s "$P" docs/img/fleet-station.svg && ok ||
    bad "docs/img/fleet-station.svg is not what swim fleet scenarios/fleet_station.ini -s controller.max_time_ms=0 draws: copy $P there"
expect 0 "$SWIM" run scenarios/square.ini -s controller.max_time_ms=0 -d "$T/square"
cmp -s "$T/square/plot.svg" docs/img/square-mpc.svg && ok ||
    bad "docs/img/square-mpc.svg is not what swim run scenarios/square.ini -s controller.max_time_ms=0 draws: copy $T/square/plot.svg there"

echo "plots: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
