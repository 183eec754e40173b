# Shared by the command-line tests (sourced from the project's root): a
# scratch folder $T removed at exit, the tallies, and the checks.
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
passed=0 failed=0

ok() { passed=$((passed + 1)); }
bad() { failed=$((failed + 1)); echo "FAIL: $*" >&2; }

# expect CODE CMD...: runs CMD, checks the exit code; stderr in $T/err
expect() {
    want=$1; shift
    "$@" >"$T/out" 2>"$T/err"
    got=$?
    if [ "$got" -eq "$want" ]; then ok; else bad "exit $got, want $want: $*"; cat "$T/err" >&2; fi
}
# one_line_error TEXT: stderr is exactly one line and contains TEXT
one_line_error() {
    if [ "$(wc -l <"$T/err")" -eq 1 ] && grep -qF -- "$1" "$T/err"; then ok
    else bad "stderr should be one line with '$1':"; cat "$T/err" >&2; fi
}
