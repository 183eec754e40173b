#!/bin/sh
# Makes the tracks of scenarios/fit/ (or of OUT) from the full model: each
# experiment swum by `swim simulate` with the robot below, which
# scenarios/fit/fit.ini does not know, sampled at 30 Hz, then given the
# tracker's noise (2 mm, 1 deg; scripts/tracker.c, seeded).
#   scripts/make-fit-example.sh SWIM TRACKER [OUT]   (default OUT: scenarios/fit)
# Extra tracker options for every experiment (e.g. --no-theta) in TRACK_OPTS.
set -eu
SWIM=$1
TRACKER=$2
OUT=${3:-scenarios/fit}
DIR=scenarios/fit
mkdir -p "$OUT"
# the robot that swam: lift, drag and both inertias differ from the preset's
TRUTH="-s robot.lift_coeff=1.45 -s robot.drag_coeff=0.85 -s robot.inertia_total=0.0046
       -s robot.inertia_ratio=0.70"
track() { # experiment seed tracker-options...
    e=$1 seed=$2
    shift 2
    tmp="$OUT/.$e.sim.$$"
    trap 'rm -f "$tmp"' EXIT INT TERM
    # shellcheck disable=SC2086
    "$SWIM" simulate "$DIR/$e.ini" $TRUTH -s sim.sample_dt=0.033333333333333333 -o "$tmp" 2>/dev/null
    # shellcheck disable=SC2086
    "$TRACKER" --seed "$seed" --position-sigma 0.002 --heading-sigma-deg 1 "$@" ${TRACK_OPTS:-} \
        <"$tmp" >"$OUT/$e.csv.new"
    mv "$OUT/$e.csv.new" "$OUT/$e.csv"
    rm -f "$tmp"
}
track straight 11
track turn 12 --drop 0.1
track sequence 13 --wrap --missing 0.02
