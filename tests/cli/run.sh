#!/bin/sh
# Command-line contract of bin/swim: exit codes, one-line errors that name
# file:line and key, outputs written whole or not at all, CSV columns.
# Usage: tests/cli/run.sh path/to/swim
set -u
SWIM=$1
. tests/cli/lib.sh

# json_num KEY FILE: the number of "KEY": in a summary
json_num() { sed -n "s/^[[:space:]]*\"$1\":[[:space:]]*\([-0-9.eE+]*\),*$/\1/p" "$2"; }

expect 0 "$SWIM" --help
expect 2 "$SWIM"
expect 2 "$SWIM" fly
one_line_error "unknown command 'fly'"
expect 0 "$SWIM" simulate --help
grep -q "usage: swim simulate" "$T/out" && ok || bad "simulate --help text"
expect 0 "$SWIM" sweep --help

# A good run: the documented columns, one row per sample and the final time.
expect 0 "$SWIM" simulate scenarios/paper_fig3.ini -s gait.cycles=2 -o "$T/t.csv" --svg "$T/t.svg"
[ "$(head -1 "$T/t.csv")" = "t,x,y,theta,theta_dot,phi,phi_dot,vx,vy,open_flap" ] && ok || bad "CSV header"
# 2 cycles at 5 rad/s = 2.513 s: samples 0, 0.01, ..., 2.51 and the final row
[ "$(wc -l <"$T/t.csv")" -eq 254 ] && ok || bad "CSV rows: $(wc -l <"$T/t.csv")"
tail -1 "$T/t.csv" | grep -q '^2.513274123,' && ok || bad "last row is the final time"
head -c 5 "$T/t.svg" | grep -q '<?xml' && tail -1 "$T/t.svg" | grep -q '</svg>' && ok || bad "SVG"
ls "$T" | grep -q tmp && bad "temporary files left behind" || ok

# The non-dimensional form gives the same final row.
expect 0 "$SWIM" simulate scenarios/paper_fig3.ini -s gait.cycles=2 -s sim.form=nondimensional -o "$T/n.csv"
if paste -d, "$T/t.csv" "$T/n.csv" | tail -1 | awk -F, '{for (i = 1; i < 10; i++) if ((d = $i - $(i + 10)) > 1e-7 || d < -1e-7) exit 1}'
then ok; else bad "forms disagree"; fi

# The other integrator gives the same final row too.
expect 0 "$SWIM" simulate scenarios/paper_fig3.ini -s gait.cycles=2 -s sim.integrator=dopri5 -o "$T/d.csv"
grep -q '^integrator dopri5: [0-9]* steps' "$T/err" && ok || bad "the summary names the integrator"
if paste -d, "$T/t.csv" "$T/d.csv" | tail -1 | awk -F, '{for (i = 1; i < 10; i++) if ((d = $i - $(i + 10)) > 1e-6 || d < -1e-6) exit 1}'
then ok; else bad "integrators disagree"; fi
printf '[sim]\nintegrator = rk4\n' >"$T/int.ini"
expect 2 "$SWIM" simulate "$T/int.ini"
one_line_error "int.ini:2: [sim] integrator: 'rk4' is not rk8pd or dopri5"

