#!/bin/sh
# Runs each CMocka binary given; prints one closing line for all of them.
passed=0 failed=0
for t in "$@"; do
    if "$t"; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAILED: $t" >&2; fi
done
echo "unit test programs: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
