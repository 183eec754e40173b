#!/bin/sh
# Every command the README and docs/*.md show, run as written, in the
# order each document gives them, in a scratch copy of the repository (so
# that their outputs land there, not in yours), with `swim` on the PATH as
# bin/swim and a stand-in for Slurm's sbatch that runs each task of the
# array in turn, as Slurm would set its environment. A code block's command
# lines (after a blank line, indented or fenced; a line's first word a
# command: swim, bin/swim, make, printf, awk, sbatch, parallel, sh or a
# { group; `$ ` stripped; a trailing \ joins the next line) run together as
# one script, so that a block's `&` and its next line work as in a
# terminal. Not run, and counted:
#   - forms: a synopsis with [options] or a placeholder in capitals
#     (SCENARIO, FIT.ini, udp://HOST:PORT);
#   - blocks marked in the document's source by a line before them,
#     <!-- not run: WHY --> (a placeholder such as my_tank.ini, your own
#     tank, a serial port), the reason printed;
#   - `make test`, this runner's own command.
# A block that uses the machine's fixed names (a /tmp path, a UDP port)
# takes a lock first, so that two test runs on one machine take turns.
# Usage: tests/doc-examples.sh SCRATCH [DOC...]   (default README.md docs/*.md)
set -u
# as a user runs them: their own cache, nothing of the test run's
unset SWIM_CACHE_DIR MAKEFLAGS MFLAGS MAKELEVEL
[ $# -ge 1 ] || { echo "usage: tests/doc-examples.sh SCRATCH [DOC...]" >&2; exit 2; }
# the scratch is emptied: only one this runner made, or an empty folder
if [ -d "$1" ] && [ -n "$(ls -A "$1")" ] && [ ! -d "$1/.doc-examples" ]; then
    echo "doc-examples: $1 is not empty and not a scratch of mine; not touching it" >&2
    exit 2
fi
rm -rf "$1"
mkdir -p "$1"
S=$(cd "$1" && pwd)
shift
[ $# -gt 0 ] || set -- README.md docs/*.md
ROOT=$(pwd)
B=$S/.doc-examples
mkdir -p "$S/path" "$B"
# the tracked files, times kept, and the build's objects and programs (hard
# links, so they stay up to date), as after a fresh clone's first make: no
# firmware and no cached map, which the documents' commands make
# themselves
git ls-files -z | (cd "$ROOT" && xargs -0 cp -p --parents -t "$S") 2>/dev/null ||
    { echo "doc-examples: cannot copy the repository into $S" >&2; exit 1; }
cp -pR bin "$S/"
mkdir -p "$S/build"
for b in build/*; do
    case $b in
    build/firmware* | build/docs | build/doc-examples | build/cache | build/*-test | build/regression) ;;
    *) cp -al "$b" "$S/build/" ;;
    esac
done
ln -s "$S/bin/swim" "$S/path/swim"
cat >"$S/path/sbatch" <<'EOF'
#!/bin/sh
# A stand-in for Slurm: sbatch --array=A-B SCRIPT ARGS... runs each task
# in turn, with the array's environment as Slurm sets it.
case $1 in --array=*) range=${1#--array=}; shift ;; *) echo "sbatch: --array=A-B first" >&2; exit 2 ;; esac
lo=${range%-*} hi=${range#*-}
k=$lo
while [ "$k" -le "$hi" ]; do
    SLURM_ARRAY_TASK_ID=$k SLURM_ARRAY_TASK_COUNT=$((hi - lo + 1)) SLURM_ARRAY_TASK_MIN=$lo \
        sh "$@" || exit 1
    k=$((k + 1))
done
EOF
chmod +x "$S/path/sbatch"

# The blocks, one script each: S/block-N.sh with S/block-N.where (doc:line).
awk -v out="$B" '
    function command(l,    w, n, a) {
        sub(/^\$ /, "", l)
        n = split(l, a, " ")
        if (n == 0) return 0
        w = a[1]
        if (w == "swim" || w == "bin/swim")
            return a[2] ~ /^(simulate|sweep|identify|run|fleet|export|campaign|campaign-merge|fit|drive|tank|identity|help|--version|--help)$/
        return w ~ /^(make|printf|awk|sbatch|parallel|sh|\{)$/
    }
    function flush() {
        if (nl > 0) {
            nb++
            f = sprintf("%s/block-%03d", out, nb)
            printf "%s", body > (f ".sh"); close(f ".sh")
            close(f ".output")
            printf "%s:%d\n", fname, first > (f ".where"); close(f ".where")
            if (marked != "") { printf "%s\n", marked > (f ".skip"); close(f ".skip") }
            collect = f
        }
        nl = 0; body = ""; joining = 0; marked = ""; prompted = 0
    }
    function take(line,    l) {
        l = line; sub(/^[ \t]+/, "", l)
        # after a `$ command`, the lines that are not commands are what it prints
        if (prompted && !joining && !command(l) && nl > 0) {
            printf "%s\n", l > (out sprintf("/block-%03d", nb + 1) ".output")
            return
        }
        if (l ~ /^\$ /) prompted = 1
        if (joining || command(l)) {
            if (nl == 0) first = FNR
            sub(/^\$ /, "", l)
            body = body l "\n"; nl++
            joining = l ~ /\\$/
        }
    }
    # a table right after a block: its output, if the block prints its header
    collect != "" {
        if ($0 ~ /^\|/) { print > (collect ".table"); next }
        if ($0 !~ /^[ \t]*$/) { close(collect ".table"); collect = "" }
    }
    FNR == 1 { flush(); collect = ""; fname = FILENAME; blank = 1; fence = 0; code = 0; pending = "" }
    /^[ \t]*```/ {
        flush()
        if (!fence) {
            lang = $0; sub(/^[ \t]*```[ \t]*/, "", lang)
            # a block in another language (C, INI) holds no commands
            fence = lang ~ /^(|sh|shell|console)$/ ? 1 : 2
            marked = pending; pending = ""
        } else {
            fence = 0
        }
        code = 0; blank = 0
        next
    }
    fence == 1 { take($0); next }
    fence == 2 { next }
    /^<!-- not run: .* -->[ \t]*$/ {
        pending = $0; sub(/^<!-- not run: /, "", pending); sub(/ -->[ \t]*$/, "", pending)
        next
    }
    /^[ \t]*$/ { blank = 1; next }
    /^    / && (code || blank) {
        if (!code) { code = 1; marked = pending; pending = "" }
        take($0); blank = 0
        next
    }
    {
        if (code) flush()
        code = 0; blank = 0
        if (collect != "" && $0 ~ /^\|/) print > (collect ".table")
    }
    END { flush() }
