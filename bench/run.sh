#!/bin/sh
# Refinement and limit benchmark: subshade against OpenSubdiv 3.5 Far.
#
#   sh bench/run.sh            all rows (10k and 100k faces, catmark and loop, levels 1-3)
#   SIZES=10k sh bench/run.sh  only the 10k rows
# Other knobs: SKIP_BUILD=1 (no make), SHADE=0 (skip the shading section),
# SHADE=only (only it), RENDER_ONLY=1 (re-print the tables from the last run's
# raw results), WARM_MS (repeat budget per warm process, default 1500),
# COLD_RUNS (cold processes per peer and row, default 2), WARM_RUNS (warm
# processes per peer and row, default 3: a process's speed depends on how
# much of its memory the VM backs with huge pages, so one is not enough), COLD_PAUSE
# (seconds before each cold process, default 2.5), THP=1 (add the thp table),
# PAIR_RUNS (paired processes per row, default 3), PAIR_MS (their budget,
# default 4000).
#
# Every measurement is its own process, so ru_maxrss is that row's peak.
# "ours" builds the last level with faces only and reads the limit's rings
# off the parent (what `subshade subdivide` does); "ours, full last level"
# (ours1f) builds it in full, as OpenSubdiv is asked to, and evaluates the
# limit from it directly.
# Per row and peer:
#   cold  a fresh process runs the pipeline once (first-touch page faults
#         included - what one `subshade subdivide` pays), after a pause of
#         COLD_PAUSE (2.5) seconds so that it starts from the same state as a
#         command on an idle machine; COLD_RUNS (2) processes per peer,
#         interleaved, and the fastest one is reported;
#   warm  a process with glibc told to keep freed memory resident
#         (MALLOC_MMAP_MAX_=0, MALLOC_TRIM_THRESHOLD_ huge) and 3 x the
#         row's cold peak touched once beforehand (bench/prefault.h) repeats the
#         pipeline (at least 4 times, then until WARM_MS ms are spent) and keeps
#         each phase's minimum after the first run: compute time without page
#         faults;
#   pair  (when OpenSubdiv is there) bench/pair_refine: OpenSubdiv, ours on
#         one thread and ours on two take turns in one warm process, the
#         order rotating (at least 4 rounds, then until PAIR_MS); ratios are
#         taken within each process, and the median of PAIR_RUNS (3)
#         processes is reported, so that the peers compared always met the
#         same conditions of this shared VM;
#   thp   (only with THP=1) as cold, but glibc's malloc asks for transparent huge pages
#         (GLIBC_TUNABLES=glibc.malloc.hugetlb=1): first touch costs far less
#         on this VM (one table, informative; both peers alike).
# Peak memory is taken from the cold runs (default malloc).
# Second section (issue 3): the whole shading pipeline (ss_shade: n_L, n_S,
# A4 weights, n_B) against refinement plus limit positions and n_L alone by
# the fastest path (faces-only last level, ss_limit_evaluate_refined)
# (bench_shade base), at level 3, cold and warm, 1 and 2 threads; "shade" as
# `subshade shade` runs it (n_S on the weights' support only), "shade-all"
# with n_S asked for as well (n_S at every vertex).  Warm numbers of this
# section come from `bench_shade ... alternate` processes: base, shade and
# shade-all at 1 and 2 threads take turns in one process (rotating order, at
# least 4 rounds, then until SHADE_WARM_MS (12000) ms are spent; each run
# after a 100 ms pause, as a run right after a two-thread run is slower on
# this VM: see bench_shade.c), so all six
# see the same interference from other work on the machine; WARM_RUNS such
# processes; ratios to base and speed-ups are the median of each process's
# own (shade_tables.awk).
# Prints markdown tables to stdout and also writes them to $BUILD/bench/results.md.
set -eu
BUILD=${BUILD:-build}
SIZES=${SIZES:-"10k 100k"}
SHADE=${SHADE:-1}
LEVELS=${LEVELS:-"1 2 3"}
WARM_MS=${WARM_MS:-1500}
SHADE_WARM_MS=${SHADE_WARM_MS:-12000}
COLD_RUNS=${COLD_RUNS:-2}
WARM_RUNS=${WARM_RUNS:-3}
PAIR_RUNS=${PAIR_RUNS:-3}
PAIR_MS=${PAIR_MS:-4000}
COLD_PAUSE=${COLD_PAUSE:-2.5}
THP=${THP:-0}
B=$BUILD/bench
if [ "${RENDER_ONLY:-0}" != 1 ]; then
    [ "${SKIP_BUILD:-0}" = 1 ] || make BUILD="$BUILD" bench >&2
    mkdir -p "$B/meshes"
    "$B/gen_meshes" "$B/meshes" >&2
