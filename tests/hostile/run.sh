#!/bin/sh
# What a hostile user (or a bad day) does to swim: outputs that are devices,
# FIFOs, directories or on a full disk, size limits, signals in the middle
# of a run, forged and oversized inputs. The promise checked each time: bad
# input gets exit 2 and one line; a failed or interrupted command leaves no
# temporary and changes no existing output. Cases that need root (device
# nodes, a small tmpfs) are skipped with a note without it.
# Usage: tests/hostile/run.sh path/to/swim
set -u
SWIM=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
SC=$(pwd)/scenarios
T=$(mktemp -d)
MNT=""
cleanup() { [ -n "$MNT" ] && umount "$MNT" 2>/dev/null; rm -rf "$T"; }
trap cleanup EXIT
cd "$T" || exit 1
export SWIM_CACHE_DIR="$T/cache"
passed=0 failed=0 skipped=""
ok() { passed=$((passed + 1)); }
bad() { failed=$((failed + 1)); echo "FAIL: $*" >&2; }
skip() { skipped="$skipped; $*"; }
# expect CODE CMD...: the exit code; stderr in err
expect() {
    want=$1; shift
    "$@" >out 2>err
    got=$?
    if [ "$got" -eq "$want" ]; then ok; else bad "exit $got, want $want: $*"; cat err >&2; fi
}
one_line() {
    if [ "$(wc -l <err)" -eq 1 ] && grep -qF -- "$1" err; then ok
    else bad "stderr should be one line with '$1':"; cat err >&2; fi
}
no_temporaries() {
    if find "$T" -name '*.tmp.*' | grep -q .; then bad "temporaries left ($1): $(find "$T" -name '*.tmp.*')"
    else ok; fi
}
# same FILE SNAPSHOT: the file did not change
same() { cmp -s "$1" "$2" && ok || bad "$1 was changed ($3)"; }

printf '[waypoints]\nwp = 0 0.6\n[map]\npoints = 8\nh0_points = 4\n' >s.ini
printf '[gait]\nomega1 = 5\nomega2 = 5\ncycles = 20000\n[sim]\nsample_dt = 0.0001\nmax_output_mb = 100000\n' >big.ini
printf '[waypoints]\nwp = 0 3\n[map]\npoints = 8\nh0_points = 4\n[sim]\nsample_dt = 0.0001\n[run]\nmax_time = 300\n' >long.ini
# a run of a few seconds, with little output: for signals in the middle
printf '[waypoints]\nwp = 0 300\n[map]\npoints = 8\nh0_points = 4\n[sim]\nrtol = 1e-13\natol = 1e-15\nsample_dt = 1\n[run]\nmax_time = 10000\n' >slow.ini
expect 0 "$SWIM" run s.ini -d run
for f in trajectory.csv cycles.csv summary.json plot.svg; do cp "run/$f" "$f.before"; done

# ---- outputs that are not regular files ------------------------------------
if [ "$(id -u)" -eq 0 ] && mknod "$T/null" c 1 3 2>/dev/null && mknod "$T/full" c 1 7; then
    expect 0 "$SWIM" simulate "$SC/paper_fig3.ini" -s gait.cycles=2 -o "$T/null"
    [ -c "$T/null" ] && ok || bad "-o onto a character device replaced it"
    expect 1 "$SWIM" simulate "$SC/paper_fig3.ini" -s gait.cycles=2 -o "$T/full"
    one_line "full: write failed: No space left on device"
    [ -c "$T/full" ] && ok || bad "-o onto /dev/full's twin replaced it"
else
    skip "device nodes (needs root)"
fi
mkfifo fifo
( timeout 30 cat fifo >fifo.out ) &
expect 0 "$SWIM" simulate "$SC/paper_fig3.ini" -s gait.cycles=2 -o fifo
wait
[ -p fifo ] && [ "$(wc -l <fifo.out)" -gt 200 ] && ok || bad "-o onto a FIFO: replaced, or nothing came through"
"$SWIM" simulate "$SC/paper_fig3.ini" -s gait.cycles=2 -o - >dash.csv 2>/dev/null && ok || bad "-o -"
head -1 dash.csv | grep -q '^t,x,y' && ok || bad "-o - writes the CSV to standard output"
"$SWIM" simulate - -s gait.cycles=2 <"$SC/paper_fig3.ini" >stdin.csv 2>/dev/null && ok || bad "scenario from -"
cmp -s stdin.csv dash.csv && ok || bad "the scenario from standard input swims the same"
expect 1 sh -c "'$SWIM' simulate '$SC/paper_fig3.ini' -s gait.cycles=2 >/dev/full"
one_line "standard output: write failed: No space left on device"
expect 1 sh -c "'$SWIM' identify s.ini --map cache/*.csv --validate --cycles 5 >/dev/full"
grep -q "writing standard output failed: No space left on device" err && ok || bad "identify --validate > /dev/full"