# Bad input: exit 2, one line naming file:line and key, nothing written,
# an existing output left as it was.
printf '[robot]\nmass = -1\n' >"$T/bad.ini"
echo keep >"$T/keep.csv"
expect 2 "$SWIM" simulate "$T/bad.ini" -o "$T/keep.csv" --svg "$T/no.svg"
one_line_error "bad.ini:2: [robot] mass: -1 is out of range"
[ "$(cat "$T/keep.csv")" = keep ] && [ ! -e "$T/no.svg" ] && ok || bad "output touched on bad input"
printf '[robot]\nmass = nan\n' >"$T/nan.ini"
expect 2 "$SWIM" simulate "$T/nan.ini" -o "$T/x.csv"
one_line_error "nan.ini:2: [robot] mass: 'nan' is not a finite decimal number"
printf '[robot]\nmass = 1\n[wind]\nspeed = 3\n' >"$T/sec.ini"
expect 2 "$SWIM" simulate "$T/sec.ini"
one_line_error "sec.ini:4: [wind]: unknown section"
expect 2 "$SWIM" simulate scenarios/paper_fig3.ini -s robot.mas=1
one_line_error "-s robot.mas: [robot] mas: unknown key (did you mean mass?)"
# a typo is named with the key, section, command or name it most likely was
expect 2 "$SWIM" run scenarios/square.ini -s waypoints.aceptance_radius=0.1
one_line_error "unknown key (did you mean acceptance_radius?)"
expect 2 "$SWIM" run scenarios/square.ini -s waypiont.wp=1
one_line_error "[waypiont]: unknown section (did you mean waypoints?)"
expect 2 "$SWIM" rnu scenarios/square.ini
one_line_error "unknown command 'rnu' (did you mean run?)"
expect 2 "$SWIM" run scenarios/square.ini -s controller.kind=mcp
one_line_error "'mcp' is not open, pid, mpc, table or firmware (did you mean mpc?)"
# too far from every key to guess: the keys only
expect 2 "$SWIM" simulate scenarios/paper_fig3.ini -s robot.frobnicate=1
one_line_error "[robot] frobnicate: unknown key (known:"
# water faster than the robot, a course too long for max_time: said
# before the swim, with the unit most likely mistaken
"$SWIM" run scenarios/square.ini -s disturbance.current_x=2 -s run.max_time=30 -d "$T/fast" \
    2>"$T/fast.err" >/dev/null
grep -q "warning: \[disturbance\] a current of 2 m/s is 34.6 times the robot's top speed, 0.0579 m/s: no course against it can be swum (the current is in m/s: 2 cm/s is 0.02)" "$T/fast.err" &&
    ok || bad "no warning of a current beyond the robot: $(head -2 "$T/fast.err")"
"$SWIM" run scenarios/square.ini -s "waypoints.wp=1000 0" -s run.max_time=30 -d "$T/far" \
    2>"$T/far.err" >/dev/null
grep -q "warning: \[waypoints\] the course is 1000 m long: even at its top speed (0.0579 m/s) the robot needs 1.646e+04 s, over \[run\] max_time (30 s); wp are in m" "$T/far.err" &&
    ok || bad "no warning of a course beyond max_time: $(head -2 "$T/far.err")"
"$SWIM" run scenarios/square.ini -d "$T/calm" 2>"$T/calm.err" >/dev/null
! grep -q "top speed" "$T/calm.err" && ok || bad "a course within reach warned: $(cat "$T/calm.err")"
# -s section.key value, without "=": named, with the word to write
expect 2 "$SWIM" run scenarios/square.ini -s controller.kind pid
one_line_error "-s controller.kind pid: an override is one word, section.key=value: write -s controller.kind=pid"
expect 2 "$SWIM" run -s controller.kind scenarios/square.ini
one_line_error "-s controller.kind: no '=': an override is section.key=value"
# an option another command has: the one this command has instead
expect 2 "$SWIM" run scenarios/square.ini -o "$T/run.csv"
one_line_error "bad option '-o': swim run writes its outputs into a folder, -d DIR"
[ ! -e "$T/run.csv" ] && ok || bad "run -o wrote a file"
expect 2 "$SWIM" simulate scenarios/paper_fig3.ini -d "$T/simdir"
one_line_error "bad option '-d': swim simulate writes one file, -o FILE"
expect 2 "$SWIM" simulate scenarios/paper_fig3.ini -s gait.omega1=9
one_line_error "[gait] omega1: servo rate"
expect 2 "$SWIM" simulate "$T/missing.ini"
one_line_error "missing.ini: cannot open"
expect 2 "$SWIM" simulate scenarios/paper_fig3.ini --frobnicate
one_line_error "bad option '--frobnicate'"
expect 2 "$SWIM" simulate
expect 2 "$SWIM" simulate scenarios/paper_fig3.ini -o "$T/no/such/dir/t.csv"
one_line_error "cannot create"