fi
RAW=$B/results.raw
SRAW=$B/results_shade.raw

now_ms() { echo $(( $(date +%s%N) / 1000000 )); }

# prefault_mb TAG_PREFIX: 3 x the largest cold peak recorded for the row, in
# MB (warm processes first touch that much memory, see bench/prefault.h).
# 3 x because the repeats' blocks fragment the heap: with 1.5 x it still grew
# into fresh pages after two rounds (shading loop_100k/3: about 100 MB and
# 100 faults a round, rounds 1.7x slower; refinement loop_100k/2 and /3:
# warm_faults in the raw lines); with 3 x it settles inside the touched memory.
prefault_mb() {
    pk=$(grep "^tag=$1" "$RAW" | grep " mode=cold " | sed 's/.* peak_kb=\([0-9]*\).*/\1/' | sort -n | tail -1)
    echo $(( ${pk:-0} * 3 / 1024 + 64 ))
}

# run TAG MODE CMD...: append "TAG mode=MODE <RESULT line>" to $RAW.
run() {
    tag=$1 mode=$2
    shift 2
    # A cold run must not find the memory the previous process just freed
    # still mapped in the guest: re-touching that costs a fraction of what
    # fresh memory costs on this VM (the guest returns freed pages to the
    # host within about 2 s), which would favour whichever peer runs second.
    [ "$mode" = warm ] || sleep "$COLD_PAUSE"
    if [ "$mode" = warm ]; then
        line=$(MALLOC_MMAP_MAX_=0 MALLOC_TRIM_THRESHOLD_=1099511627776 "$@" --budget-ms "$WARM_MS")
    elif [ "$mode" = thp ]; then
        line=$(GLIBC_TUNABLES=glibc.malloc.hugetlb=1 "$@")
    else
        line=$("$@")
    fi
    echo "tag=$tag mode=$mode ${line#RESULT }" >>"$RAW"
}

# run_alternate ROW CMD...: a warm `bench_shade ... alternate` process;
# appends its lines as ROW:base/shade/shade-all + threads.
run_alternate() {
    row=$1
    shift
    MALLOC_MMAP_MAX_=0 MALLOC_TRIM_THRESHOLD_=1099511627776 "$@" --budget-ms "$SHADE_WARM_MS" |
        while read -r line; do
            peer=$(echo "$line" | sed 's/.* peer=\([^ ]*\) .*/\1/')
            t=$(echo "$line" | sed 's/.* threads=\([0-9]*\) .*/\1/')
            echo "tag=$row:$peer$t mode=warm ${line#RESULT }" >>"$RAW"
        done
}

# run_pair ROW N CMD...: a warm `pair_refine` process (both peers in turn in
# one process); appends its lines as ROW:posd, ROW:pours1, ROW:pours2 and
# ROW:pours1cpuC (one thread pinned to processor C) with mode=pair and
# proc=N.
run_pair() {
    row=$1 n=$2
    shift 2
    MALLOC_MMAP_MAX_=0 MALLOC_TRIM_THRESHOLD_=1099511627776 "$@" --budget-ms "$PAIR_MS" |
        while read -r line; do
            peer=$(echo "$line" | sed 's/.* peer=\([^ ]*\) .*/\1/')
            t=$(echo "$line" | sed 's/.* threads=\([0-9]*\) .*/\1/')
            c=$(echo "$line" | sed -n 's/.* cpu=\([0-9]*\) .*/cpu\1/p')
            [ "$peer" = osd ] && t=
            echo "tag=$row:p$peer$t$c mode=pair proc=$n ${line#RESULT }" >>"$RAW"
        done
}

