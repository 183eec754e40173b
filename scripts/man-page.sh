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
{
    printf '[KEYS]\nEvery key a scenario may hold, by section (key, type, unit, range,\n'
    printf 'default, meaning), as \\fBswim help keys\\fR prints them; docs/scenario-keys.md\n'
    printf 'has the same as tables.\n.nf\n'
    # a line "[robot]" would be a section of help2man's own: \& before it
    "$SWIM" help keys | sed 's/\\/\\\\/g; s/^\./\\\&./; s/^\[/\\\&[/'
    printf '.fi\n\n'
    cat <<'EOT'
[ENVIRONMENT]
.TP
.B SWIM_CACHE_DIR
where identified maps are cached (map-HASH.csv, a hash of everything the
map depends on); default \fB$XDG_CACHE_HOME/swimctl\fR, or
\fB~/.cache/swimctl\fR.
.TP
.B XDG_CACHE_HOME, HOME
used for the default cache folder.
[FILES]
.TP
.I SCENARIO.ini
a scenario: its sections and keys under KEYS.
.TP
.I ~/.cache/swimctl/map-*.csv
the cached maps (see SWIM_CACHE_DIR); any may be removed.
.TP
.I OUTDIR/
swim run, drive and fit write their outputs into a folder (default
out/run, out/drive, out/fit): trajectory.csv, cycles.csv, summary.json,
plot.svg; robot.ini, fit.json, fit.svg. docs/outputs.md gives every
column and its unit.
[EXIT STATUS]
.TP
.B 0
success.
.TP
.B 1
the run or the fit failed (an integration, a board, a fit that did not
happen); nothing is passed off as complete.
.TP
.B 2
bad usage or input: one line naming the file, line and key; no output
changed.
.TP
.B 3
swim run, drive or tank swam but did not complete the course.
.TP
.B 130, 143
after SIGINT, SIGTERM (swim drive stops the robot first).
[SEE ALSO]
README.md, docs/ (getting started, scenario keys, outputs, the closed
loop, firmware, driving a real robot, calibration, campaigns,
architecture, the model), firmware/README.md, CHANGELOG.md in the
source tree;
.BR help2man (1)
made this page from the program's help texts.
EOT
} >>"$INC"
help2man --no-info --no-discard-stderr --name "simulate and steer the momentum-driven swimmer" \
    --include "$INC" --output "$OUT.tmp" "$SWIM"
mv "$OUT.tmp" "$OUT"