# Sweep: forward speed grows with the inertia ratio (Fig. 4a).
expect 0 "$SWIM" sweep scenarios/paper_fig4.ini -s gait.cycles=4 -p robot.inertia_ratio --from 0.4 --to 1 --steps 3 -o "$T/s.csv" --svg "$T/s.svg"
[ "$(head -1 "$T/s.csv")" = "value,mean_forward_speed,max_forward_speed,theta_amplitude,heading_change_per_cycle,period" ] && ok || bad "sweep header"
[ "$(wc -l <"$T/s.csv")" -eq 4 ] && ok || bad "sweep rows"
awk -F, 'NR > 2 && $2 <= prev { exit 1 } NR > 1 { prev = $2 }' "$T/s.csv" && ok || bad "speed should grow with I"
expect 2 "$SWIM" sweep scenarios/paper_fig4.ini -p robot.inertia_ratio --from 0.5 --to 1.5 --steps 3 -o "$T/s2.csv"
one_line_error "-s robot.inertia_ratio: [robot] inertia_ratio: 1.5 is out of range"
[ ! -e "$T/s2.csv" ] && ok || bad "sweep wrote output on bad input"
expect 2 "$SWIM" sweep scenarios/paper_fig4.ini -p robot.mass --from 1 --to 2
one_line_error "--steps needs a whole number"
expect 2 "$SWIM" sweep scenarios/paper_fig4.ini -p robot.mass --from 1 --to 2 --steps 2 -s gait.cycles=1
one_line_error "the gait needs at least 2 cycles"

# Identify: a small map, loaded back for validation; refused under other
# parameters and when edited; no half map on bad input.
expect 0 "$SWIM" identify scenarios/paper_fig3.ini -s map.points=6 -s map.h0_points=4 -o "$T/map.csv"
head -1 "$T/map.csv" | grep -q '^# swimctl cycle-averaged map' && ok || bad "map header"
grep -q '^omega1,omega2,period,dtheta,dforward,dlateral,speed,' "$T/map.csv" && ok || bad "map columns"
[ "$(grep -vc '^#' "$T/map.csv")" -eq 37 ] && ok || bad "map rows"
expect 0 "$SWIM" identify scenarios/paper_fig3.ini -s map.points=6 -s map.h0_points=4 --map "$T/map.csv" --validate --cycles 12
grep -q '^jumps,map,10,' "$T/out" && grep -q '^jumps,steady,10,' "$T/out" && ok || bad "validation table"
expect 2 "$SWIM" identify scenarios/paper_fig3.ini -s robot.mass=2 --map "$T/map.csv" --validate
one_line_error "map.csv:2: the map was made with robot.mass = 1.03 but the scenario has 2"
sed 's/^1,1,/1,1.5,/' "$T/map.csv" >"$T/edited.csv"
expect 2 "$SWIM" identify scenarios/paper_fig3.ini --map "$T/edited.csv" --validate
one_line_error "checksum mismatch"
expect 2 "$SWIM" identify scenarios/paper_fig3.ini -s map.points=2 -o "$T/map2.csv"
one_line_error "-s map.points: [map] points"
[ ! -e "$T/map2.csv" ] && ok || bad "identify wrote a map on bad input"
expect 2 "$SWIM" identify scenarios/paper_fig3.ini
one_line_error "-o map.csv is required"

# Run: a closed loop on a small map, every output, the summary's keys; the
# map is cached under a hash of the parameters (here in $T/cache).
export SWIM_CACHE_DIR="$T/cache"
printf '[waypoints]\nwp = 0 0.3\n[map]\npoints = 8\nh0_points = 4\n[run]\nmax_time = 40\n' >"$T/short.ini"
expect 0 "$SWIM" run "$T/short.ini" -d "$T/run"
for f in trajectory.csv cycles.csv summary.json plot.svg; do [ -s "$T/run/$f" ] && ok || bad "run wrote no $f"; done
# the plot an engineer wants: heading error and cross-track against time, a legend for every mark
for label in '>heading error: reference - heading<' '>cross-track (mm)<' '>start<' '>end<' '>cycle-mean heading<' \
    '>waypoint (circle: acceptance radius)<'; do
    grep -q "$label" "$T/run/plot.svg" && ok || bad "plot.svg lacks $label"
