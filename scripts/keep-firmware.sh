#!/bin/sh
# The Uno program just built in OUTDIR, kept under its robot's identity,
# build/firmware/robot-ID/ (swim identity's robot part), so that a build
# for another robot does not overwrite it; swim tank runs the one there
# when [controller] firmware is not given.
# Usage: scripts/keep-firmware.sh SWIM SCENARIO OUTDIR
set -eu
SWIM=$1
SCENARIO=$2
OUT=$3
id=$("$SWIM" identity "$SCENARIO" 2>/dev/null | cut -c1-8)
dir=build/firmware/robot-$id
mkdir -p "$dir"
trap 'rm -f "$dir"/*.tmp.$$' EXIT
# each by a rename, so that a tank reading the old one never sees half a file
for f in swim_uno.elf swim_uno.hex swim_table.h; do
    cp "$OUT/$f" "$dir/$f.tmp.$$"
    mv "$dir/$f.tmp.$$" "$dir/$f"
done
echo "   kept for robot $id: $dir/swim_uno.elf (swim tank $SCENARIO runs it without -s controller.firmware)"
