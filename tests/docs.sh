#!/bin/sh
# The C examples of docs/architecture.md that are whole files (those with
# an #include; the others are fragments) compile against the headers they
# name, with the project's warnings, so that the walk-throughs stay true.
# Usage: tests/docs.sh OUTDIR
set -u
D=$1
mkdir -p "$D"
awk -v d="$D" '/^```c$/ { n++; f = d "/example" n ".c"; printf "" > f; on = 1; next }
               /^```$/ { on = 0 } on { print >> f }' docs/architecture.md
passed=0 failed=0
for f in "$D"/example*.c; do
    grep -q '^#include' "$f" || continue
    if cc -std=c11 -D_DEFAULT_SOURCE -Wall -Wextra -Werror -Ibase -Imodel -Ictrl -Ifirmware \
        $(pkg-config --cflags nlopt gsl) -c "$f" -o "$f.o" 2>"$f.log"; then
        passed=$((passed + 1))
    else
        failed=$((failed + 1))
        echo "FAIL: docs/architecture.md's example $(basename "$f") does not compile:" >&2
        head -5 "$f.log" >&2
    fi
done
[ "$passed" -ge 2 ] || { echo "FAIL: fewer than two examples found" >&2; failed=$((failed + 1)); }
echo "docs tests: $passed whole examples compile, $failed failed"
[ "$failed" -eq 0 ]