done
[ "$(head -1 "$T/run/cycles.csv")" = "k,t_s,x_m,y_m,heading_true_deg,heading_meas_deg,heading_ref_deg,heading_err_deg,cross_track_m,omega1_rad_s,omega2_rad_s,wp_index,solve_us,status,est_current_x_m_s,est_current_y_m_s,est_turn_scale,est_turn_offset_deg,est_speed_scale,est_heading_bias_deg,x_meas_m,y_meas_m,current_x_m_s,current_y_m_s" ] && ok || bad "cycles header"
# one angle convention: degrees, ref - meas is the error as it looks, errors within +-180
awk -F, 'NR > 1 { d = $7 - $6; e = $8; if (d > 180 || d < -180 || e > 180 || e < -180) bad = 1
        if (($7 - $5) - e > 1e-6 || ($7 - $5) - e < -1e-6) bad = 1 } END { exit bad }' "$T/run/cycles.csv" &&
    ok || bad "cycles.csv: the headings are not on one branch in degrees"
for key in heading_error_rms_deg heading_error_max_deg crosstrack_rms_m waypoints_reached waypoints_total completed stop_reason time_s cycles nominal_time_s lower_bound_time_s solve_us_median solve_us_max fallbacks rescued nlopt_results estimate current_x turn_scale speed_scale sigma updates; do
    grep -q "\"$key\":" "$T/run/summary.json" && ok || bad "summary has no $key"
done
# a kind that does not solve reports no solve times, no NLopt and no estimate
expect 0 "$SWIM" run "$T/short.ini" -s controller.kind=pid -d "$T/runpid"
for key in solve_us_median solve_us_max fallbacks nlopt_results estimate algorithm; do
    grep -q "\"$key\":" "$T/runpid/summary.json" && bad "a pid summary has $key" || ok
done
grep -q '"plant":[[:space:]]*"model"' "$T/runpid/summary.json" && ok || bad "summary names no plant"
grep -q 'solve median' "$T/err" && bad "the pid run's line speaks of solve times" || ok
grep -q '"completed":[[:space:]]*true' "$T/run/summary.json" && ok || bad "short run not completed"
grep -q '"stop_reason":[[:space:]]*"completed"' "$T/run/summary.json" && ok || bad "short run's stop_reason"
grep -q ': completed, 1/1 waypoints' "$T/err" && ok || bad "stderr names the stop reason"
# every cycle has the estimator's six columns, filled; empty without it
awk -F, 'NR > 1 && (NF != 24 || $15 == "") {exit 1}' "$T/run/cycles.csv" && ok || bad "estimate columns"
expect 0 "$SWIM" run "$T/short.ini" -s estimator.enabled=false -d "$T/runnoest"
awk -F, 'NR > 1 && (NF != 24 || $15 != "" || $20 != "") {exit 1}' "$T/runnoest/cycles.csv" && ok || bad "estimate columns without the estimator"
grep -q '"estimate"' "$T/runnoest/summary.json" && bad "summary has an estimate without the estimator" || ok
[ "$(ls "$T/cache" | grep -c '^map-.*\.csv$')" -eq 1 ] && ok || bad "map not cached"
expect 0 "$SWIM" run "$T/short.ini" -d "$T/run2"
grep -q identifying "$T/err" && bad "second run identified the map again" || ok
# a run that hits max_time stops, says so and exits 3
expect 3 "$SWIM" run "$T/short.ini" -s run.max_time=3 -d "$T/run3"
grep -q '"completed":[[:space:]]*false' "$T/run3/summary.json" && ok || bad "max_time run claims completion"
grep -q '"stop_reason":[[:space:]]*"max_time"' "$T/run3/summary.json" && ok || bad "max_time run's stop_reason"
one_line_error ": max_time: [run] max_time 3 s reached, 0/1 waypoints"
# against a current faster than the robot: no progress, said early, exit 3
expect 3 "$SWIM" run "$T/short.ini" -s disturbance.current_y=-0.08 -s run.progress_window=20 -d "$T/runswept"
grep -q '"stop_reason":[[:space:]]*"no_progress"' "$T/runswept/summary.json" && ok || bad "swept run's stop_reason"
# two lines: the warning before the swim, the stop after it
[ "$(wc -l <"$T/err")" -eq 2 ] && grep -q "a current of 0.08 m/s is 1.38 times the robot's top speed" "$T/err" &&
    grep -q ": no_progress: " "$T/err" && ok || { bad "swept run's lines:"; cat "$T/err" >&2; }