# ---- a directory in the way, a folder missing: refused before the work -----
mkdir -p run2 && cp -r run/. run2/ && rm run2/plot.svg && mkdir run2/plot.svg
for f in trajectory.csv cycles.csv summary.json; do cp "run2/$f" "$f.run2"; done
expect 2 "$SWIM" run long.ini -d run2
one_line "run2/plot.svg: cannot write: it is a directory"
for f in trajectory.csv cycles.csv summary.json; do same "run2/$f" "$f.run2" "a directory in the way"; done
expect 2 "$SWIM" identify s.ini -o nodir/map.csv
one_line "nodir/map.csv: cannot create: the folder nodir does not exist"
expect 2 "$SWIM" export s.ini -o nodir/t.h
one_line "nodir/t.h: cannot create"
expect 2 "$SWIM" run s.ini -d ""
one_line "-d needs a folder name"
expect 0 "$SWIM" export s.ini -o tab.h
cp tab.h tab.h.before
rm tab.csv && mkdir tab.csv
expect 2 "$SWIM" export s.ini -o tab.h
one_line "tab.csv: cannot write: it is a directory"
same tab.h tab.h.before "export with its CSV blocked"
no_temporaries "directories in the way"

# ---- size limits and full disks: noticed at once, nothing replaced ----------
cp run/trajectory.csv keep.csv
expect 1 sh -c "ulimit -f 2000; exec '$SWIM' simulate big.ini -o keep.csv"
one_line "keep.csv: write failed: File too large"
same keep.csv trajectory.csv.before "ulimit -f"
no_temporaries "ulimit -f"
expect 2 "$SWIM" simulate big.ini -s sim.max_output_mb=100 -o keep.csv
one_line "[sim] max_output_mb: a row every 0.0001 s over 2.513e+04 s of swimming is about 4.02e+04 MB"
if [ "$(id -u)" -eq 0 ] && mkdir mnt && mount -t tmpfs -o size=1m tmpfs mnt 2>/dev/null; then
    MNT=$T/mnt
    "$SWIM" run s.ini -d mnt/run >/dev/null 2>&1 || bad "a small run on the tmpfs"
    for f in trajectory.csv cycles.csv summary.json plot.svg; do cp "mnt/run/$f" "mnt.$f"; done
    start=$(date +%s)
    expect 1 "$SWIM" run long.ini -d mnt/run
    one_line "mnt/run/trajectory.csv: write failed: No space left on device"
    [ $(($(date +%s) - start)) -lt 20 ] && ok || bad "a full disk noticed late"
    for f in trajectory.csv cycles.csv summary.json plot.svg; do same "mnt/run/$f" "mnt.$f" "full disk"; done
    expect 1 "$SWIM" simulate big.ini -o mnt/t.csv
    one_line "mnt/t.csv: write failed: No space left on device"
    [ -e mnt/t.csv ] && bad "a partial CSV on the full disk" || ok
    no_temporaries "full disk"
    umount mnt && MNT=""
else
    skip "full disk (needs root and tmpfs)"
fi

# ---- signals: no temporary, nothing replaced ---------------------------------
for sig in TERM INT HUP; do
    cp run/trajectory.csv sig.csv
    "$SWIM" simulate big.ini -o sig.csv 2>/dev/null &
    pid=$!
    sleep 1
    kill -$sig $pid
    { wait $pid; } 2>/dev/null
    [ $? -ne 0 ] && ok || bad "SIG$sig: the command claimed success"
    same sig.csv trajectory.csv.before "SIG$sig during simulate"
    no_temporaries "SIG$sig during simulate"
    "$SWIM" run slow.ini -d run 2>/dev/null &
    pid=$!
    sleep 1
    kill -$sig $pid
    { wait $pid; } 2>/dev/null
    [ $? -ne 0 ] && ok || bad "SIG$sig: the run claimed success"
    for f in trajectory.csv cycles.csv summary.json plot.svg; do same "run/$f" "$f.before" "SIG$sig during run"; done
    no_temporaries "SIG$sig during run"
done

