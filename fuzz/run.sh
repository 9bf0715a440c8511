#!/bin/sh
# fuzz/run.sh [SECONDS] - build the reader fuzzer and run it for SECONDS
# (default $FUZZ_SECONDS, else 60).  New inputs go to fuzz/corpus-run/ (ignored by git), crash
# reproducers to build-fuzz/.  Exit status non-zero when a bug was found.
set -e
cd "$(dirname "$0")/.."
secs=${1:-${FUZZ_SECONDS:-60}}
make -s fuzz
mkdir -p fuzz/corpus-run build-fuzz
exec build-fuzz/fuzz_readers -max_total_time="$secs" -max_len=65536 -timeout=20 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix=build-fuzz/ -dict=fuzz/readers.dict fuzz/corpus-run fuzz/corpus