awk -F, 'END {if ($2 > 25) exit 1}' "$T/runswept/cycles.csv" && ok || bad "no_progress said late"
# a following current and a faster plant beat the nominal time, never the
# lower bound
printf '[waypoints]\nwp = 0 1\n[map]\npoints = 8\nh0_points = 4\n[plant]\ndrag_coeff = 0.6\nlift_coeff = 1.6\n[disturbance]\ncurrent_y = 0.03\n[run]\nmax_time = 40\n' >"$T/fast.ini"
for kind in mpc pid; do
    expect 0 "$SWIM" run "$T/fast.ini" -s controller.kind=$kind -d "$T/fast"
    t=$(json_num time_s "$T/fast/summary.json"); lb=$(json_num lower_bound_time_s "$T/fast/summary.json")
    nom=$(json_num nominal_time_s "$T/fast/summary.json")
    awk -v t="$t" -v lb="$lb" -v n="$nom" 'BEGIN {exit !(lb > 0 && lb <= t && t < 0.7 * n)}' && ok ||
        bad "$kind: time $t, lower bound $lb, nominal $nom"
done
# the model failing inside a run: a clear line, exit 1, outputs kept, the
# summary incomplete with the error
expect 1 "$SWIM" run "$T/short.ini" -s sim.max_steps=8 -d "$T/runfail"
one_line_error "the model failed at t = "
grep -q '"completed":[[:space:]]*false' "$T/runfail/summary.json" && grep -q '"error":' "$T/runfail/summary.json" && ok || bad "failed run summary"
[ "$(wc -l <"$T/runfail/trajectory.csv")" -gt 2 ] && ok || bad "failed run lost its trajectory"
expect 1 "$SWIM" simulate scenarios/paper_fig3.ini -s sim.max_steps=8 -o "$T/simfail.csv"
one_line_error "integration failed at t = "
[ ! -e "$T/simfail.csv" ] && ok || bad "failed simulate left a CSV"
# a [plan] instead of waypoints: its steps in the summary and the line
printf '[plan]\nstep = forward 2\nstep = turn 90\n[map]\npoints = 8\nh0_points = 4\n' >"$T/plan.ini"
expect 0 "$SWIM" run "$T/plan.ini" -d "$T/plan"
grep -q '"plan_steps_done":[[:space:]]*2' "$T/plan/summary.json" && ok || bad "plan steps in the summary"
one_line_error "2/2 plan steps in"
grep -q "outputs in $T/plan" "$T/err" && ok || bad "plan run line cut short"
printf '[waypoints]\nlookahead = 0.3\n' >"$T/nowp.ini"
expect 2 "$SWIM" run "$T/nowp.ini" -d "$T/run4"
one_line_error "[waypoints] needs at least one 'wp = x y' line"
[ ! -e "$T/run4" ] && ok || bad "run made outputs on bad input"
# [faults] under another kind: the run goes on, and says they were not used
expect 0 "$SWIM" run "$T/plan.ini" -s faults.board_reset_at=3 -d "$T/plan-faults"
grep -q "^swim run: warning: \[faults\] and link_corruption act on the board in the loop only (kind = firmware); kind = mpc swims without them$" "$T/err" &&
    ok || bad "faults under kind = mpc not said unused: $(head -1 "$T/err")"
expect 2 "$SWIM" run "$T/short.ini" -s controller.kind=lqr -d "$T/run5"
one_line_error "-s controller.kind: [controller] kind: 'lqr' is not open, pid, mpc, table or firmware"
expect 2 "$SWIM" run "$T/short.ini" -s controller.kind=firmware -d "$T/run5"
one_line_error "[controller] kind = firmware needs firmware = path/to/program.elf"
printf 'not a program\n' >"$T/fake.elf"
expect 2 "$SWIM" run "$T/short.ini" -s controller.kind=firmware -s controller.firmware="$T/fake.elf" -d "$T/run5"
one_line_error "fake.elf: not an ELF file"
[ ! -e "$T/run5" ] && ok || bad "run made outputs for a bad firmware"
expect 2 "$SWIM" run "$T/short.ini" -s plant.mass=1.2 -s robot.mass=1.2 --map "$T/map.csv" -d "$T/run6"
one_line_error "the map was made with robot.mass = 1.03 but the scenario has 1.2"