# ---- modes: kept for a file replaced, the umask for a new one ---------------
cp run/cycles.csv mode.csv
chmod 600 mode.csv
expect 0 "$SWIM" simulate "$SC/paper_fig3.ini" -s gait.cycles=2 -o mode.csv
[ "$(stat -c %a mode.csv)" = 600 ] && ok || bad "0600 became $(stat -c %a mode.csv)"
(umask 027 && "$SWIM" simulate "$SC/paper_fig3.ini" -s gait.cycles=2 -o new.csv 2>/dev/null)
[ "$(stat -c %a new.csv)" = 640 ] && ok || bad "umask 027 gave $(stat -c %a new.csv)"

# ---- identify: a map that did not converge replaces nothing -----------------
cp cache/*.csv good-map.csv
cp good-map.csv map.csv
expect 1 "$SWIM" identify s.ini -s map.max_cycles=1 -s map.method=forward -o map.csv
grep -q "did not converge within 1 cycles; map.csv not written" err && ok || bad "unconverged map"
same map.csv good-map.csv "unconverged identify"

# ---- the cache: a FIFO does not block, another grid is not used -------------
key=$(ls cache)
rm "cache/$key" && mkfifo "cache/$key"
expect 0 timeout 60 "$SWIM" run s.ini -d run3
[ -p "cache/$key" ] && ok || bad "the FIFO in the cache was replaced"
rm "cache/$key"
"$SWIM" identify s.ini -s map.points=6 -o "cache/$key" 2>/dev/null
expect 0 "$SWIM" run s.ini -d run3
grep -q "made with other parameters (no 'map.points = 8')" err && ok || bad "a 6x6 map under the 8x8 key was used"

# ---- oversized inputs: refused fast, in little memory ----------------------
awk 'BEGIN { print "[robot]"; for (i = 0; i < 150000; i++) printf "k%d = 1\n", i }' >keys.ini
start=$(date +%s)
expect 2 "$SWIM" simulate keys.ini
one_line "more than 100000 entries: this is no scenario"
[ $(($(date +%s) - start)) -lt 5 ] && ok || bad "150000 keys took $(($(date +%s) - start)) s"
awk 'BEGIN { print "[waypoints]"; for (i = 0; i < 1000000; i++) printf "wp = %d 1\n", i }' >wp.ini
if command -v /usr/bin/time >/dev/null 2>&1; then
    /usr/bin/time -f %M -o mem "$SWIM" run wp.ini -d x >out 2>err
    [ "$(tail -1 mem)" -lt 100000 ] && ok || bad "10^6 wp lines took $(tail -1 mem) KB"
else
    "$SWIM" run wp.ini -d x >out 2>err
fi
one_line "wp.ini:100002: more than 100000 entries"

# ---- messages: a long path keeps its line ----------------------------------
long=$(printf 'd%.0s' $(seq 200))
mkdir -p "$long/$long/$long"
printf '[robot]\nmass = -1\n' >"$long/$long/$long/bad.ini"
expect 2 "$SWIM" simulate "$long/$long/$long/bad.ini"
one_line "/bad.ini:2: [robot] mass: -1 is out of range"

# ---- paths in a scenario are the scenario's --------------------------------
mkdir -p lab/tables && cd lab
"$SWIM" export ../s.ini -o tables/t.h 2>/dev/null
printf '[waypoints]\nwp = 0 0.6\n[map]\npoints = 8\nh0_points = 4\n[controller]\nkind = table\ntable = tables/t.h\n' >tab.ini
cd "$T"
expect 0 "$SWIM" run lab/tab.ini -d run4
grep -q '"controller":[[:space:]]*"table"' run4/summary.json && ok || bad "table path relative to the scenario"

# ---- conventions ---------------------------------------------------------------
expect 0 "$SWIM" --version
grep -q '^swim [0-9.]* (commit ' out && ok || bad "--version"
grep -q '"version":' run/summary.json && ok || bad "summary.json has no version"
grep -q '^# swimctl.version = ' good-map.csv && ok || bad "the map has no version"
"$SWIM" help run >help1 && "$SWIM" run --help >help2 && cmp -s help1 help2 && ok || bad "swim help run"
expect 2 "$SWIM" simulate s.ini
one_line "s.ini has [waypoints] and no [gait]"

# ---- input read exactly --------------------------------------------------------
# a file the scenario names (a table, a firmware), missing or bad: the
# scenario's file:line and key, then the file's own account
printf '[waypoints]\nwp = 0 0.6\n[controller]\nkind = table\ntable = nothere.h\n' >named.ini
expect 2 "$SWIM" run named.ini -d named
one_line "named.ini:5: [controller] table: nothere.h: cannot open"
echo junk >junk.h
expect 2 "$SWIM" run named.ini -s controller.table=junk.h -d named
one_line "-s controller.table: [controller] table: junk.h: not a header written by swim export"
printf '[waypoints]\nwp = 0 0.6\n[map]\npoints = 8\nh0_points = 4\n[controller]\nkind = firmware\nfirmware = gone.elf\n' >namedfw.ini
expect 2 "$SWIM" run namedfw.ini -d named
one_line "namedfw.ini:8: [controller] firmware: gone.elf: No such file"
[ ! -e named ] && ok || bad "a refused scenario made its folder"
# text after a section header on its line: refused, not its keys dropped
printf '[robot] mass = 2\n[gait]\ncycles = 1\n' >header.ini
expect 2 "$SWIM" simulate header.ini -o header.csv
one_line "header.ini:1: text after the section header ('mass = 2'): give each key on a line of its own"
printf '[robot] ; a comment is fine\n[gait]  # so is this\ncycles = 1\n' >comment.ini
expect 0 "$SWIM" simulate comment.ini -o comment.csv
# control bytes from a file, a newline in a -s value: escaped, one line
printf '[robot]\nmass = \033[31mred\007\n' >ctl.ini
expect 2 "$SWIM" simulate ctl.ini -o ctl.csv
one_line "ctl.ini:2: [robot] mass: '\\x1b[31mred\\x07' is not a finite decimal number"
grep -q "$(printf '\033')" err && bad "an ESC byte reached the terminal" || ok
expect 2 "$SWIM" simulate comment.ini -s "$(printf 'gait.cycles=1\n2')" -o nl.csv
one_line "[gait] cycles: '1\\n2' is not a whole number"
# the same path for two outputs: refused before any work
expect 2 "$SWIM" simulate comment.ini -o both.csv --svg both.csv
one_line "-o and --svg name the same file (both.csv)"
expect 2 "$SWIM" simulate comment.ini -o ./both.csv --svg "$T/both.csv"
one_line "-o and --svg name the same file"
[ ! -e both.csv ] && ok || bad "a refused command wrote"
# standard output closed: the CSV meant for it refused, no other output taken
echo keep >kept.svg
cp kept.svg kept.before
"$SWIM" simulate comment.ini --svg kept.svg >&- 2>err
[ $? -eq 2 ] && grep -q "standard output: is closed" err && ok || bad "stdout closed: $(cat err)"
same kept.svg kept.before "standard output closed"
# standard output failing: no file replaced, whether the CSV went there
# (simulate) or the command printed beside its files (fit --suggest)
if [ -w /dev/full ]; then
    "$SWIM" simulate comment.ini --svg kept.svg >/dev/full 2>err
    [ $? -ne 0 ] && ok || bad "a CSV into /dev/full succeeded"
    same kept.svg kept.before "the CSV's standard output failing"
    mkdir -p fit && echo keep >fit/robot.ini && cp fit/robot.ini fit.before
    "$SWIM" fit "$SC/fit/fit.ini" -s fit.starts=1 -s fit.stages=1 --suggest -d fit >/dev/full 2>err
    [ $? -ne 0 ] && grep -q "standard output: write failed" err && ok || bad "fit --suggest into /dev/full: $(tail -1 err)"
    same fit/robot.ini fit.before "fit's standard output failing"
else
    skip "no /dev/full"
fi
# an over-long folder: its own reason, not a stale errno
expect 2 "$SWIM" run s.ini -d "$(printf '%0300d/%0300d/%0300d/%0300d' 1 2 3 4)"
grep -q "File name too long" err && ! grep -q "Success" err && ok || bad "over-long path: $(cat err)"
# paths: -d - is no folder (none named '-' made); a missing folder named as such
expect 2 "$SWIM" run s.ini -d -
one_line "-d - is no folder"
[ ! -e ./- ] && ok || bad "-d - made a folder named -"
expect 2 "$SWIM" simulate comment.ini -o nowhere/deeper/x.csv
one_line "nowhere/deeper/x.csv: cannot create: the folder nowhere/deeper does not exist"
# a denormal flap_open_time inside its range: instant flaps, not a failed integration
printf '[robot]\nflap_open_time = 1e-310\n[gait]\ncycles = 3\n' >denormal.ini
printf '[robot]\nflap_open_time = 0\n[gait]\ncycles = 3\n' >instant.ini
expect 0 "$SWIM" simulate denormal.ini -o denormal.csv
expect 0 "$SWIM" simulate instant.ini -o instant.csv
cmp -s denormal.csv instant.csv && ok || bad "a denormal flap_open_time is not instant flaps"

no_temporaries "the end"
echo "hostile tests ($SWIM): $passed passed, $failed failed${skipped:+ (skipped:${skipped#;})}"
[ "$failed" -eq 0 ]