measure_refine() {
    : >"$RAW"
    load0=$(cut -d' ' -f1-3 /proc/loadavg)
    start=$(now_ms)
    for size in $SIZES; do
        for scheme in catmark loop; do
            mesh=$B/meshes/${scheme}_$size.obj
            for level in $LEVELS; do
                row="${scheme}_$size/$level"
                echo "== $row" >&2
                # cold and thp rounds interleave the peers, so that a slow
                # spell of the machine hits each alike
                i=0
                while [ $i -lt "$COLD_RUNS" ]; do
                    i=$((i + 1))
                    run "$row:osd" cold "$B/osd_peer" "$mesh" $scheme $level
                    run "$row:ours1" cold "$B/bench_refine" "$mesh" $scheme $level --threads 1
                    run "$row:ours2" cold "$B/bench_refine" "$mesh" $scheme $level --threads 2
                    run "$row:ours1f" cold "$B/bench_refine" "$mesh" $scheme $level --threads 1 --limit direct
                    if [ "$THP" = 1 ]; then
                        run "$row:osd" thp "$B/osd_peer" "$mesh" $scheme $level
                        run "$row:ours1" thp "$B/bench_refine" "$mesh" $scheme $level --threads 1
                    fi
                done
                pf="--prefault-mb $(prefault_mb "$row:")"
                i=0
                while [ $i -lt "$WARM_RUNS" ]; do
                    i=$((i + 1))
                    run "$row:osd" warm "$B/osd_peer" "$mesh" $scheme $level $pf
                    run "$row:ours1" warm "$B/bench_refine" "$mesh" $scheme $level --threads 1 $pf
                    run "$row:ours2" warm "$B/bench_refine" "$mesh" $scheme $level --threads 2 $pf
                    run "$row:ours1f" warm "$B/bench_refine" "$mesh" $scheme $level --threads 1 --limit direct $pf
                    run "$row:ours1t" warm "$B/bench_refine" "$mesh" $scheme $level --threads 1 --limit tables $pf
                done
                i=0
                while [ -x "$B/pair_refine" ] && [ $i -lt "$PAIR_RUNS" ]; do
                    i=$((i + 1))
                    run_pair "$row" $i "$B/pair_refine" "$mesh" $scheme $level $pf
                done
            done
        done
    done
    echo "$(( ($(now_ms) - start) / 1000 )) s; load average (1, 5, 15 min) before: $load0, after: $(cut -d' ' -f1-3 /proc/loadavg)" >"$RAW.seconds"
}

measure_shade() {
    RAW=$SRAW
    : >"$RAW"
    load0=$(cut -d' ' -f1-3 /proc/loadavg)
    start=$(now_ms)
    for size in $SIZES; do
        for scheme in catmark loop; do
            mesh=$B/meshes/${scheme}_$size.obj
            row="${scheme}_$size/3"
            echo "== shade $row" >&2
            i=0
            while [ $i -lt "$COLD_RUNS" ]; do
                i=$((i + 1))
                for what in base shade shade-all; do
                    for t in 1 2; do
                        run "$row:$what$t" cold "$B/bench_shade" "$mesh" $scheme 3 $what --threads $t
                    done
                done
            done
            pf="--prefault-mb $(prefault_mb "$row:")"
            i=0
            while [ $i -lt "$WARM_RUNS" ]; do
                i=$((i + 1))
                run_alternate "$row" "$B/bench_shade" "$mesh" $scheme 3 alternate --threads 2 $pf
            done
        done
    done
    echo "$(( ($(now_ms) - start) / 1000 )) s; load average (1, 5, 15 min) before: $load0, after: $(cut -d' ' -f1-3 /proc/loadavg)" >"$RAW.seconds"
    RAW=$B/results.raw
}

if [ "${RENDER_ONLY:-0}" != 1 ]; then
    {
        echo "Run $(date -u '+%Y-%m-%d %H:%M UTC'), commit $(git rev-parse --short HEAD 2>/dev/null || echo '?'),"
        echo "$(grep -m1 'model name' /proc/cpuinfo | sed 's/.*: //') x $(nproc) cores,"
        echo "$(awk '/MemTotal/ {printf "%.0f GB", $2 / 1048576}' /proc/meminfo) RAM, Linux $(uname -r), $(cc --version | head -1)."
    } >"$B/results.header"
    [ "$SHADE" = only ] || measure_refine
    [ "$SHADE" = 0 ] || measure_shade
fi

D=$(dirname "$0")
{
    cat "$B/results.header" 2>/dev/null || true
    if [ "$SHADE" != only ] && [ -s "$RAW" ]; then
        awk -v elapsed="$(cat "$RAW.seconds" 2>/dev/null || echo ?)" -f "$D/refine_tables.awk" "$RAW"
    fi
    if [ "$SHADE" != 0 ] && [ -s "$SRAW" ]; then
        awk -v elapsed="$(cat "$SRAW.seconds" 2>/dev/null || echo ?)" -f "$D/shade_tables.awk" "$SRAW"
    fi
} | tee "$B/results.md"