# Export: the table for the firmware, its CSV twin, and kind = table
# against the MPC on the square (heading error RMS within 1.25x).
printf '[map]\npoints = 15\nh0_points = 6\n' >"$T/fw.ini"
expect 0 "$SWIM" identify "$T/fw.ini" -o "$T/fwmap.csv"
expect 0 "$SWIM" export "$T/fw.ini" --map "$T/fwmap.csv" -o "$T/tab.h"
grep -q '^#define SWIM_TABLE_N 33$' "$T/tab.h" && grep -q '^#define SWIM_TABLE_M 9$' "$T/tab.h" && ok || bad "table header"
grep -q '^heading_error,asymmetry,omega1,omega2,omega1_q15,omega2_q15$' "$T/tab.csv" && ok || bad "table csv"
cc -std=c99 -Wall -Wextra -Werror -pedantic -Ifirmware -I"$T" -fsyntax-only -x c - <<EOC && ok || bad "the header does not compile as C99"
#include "tab.h"
static const swim_fw_table_q15 t = SWIM_TABLE_INIT;
int main(void) { return t.n == 33 ? 0 : 1; }
EOC
for kind in mpc table; do
    expect 0 "$SWIM" run scenarios/square.ini --map "$T/fwmap.csv" -s map.points=15 -s map.h0_points=6 \
        -s controller.kind=$kind -s controller.table="$T/tab.h" -d "$T/sq-$kind"
done
rms() { sed -n 's/.*"heading_error_rms_deg":[[:space:]]*\([^,]*\),*/\1/p' "$1"; }
grep -q '"waypoints_reached":[[:space:]]*4' "$T/sq-table/summary.json" && ok || bad "table missed waypoints"
# both figures must be there (and positive): empty ones would compare 0 <= 0
awk -v t="$(rms "$T/sq-table/summary.json")" -v m="$(rms "$T/sq-mpc/summary.json")" \
    'BEGIN { exit !(t + 0 > 0 && m + 0 > 0 && t <= 1.25 * m) }' && ok || bad "table heading error above 1.25x the MPC's (or missing)"
expect 0 "$SWIM" run scenarios/hold.ini --map "$T/fwmap.csv" -s controller.kind=table -s controller.table="$T/tab.csv" -d "$T/hold-csv"
# the product loads its own float table, both files of it
expect 0 "$SWIM" export "$T/fw.ini" --map "$T/fwmap.csv" --type float -o "$T/tabf.h"
for f in tabf.h tabf.csv; do
    expect 0 "$SWIM" run scenarios/hold.ini --map "$T/fwmap.csv" -s controller.kind=table -s controller.table="$T/$f" -d "$T/hold-float"
done
expect 2 "$SWIM" export "$T/fw.ini" -s robot.mass=2 --map "$T/fwmap.csv" -o "$T/tab2.h"
one_line_error "the map was made with robot.mass = 1.03 but the scenario has 2"
[ ! -e "$T/tab2.h" ] && ok || bad "export wrote a table on bad input"
expect 2 "$SWIM" export "$T/fw.ini" --map "$T/fwmap.csv" -o "$T/tab3.h" --asymmetries 4
one_line_error "--asymmetries needs 1 or 2^k + 1"
expect 2 "$SWIM" export "$T/fw.ini" --map "$T/fwmap.csv" -o "$T/tab.txt"
one_line_error "-o needs a header name ending in .h"
expect 2 "$SWIM" run scenarios/hold.ini --map "$T/fwmap.csv" -s controller.kind=table -d "$T/x"
one_line_error "kind = table needs table = path/to/swim_table.h"
expect 2 "$SWIM" run scenarios/hold.ini --map "$T/fwmap.csv" -s robot.mass=2 -s controller.kind=table -s controller.table="$T/tab.h" -d "$T/x"
one_line_error "the table was made with robot.mass = 1.03 but the scenario has 2"
sed 's/^\(    [ 0-9]*\)[0-9],/\10,/' "$T/tab.h" >"$T/edited.h"
expect 2 "$SWIM" run scenarios/hold.ini --map "$T/fwmap.csv" -s controller.kind=table -s controller.table="$T/edited.h" -d "$T/x"
one_line_error "checksum mismatch"

