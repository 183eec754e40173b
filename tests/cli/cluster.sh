#!/bin/sh
# The README's cluster recipes, run here: the Slurm job array script with
# each task's environment as Slurm sets it, and the GNU parallel line;
# both merge to the campaign run whole.
# Usage: tests/cli/cluster.sh path/to/swim
set -u
SWIM=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
passed=0 failed=0
ok() { passed=$((passed + 1)); }
bad() { failed=$((failed + 1)); echo "FAIL: $*" >&2; }
printf '[waypoints]\nwp = 0 0.5\nwp = -0.5 0.5\n[map]\npoints = 8\nh0_points = 4\n' >"$T/s.ini"
"$SWIM" identify "$T/s.ini" -o "$T/map.csv" 2>/dev/null && ok || bad "identify"
"$SWIM" campaign "$T/s.ini" -n 5 --seed 3 --map "$T/map.csv" -q -o "$T/whole.csv" >/dev/null &&
    ok || bad "the whole campaign"
grep -v '^#' "$T/whole.csv" >"$T/whole.rows"

# Slurm: three tasks of an array numbered from 1
for k in 1 2 3; do
    SLURM_ARRAY_TASK_ID=$k SLURM_ARRAY_TASK_COUNT=3 SLURM_ARRAY_TASK_MIN=1 SWIM="$SWIM" \
        sh scripts/campaign-slurm.sh "$T/s.ini" 5 3 "$T/slurm" "$T/map.csv" >/dev/null ||
        bad "slurm task $k"
done
"$SWIM" campaign-merge -o "$T/slurm.csv" "$T"/slurm/shard-*.csv >/dev/null && ok || bad "slurm merge"
grep -v '^#' "$T/slurm.csv" | cmp -s - "$T/whole.rows" && ok || bad "slurm shards differ from the whole"
sh scripts/campaign-slurm.sh "$T/s.ini" 5 3 "$T/x" "$T/map.csv" 2>/dev/null && bad "no array accepted" || ok

# GNU parallel: the README's line
if command -v parallel >/dev/null 2>&1; then
    (cd "$T" && parallel "$SWIM" campaign s.ini -n 5 --seed 3 --shard {}/4 --map map.csv -q \
        -o shard-{}.csv ::: $(seq 4) >/dev/null) && ok || bad "parallel"
    (cd "$T" && "$SWIM" campaign-merge -o campaign.csv shard-*.csv >/dev/null) && ok || bad "parallel merge"
    grep -v '^#' "$T/campaign.csv" | cmp -s - "$T/whole.rows" && ok || bad "parallel shards differ"
else
    echo "cluster tests: GNU parallel is not installed; its recipe was not run" >&2
fi
echo "cluster tests ($SWIM): $passed passed, $failed failed"
[ "$failed" -eq 0 ]
