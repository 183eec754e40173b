#!/bin/sh
# The C examples of docs/architecture.md that are whole files (those with
# an #include; the others are fragments) compile against the headers they
# name, with the project's warnings, so that the walk-throughs stay true.
# docs/scenario-keys.md is what swim help keys --markdown prints, and the
# man page has its sections.
# Usage: tests/docs.sh OUTDIR [SWIM]
set -u
D=$1
SWIM=${2:-}
mkdir -p "$D"
awk -v d="$D" '/^```c$/ { n++; f = d "/example" n ".c"; printf "" > f; on = 1; next }
               /^```$/ { on = 0 } on { print >> f }' docs/architecture.md
passed=0 failed=0
# every layer's headers, as cli/ sees them
INC=$(make -s --no-print-directory include-path-cli)
for f in "$D"/example*.c; do
    grep -q '^#include' "$f" || continue
    # shellcheck disable=SC2086
    if cc -std=c11 -D_DEFAULT_SOURCE -Wall -Wextra -Werror $INC \
        $(pkg-config --cflags nlopt gsl simavr libelf) -c "$f" -o "$f.o" 2>"$f.log"; then
        passed=$((passed + 1))
    else
        failed=$((failed + 1))
        echo "FAIL: docs/architecture.md's example $(basename "$f") does not compile:" >&2
        head -5 "$f.log" >&2
    fi
done
[ "$passed" -ge 2 ] || { echo "FAIL: fewer than two examples found" >&2; failed=$((failed + 1)); }
# the README is a newcomer's first hour (at most 200 lines), and every link
# of the documentation stays inside the repository and leads somewhere
if [ "$(wc -l <README.md)" -le 200 ]; then passed=$((passed + 1)); else
    failed=$((failed + 1)); echo "FAIL: README.md has $(wc -l <README.md) lines (200 at most)" >&2; fi
for md in README.md CHANGELOG.md docs/*.md tests/README.md bench/README.md firmware/README.md; do
    dir=$(dirname "$md")
    for target in $(grep -o '](\([^)]*\))' "$md" | sed 's/^](//; s/)$//; s/#.*//'); do
        case $target in
        *://*) failed=$((failed + 1)); echo "FAIL: $md links outside the repository: $target" >&2 ;;
        "") ;;
        *) if [ -e "$dir/$target" ]; then passed=$((passed + 1)); else
               failed=$((failed + 1)); echo "FAIL: $md links to $target, which is not there" >&2; fi ;;
        esac
    done
done
if [ -n "$SWIM" ]; then
    if "$SWIM" help keys --markdown | cmp -s - docs/scenario-keys.md; then
        passed=$((passed + 1))
    else
        failed=$((failed + 1))
        echo "FAIL: docs/scenario-keys.md is not what swim help keys --markdown prints (regenerate it:" >&2
        echo "      $SWIM help keys --markdown >docs/scenario-keys.md)" >&2
    fi
    if command -v help2man >/dev/null 2>&1 && sh scripts/man-page.sh "$SWIM" "$D/swim.1"; then
        for s in KEYS ENVIRONMENT FILES "EXIT STATUS" "SEE ALSO"; do
            if grep -q "^\.SH \"*$s\"*$" "$D/swim.1"; then passed=$((passed + 1)); else
                failed=$((failed + 1)); echo "FAIL: the man page has no $s section" >&2; fi
        done
        [ "$(grep -c '^\.SH "*COMMAND: CAMPAIGN' "$D/swim.1")" -eq 2 ] &&
            ! grep -A3 'COMMAND: CAMPAIGN-MERGE' "$D/swim.1" | grep -q 'SCENARIO -n N' &&
            passed=$((passed + 1)) || { failed=$((failed + 1)); echo "FAIL: CAMPAIGN-MERGE repeats CAMPAIGN" >&2; }
    fi
fi
echo "docs tests: $passed passed (the examples compile, the key reference and the man page), $failed failed"
[ "$failed" -eq 0 ]