# Campaign: rows per variant and kind, shards that merge to the whole,
# refusals of missing and doubled shards.
expect 0 "$SWIM" campaign "$T/fw.ini" -n 4 --seed 9 --map "$T/fwmap.csv" -o "$T/camp.csv"
[ "$(grep -v '^#' "$T/camp.csv" | head -1)" = "variant,kind,seed,completed,stop_reason,waypoints_reached,waypoints_total,heading_error_rms_deg,crosstrack_rms_m,time_s,nominal_time_s,lower_bound_time_s,current_error_mps" ] && ok || bad "campaign columns"
[ "$(grep -vc '^#' "$T/camp.csv")" -eq 17 ] && ok || bad "campaign rows"
grep -q '^| mpc | 4 |' "$T/out" && ok || bad "campaign summary"
# the estimator's current error: a figure for the MPC, none for PID
grep -q 'current error p50 / p90 (mm/s) |$' "$T/out" && grep '^| mpc | 4 |' "$T/out" | grep -q '| [0-9.]* / [0-9.]* |$' &&
    grep '^| pid | 4 |' "$T/out" | grep -q '| - |$' && ok || bad "campaign summary: the current error"
awk -F, '!/^#/ && $2 == "mpc" && $13 == "" { bad = 1 } !/^#/ && $2 == "pid" && $13 != "" { bad = 1 } END { exit bad }' \
    "$T/camp.csv" && ok || bad "campaign rows: the current error"
# a campaign's plot: the distributions per kind, committed with the CSV
expect 0 "$SWIM" campaign "$T/fw.ini" -n 4 --seed 9 --map "$T/fwmap.csv" -q -o "$T/campp.csv" --svg "$T/campp.svg"
grep -q '>cross-track RMS (mm), every variant<' "$T/campp.svg" && grep -q '>pid<' "$T/campp.svg" &&
    tail -1 "$T/campp.svg" | grep -q '</svg>' && ok || bad "campaign --svg"
expect 2 "$SWIM" campaign "$T/fw.ini" -n 4 -o "$T/same.csv" --svg "$T/same.csv"
one_line_error "-o and --svg name the same file"
# a variant written out as a scenario: swim run swims it as the campaign did
expect 0 "$SWIM" campaign "$T/fw.ini" --variant 1 --seed 9 --map "$T/fwmap.csv" -o "$T/v1.ini"
for k in mpc pid; do
    expect 0 "$SWIM" run "$T/v1.ini" -s controller.kind=$k --map "$T/fwmap.csv" -d "$T/v1-$k"
    row=$(grep "^1,$k," "$T/camp.csv")
    awk -F, -v c="$(json_num crosstrack_rms_m "$T/v1-$k/summary.json")" -v t="$(json_num time_s "$T/v1-$k/summary.json")" \
        -v row="$row" 'BEGIN { split(row, r, ","); d = c - r[9]; e = t - r[10]
            exit !(row != "" && d < 1e-9 && d > -1e-9 && e < 1e-6 && e > -1e-6) }' && ok ||
        bad "variant 1 with $k: swim run $(json_num crosstrack_rms_m "$T/v1-$k/summary.json") m, the campaign's row: $row"
