#!/bin/sh
# The architecture, checked on the objects themselves (their symbols, nm):
# every call or reference from a file of one folder into another goes to a
# folder below it (one the Makefile's include path for the folder names),
# and the files of one folder call one another without a circle (tsort
# finds no loop). Header-only inlines are not seen; everything else is.
# Usage: tests/layers.sh [OBJDIR]   (default build/plain, made by make)
set -u
O=${1:-build/plain}
FOLDERS="base format model planner ctrl host firmware fit io sitl drive run cli"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
passed=0 failed=0
for d in $FOLDERS; do
    for c in "$d"/*.c; do
        o="$O/${c%.c}.o"
        if [ ! -f "$o" ]; then
            echo "FAIL: $o is not there (make bin/swim first)" >&2
            failed=$((failed + 1))
            continue
        fi
        nm "$o" | awk -v f="$c" 'NF == 3 && $2 ~ /^[TDBRC]$/ { print "D", $3, f }
                                 NF == 2 && $1 == "U" { print "U", $2, f }' >>"$tmp/syms"
    done
done
# the edges: a file that uses a symbol -> the file that defines it
awk '$1 == "D" { def[$2] = $3 } $1 == "U" { use[++n] = $2 " " $3 }
     END { for (i = 1; i <= n; i++) { split(use[i], u, " ");
               if ((u[1] in def) && def[u[1]] != u[2]) print u[2], def[u[1]], u[1] } }' \
    "$tmp/syms" | sort -u >"$tmp/edges"
# the folders each folder may use: those of its include path
for d in $FOLDERS; do
    make -s --no-print-directory "include-path-$d" | tr ' ' '\n' | sed -n 's/^-I\([a-z]*\).*/\1/p' |
        sort -u | tr '\n' ' ' >"$tmp/allowed_$d"
done
while read -r from to sym; do
    fd=${from%%/*} td=${to%%/*}
    [ "$fd" = "$td" ] && continue
    case " $(cat "$tmp/allowed_$fd") " in
    *" $td "*) passed=$((passed + 1)) ;;
    *) failed=$((failed + 1))
       echo "FAIL: $from uses $sym of $to: $fd/ may use only $(cat "$tmp/allowed_$fd")" >&2 ;;
    esac
done <"$tmp/edges"
for d in $FOLDERS; do
    awk -v d="$d/" 'index($1, d) == 1 && index($2, d) == 1 { print $1, $2 }' "$tmp/edges" |
        sort -u >"$tmp/in_$d"
    if tsort "$tmp/in_$d" 2>"$tmp/loop_$d" >/dev/null && ! grep -q loop "$tmp/loop_$d"; then
        passed=$((passed + 1))
    else
        failed=$((failed + 1))
        echo "FAIL: a circle between the files of $d/:" $(grep -v loop "$tmp/loop_$d" |
            sed 's/^tsort: //') >&2
    fi
done
echo "layer tests: $passed passed (no call up a layer, no circle in a folder), $failed failed"
[ "$failed" -eq 0 ]
