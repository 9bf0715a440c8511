#!/bin/sh
# Runs the Python package's pytest suite (tests/python/test_*.py) against
# $BUILD/python and prints one "PASS|FAIL|SKIP python:NAME" line per test for
# tests/run_tests.sh (pytest's own report follows when something failed).
# Exit status 1 when anything failed, when pytest found no tests, or when
# numpy or pytest is missing.
BUILD=${BUILD:-build}
PY=${PYTHON:-/usr/bin/python3}
if [ ! -f "$BUILD/python/subshade/_subshade.so" ]; then
    echo "SKIP python: the extension is not built in $BUILD ('make python'; sanitizer builds leave it out)"
    exit 0
fi
for mod in numpy pytest; do
    if ! "$PY" -c "import $mod" 2>/dev/null; then
        echo "FAIL python: $PY cannot import $mod (apt-get install python3-$mod)"
        exit 1
    fi
done
out=$(mktemp)
PYTHONPATH="$BUILD/python" SS_BUILD="$BUILD" "$PY" -m pytest -p no:cacheprovider -rA -q \
    "$(dirname "$0")" >"$out" 2>&1
rc=$?
sed -n -e 's/^PASSED [^:]*::\(.*\)$/PASS python:\1/p' \
       -e 's/^FAILED [^:]*::\([^ ]*\)\(.*\)$/FAIL python:\1\2/p' \
       -e 's/^ERROR \(.*\)$/FAIL python: error \1/p' \
       -e 's/^SKIPPED \[[0-9]*\] \(.*\)$/SKIP python: \1/p' "$out" >"$out.lines"
cat "$out.lines"
status=0
if [ "$rc" -eq 5 ]; then
    echo "FAIL python: pytest collected no tests"
    status=1
elif [ "$rc" -ne 0 ]; then
    grep -q '^FAIL' "$out.lines" || echo "FAIL python: pytest exited with status $rc"
    status=1
fi
[ "$status" -eq 0 ] || sed 's/^/    /' "$out"
rm -f "$out" "$out.lines"
exit $status