done
expect 2 "$SWIM" campaign "$T/fw.ini" --variant 1
one_line_error "--variant I needs -o variant.ini"
expect 0 "$SWIM" campaign "$T/fw.ini" -n 4 --seed 9 --map "$T/fwmap.csv" --shard 1/2 -o "$T/c1.csv"
expect 0 "$SWIM" campaign "$T/fw.ini" -n 4 --seed 9 --map "$T/fwmap.csv" --shard 2/2 -o "$T/c2.csv"
expect 0 "$SWIM" campaign-merge -o "$T/merged.csv" "$T/c2.csv" "$T/c1.csv"
grep -v '^#' "$T/merged.csv" >"$T/merged.rows"
grep -v '^#' "$T/camp.csv" >"$T/camp.rows"
cmp -s "$T/merged.rows" "$T/camp.rows" && ok || bad "merged shards differ from the whole campaign"
expect 2 "$SWIM" campaign-merge -o "$T/m2.csv" "$T/c1.csv"
one_line_error "shard 2/2 is missing (1 of 2 given)"
# an edited shard (a row, a stop reason, the seed in the header) fails its
# checksum; forged ones with the checksum made right are the unit tests'
sed '0,/,1,completed,/s//,1,stalled,/' "$T/c1.csv" >"$T/stop.csv"
expect 2 "$SWIM" campaign-merge -o "$T/m5.csv" "$T/stop.csv" "$T/c2.csv"
one_line_error "stop.csv: checksum mismatch"
sed 's/^# campaign.seed = 9$/# campaign.seed = 8/' "$T/c1.csv" >"$T/seed.csv"
expect 2 "$SWIM" campaign-merge -o "$T/m5.csv" "$T/seed.csv" "$T/c2.csv"
one_line_error "seed.csv: checksum mismatch"
[ -e "$T/m5.csv" ] && bad "a refused merge wrote its output" || ok
expect 2 "$SWIM" campaign-merge -o "$T/m3.csv" "$T/c1.csv" "$T/c1.csv" "$T/c2.csv"
one_line_error "c1.csv: shard 1/2 is given twice"
# shards of campaigns that differ in an override, or the seed, do not merge
expect 0 "$SWIM" campaign "$T/fw.ini" -n 4 --seed 9 --map "$T/fwmap.csv" --shard 2/2 -s waypoints.lookahead=0.4 -o "$T/c2o.csv"
expect 2 "$SWIM" campaign-merge -o "$T/m6.csv" "$T/c1.csv" "$T/c2o.csv"
one_line_error "c2o.csv: another campaign: its campaign.config (the scenario's text, the overrides or the map) is"
expect 0 "$SWIM" campaign "$T/fw.ini" -n 4 --seed 8 --map "$T/fwmap.csv" --shard 2/2 -o "$T/c2s.csv"
expect 2 "$SWIM" campaign-merge -o "$T/m6.csv" "$T/c1.csv" "$T/c2s.csv"
one_line_error "c2s.csv: another campaign: its campaign.seed is 8, the first file's 9"
# a shard with no variant of its own (K > N), and a scenario path with a blank
mkdir -p "$T/with space"
cp "$T/fw.ini" "$T/with space/fw.ini"
quiet_ok=1
for k in 1 2 3; do
    expect 0 "$SWIM" campaign "$T/with space/fw.ini" -n 2 --seed 9 --map "$T/fwmap.csv" --shard $k/3 -q -o "$T/e$k.csv"
    [ -s "$T/err" ] && quiet_ok=0
done
# shard 1 has a variant: the same shard without -q does say it swam it
[ "$quiet_ok" -eq 1 ] && ok || bad "-q printed progress"
expect 0 "$SWIM" campaign "$T/with space/fw.ini" -n 2 --seed 9 --map "$T/fwmap.csv" --shard 1/3 -o "$T/e1v.csv"
grep -q "swim campaign: 1/1 variants swum" "$T/err" && ok || bad "shard 1/3 without -q said nothing"
expect 0 "$SWIM" campaign "$T/with space/fw.ini" -n 2 --seed 9 --map "$T/fwmap.csv" -o "$T/e.csv"
grep -q "swim campaign: 2/2 variants swum" "$T/err" && ok || bad "campaign progress on standard error"
expect 0 "$SWIM" campaign-merge -o "$T/e.csv" "$T/e3.csv" "$T/e1.csv" "$T/e2.csv"
grep -q '^# campaign.scenario = .*/with space/fw.ini$' "$T/e.csv" && ok || bad "scenario path with a blank"
expect 2 "$SWIM" campaign "$T/fw.ini" -n 4 --shard 3/2 -o "$T/c3.csv"
one_line_error "--shard needs K/M with 1 <= K <= M"
unset SWIM_CACHE_DIR

# the man page, from the help texts: every command has its section
if command -v help2man >/dev/null 2>&1; then
    sh scripts/man-page.sh "$SWIM" "$T/swim.1" && ok || bad "man page"
    for c in simulate sweep identify run export campaign campaign-merge; do
        grep -q "^\\[COMMAND: $(echo $c | tr a-z A-Z)\\]\|COMMAND: $(echo $c | tr a-z A-Z)" "$T/swim.1" && ok ||
            bad "man page lacks $c"
    done
fi
# make help names every target the Makefile has
make -s help >"$T/help.txt"
for t in $(sed -n 's/^\([a-z][a-z-]*\):.*/\1/p' Makefile | grep -v '^help$'); do
    grep -q "^make $t\( \|$\)" "$T/help.txt" && ok || bad "make help does not name $t"
done

echo "cli tests ($SWIM): $passed passed, $failed failed"
[ "$failed" -eq 0 ]
