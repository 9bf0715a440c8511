#!/bin/sh
# Runs every test binary in $BUILD/tests, then the Python package's tests
# (tests/python/run.sh), and prints one closing line
# "N passed, N failed, N skipped".  Exit status 1 if anything failed.
BUILD=${BUILD:-build}
export SS_BUILD="$BUILD"
log=$(mktemp)
status=0
for t in "$BUILD"/tests/test_*; do
    [ -x "$t" ] || continue
    echo "== $(basename "$t")"
    if ! "$t" >"$log.one" 2>&1; then
        grep -q '^FAIL' "$log.one" || echo "FAIL $(basename "$t"): exited with status $? and no FAIL line" >>"$log.one"
        status=1
    fi
    cat "$log.one"
    cat "$log.one" >>"$log"
done
echo "== python (pytest)"
sh "$(dirname "$0")/python/run.sh" >"$log.one" 2>&1 || status=1
cat "$log.one"
cat "$log.one" >>"$log"
passed=$(grep -c '^PASS' "$log")
failed=$(grep -c '^FAIL' "$log")
skipped=$(grep -c '^SKIP' "$log")
rm -f "$log" "$log.one"
[ "$failed" -eq 0 ] || status=1
echo "$passed passed, $failed failed, $skipped skipped"
exit $status
