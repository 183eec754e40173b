#!/bin/sh
# swim.1 from the program's own help texts (help2man): swim --help and
# --version for the page, each command's --help as a section of its own.
# Usage: scripts/man-page.sh path/to/swim out/swim.1
set -eu
SWIM=$1
OUT=$2
INC=$(mktemp)
trap 'rm -f "$INC" "$OUT.tmp"' EXIT
for c in $("$SWIM" --help | sed -n 's/^  \([a-z-]*\)  .*/\1/p'); do
    printf '[COMMAND: %s]\n' "$c" | tr 'a-z' 'A-Z' >>"$INC"
    printf '.nf\n' >>"$INC"
    "$SWIM" "$c" --help | sed 's/\\/\\\\/g; s/^\./\\\&./' >>"$INC"
    printf '.fi\n\n' >>"$INC"
done
help2man --no-info --no-discard-stderr --name "simulate and steer the momentum-driven swimmer" \
    --include "$INC" --output "$OUT.tmp" "$SWIM"
mv "$OUT.tmp" "$OUT"