' "$@"

# commands in a script: its lines, a line ended by \ joined to the next
commands() { awk 'prev !~ /\\$/ && !/^wait$/ { n++ } { prev = $0 } END { print n + 0 }' "$1"; }
# per document: run, forms, marked (doc TAB kind TAB count)
tally() { printf '%s\t%s\t%s\n' "${where%%:*}" "$1" "$2" >>"$B/tally"; }
: >"$B/tally"
passed=0 failed=0 forms=0 marked=0 self=0
for sh in "$B"/block-*.sh; do
    [ -e "$sh" ] || continue
    b=${sh%.sh}
    where=$(cat "$b.where")
    if [ -e "$b.skip" ]; then
        marked=$((marked + $(commands "$sh")))
        tally marked "$(commands "$sh")"
        echo "doc-examples: $where: not run: $(cat "$b.skip")"
        continue
    fi
    # a form in capitals or with [options] is a synopsis, not a command
    if sed 's/[A-Z_][A-Z_]*=//g' "$sh" | grep -q '[A-Z][A-Z_]\{2,\}\|\[-\|\]\.\.\.'; then
        forms=$((forms + $(commands "$sh")))
        tally forms "$(commands "$sh")"
        continue
    fi
    if grep -q '^make test\( .*\)*$' "$sh"; then
        self=$((self + 1))
        grep -v '^make test\( .*\)*$' "$sh" >"$sh.rest"
        mv "$sh.rest" "$sh"
        grep -q . "$sh" || continue
    fi
    run="sh -eu $sh"
    if grep -q '/tmp/\|udp://' "$sh"; then
        run="flock /tmp/swimctl-doc-examples.lock $run"
    fi
    printf 'wait\n' >>"$sh"
    if (cd "$S" && PATH="$S/path:$PATH" timeout 300 $run) >"$b.log" 2>&1; then
        passed=$((passed + $(commands "$sh")))
        tally run "$(commands "$sh")"
        # what a `$` block shows it prints is what it printed, word for word
        # but for times in microseconds (the machine's)
        if [ -s "$b.output" ]; then
            mask() { tr -s ' \n' '  ' | sed 's/[0-9.]* us/N us/g; s/ *$//'; }
            if [ "$(mask <"$b.output")" != "$(grep -v '^swim .*: cycle ' "$b.log" | mask)" ]; then
                failed=$((failed + 1))
                tally failed 1
                echo "FAIL: $where: the document shows another output than the command prints:" >&2
                sed 's/^/    /' "$b.output" >&2
            fi
        fi
        # the figures the document shows after it are what it printed
        if [ -s "$b.table" ] && grep -qF -- "$(head -1 "$b.table")" "$b.log"; then
            while IFS= read -r row; do
                grep -qxF -- "$row" "$b.log" && continue
                failed=$((failed + 1))
                tally failed 1
                echo "FAIL: $where: the document's table has a row the command does not print:" >&2
                echo "    $row" >&2
            done <"$b.table"
        fi
    else
        failed=$((failed + 1))
        tally failed "$(commands "$sh")"
        echo "FAIL: $where: the commands there do not run as written:" >&2
        grep -v '^wait$' "$sh" | sed 's/^/    /' >&2
        tail -5 "$b.log" | sed 's/^/  | /' >&2
    fi
done
awk -F'\t' '{ n[$1 FS $2] += $3; d[$1] = 1 }
    END { for (f in d) printf "doc examples: %s: %d run, %d failed, %d marked not run, %d forms\n",
                           f, n[f FS "run"], n[f FS "failed"], n[f FS "marked"], n[f FS "forms"] }' \
    "$B/tally" | sort
echo "doc examples: $passed commands run as written, $failed blocks failed; $forms forms, $marked marked not run, $self this test's own"
[ "$failed" -eq 0 ] && [ "$passed" -gt 0 ]
