#!/bin/sh
# subshade against OpenSubdiv 3.5 (Far), and the shading pipeline against
# refinement plus limit: prints markdown tables (also kept in
# $BUILD/bench/results.md; raw lines in $BUILD/bench/results*.raw).
#
#   make bench                 build the programs and run this
#   sh bench/run.sh            the same (builds first unless SKIP_BUILD=1)
#
# Rows: catmark and loop inputs of 10k and 100k faces (bench/gen_meshes),
# levels 1-3; the shading section at level 3.  Per row:
#   cold   a fresh process per run, COLD_RUNS (3) of each, the peers
#          interleaved, each after a pause of COLD_PAUSE (1) s so that it
#          starts from the same state of the machine; the fastest run of
#          each is kept, peak memory is the process's ru_maxrss:
#            osd   OpenSubdiv's refinement, interpolation and limit
#                  (bench/osd_peer),
#            ours  the same three phases by subshade, one thread
#                  (bench/bench_refine),
#            sub   the whole `subshade subdivide --limit` process: read the
#                  OBJ, refine, limit, write binary PLY (wall time);
#   pair   bench/pair_refine: OpenSubdiv and subshade on one and on two
#          threads take turns in one warm process (at least 4 rounds, then
#          until PAIR_MS (2000) ms are spent); ratios are taken within each
#          process, median of PAIR_RUNS (3) processes;
#   shade  bench/bench_shade: `ss_shade` as `subshade shade` runs it against
#          refinement + limit positions + n_L alone ("base"), cold
#          (COLD_RUNS fresh processes, 1 and 2 threads) and warm (SHADE_RUNS
#          (2) processes that alternate base, shade and shade with n_S
#          everywhere at 1 and 2 threads until SHADE_WARM_MS (4000) ms are
#          spent; ratios within each process, median).
# Knobs: SIZES ("10k 100k"), LEVELS ("1 2 3"), SHADE (1; 0 skips the shading
# section, "only" runs only it), RENDER_ONLY=1 re-prints the last tables.
set -eu
BUILD=${BUILD:-build}
SIZES=${SIZES:-"10k 100k"}
LEVELS=${LEVELS:-"1 2 3"}
SHADE=${SHADE:-1}
COLD_RUNS=${COLD_RUNS:-3}
COLD_PAUSE=${COLD_PAUSE:-1}
PAIR_RUNS=${PAIR_RUNS:-3}
PAIR_MS=${PAIR_MS:-2000}
SHADE_RUNS=${SHADE_RUNS:-2}
SHADE_WARM_MS=${SHADE_WARM_MS:-4000}
B=$BUILD/bench
RAW=$B/results.raw
SRAW=$B/results_shade.raw
D=$(dirname "$0")
# Warm processes keep freed memory resident, so that repeats pay no page faults.
WARM_ENV="MALLOC_MMAP_MAX_=0 MALLOC_TRIM_THRESHOLD_=1099511627776"

if [ "${RENDER_ONLY:-0}" != 1 ]; then
    [ "${SKIP_BUILD:-0}" = 1 ] || make BUILD="$BUILD" bench-programs >&2
    mkdir -p "$B/meshes"
    "$B/gen_meshes" "$B/meshes" >&2
fi

now_ms() { echo $(( $(date +%s%N) / 1000000 )); }

# cold TAG CMD...: one fresh process after the pause; its RESULT line to $RAW.
cold() {
    tag=$1
    shift
    sleep "$COLD_PAUSE"
    line=$("$@")
    echo "tag=$tag mode=cold ${line#RESULT }" >>"$RAW"
}

# cold_subdivide TAG MESH SCHEME LEVEL: the whole command (bench/time_process).
cold_subdivide() {
    cold "$1" "$B/time_process" "$BUILD/subshade" subdivide "$2" -o "$B/out.ply" --scheme "$3" --levels "$4" --limit
    rm -f "$B/out.ply"
}

# warm MODE TAG CMD...: a warm process printing one RESULT line per peer;
# each goes to $RAW as TAG:PEER+THREADS (+cpuC when pinned).
warm() {
    mode=$1 tag=$2 n=$3
    shift 3
    env $WARM_ENV "$@" | while read -r line; do
        peer=$(echo "$line" | sed 's/.* peer=\([^ ]*\) .*/\1/')
        t=$(echo "$line" | sed 's/.* threads=\([0-9]*\) .*/\1/')
        c=$(echo "$line" | sed -n 's/.* cpu=\([0-9]*\) .*/cpu\1/p')
        echo "tag=$tag:$peer$t$c mode=$mode proc=$n ${line#RESULT }" >>"$RAW"
    done
}

# prefault_mb ROW: 3 x the row's largest cold peak, in MB, touched by warm
# processes first (bench/prefault.h); less lets the repeats' fragmented heap
# grow into fresh pages.
prefault_mb() {
    pk=$(grep "^tag=$1:" "$RAW" | sed -n 's/.* peak_kb=\([0-9]*\).*/\1/p' | sort -n | tail -1)
    echo $(( ${pk:-0} * 3 / 1024 + 64 ))
}

stamp() { echo "$(( ($(now_ms) - $1) / 1000 )) s; load average (1, 5, 15 min) before: $2, after: $(cut -d' ' -f1-3 /proc/loadavg)"; }

measure_refine() {
    : >"$RAW"
    load0=$(cut -d' ' -f1-3 /proc/loadavg) start=$(now_ms)
    for size in $SIZES; do
        for scheme in catmark loop; do
            mesh=$B/meshes/${scheme}_$size.obj
            for level in $LEVELS; do
                row="${scheme}_$size/$level"
                echo "== $row" >&2
                i=0
                while [ $i -lt "$COLD_RUNS" ]; do
                    i=$((i + 1))
                    [ -x "$B/osd_peer" ] && cold "$row:osd" "$B/osd_peer" "$mesh" $scheme $level
                    cold "$row:ours" "$B/bench_refine" "$mesh" $scheme $level --threads 1
                    cold_subdivide "$row:sub" "$mesh" $scheme $level
                done
                i=0
                while [ -x "$B/pair_refine" ] && [ $i -lt "$PAIR_RUNS" ]; do
                    i=$((i + 1))
                    warm pair "$row" $i "$B/pair_refine" "$mesh" $scheme $level --budget-ms "$PAIR_MS" \
                        --prefault-mb "$(prefault_mb "$row")" --no-pin
                done
            done
        done
    done
    stamp "$start" "$load0" >"$RAW.seconds"
}

measure_shade() {
    RAW=$SRAW
    : >"$RAW"
    load0=$(cut -d' ' -f1-3 /proc/loadavg) start=$(now_ms)
    for size in $SIZES; do
        for scheme in catmark loop; do
            mesh=$B/meshes/${scheme}_$size.obj
            row="${scheme}_$size/3"
            echo "== shade $row" >&2
            i=0
            while [ $i -lt "$COLD_RUNS" ]; do
                i=$((i + 1))
                for what in base shade; do
                    for t in 1 2; do
                        cold "$row:$what$t" "$B/bench_shade" "$mesh" $scheme 3 $what --threads $t
                    done
                done
            done
            i=0
            while [ $i -lt "$SHADE_RUNS" ]; do
                i=$((i + 1))
                warm warm "$row" $i "$B/bench_shade" "$mesh" $scheme 3 alternate --threads 2 \
                    --budget-ms "$SHADE_WARM_MS" --prefault-mb "$(prefault_mb "$row")"
            done
        done
    done
    stamp "$start" "$load0" >"$RAW.seconds"
    RAW=$B/results.raw
}

if [ "${RENDER_ONLY:-0}" != 1 ]; then
    {
        echo "Run $(date -u '+%Y-%m-%d %H:%M UTC'), commit $(git rev-parse --short HEAD 2>/dev/null || echo '?'),"
        echo "$(grep -m1 'model name' /proc/cpuinfo | sed 's/.*: //') x $(nproc) cores,"
        echo "$(awk '/MemTotal/ {printf "%.0f GB", $2 / 1048576}' /proc/meminfo) RAM, Linux $(uname -r), $(cc --version | head -1);"
        echo "transparent huge pages: $(cat /sys/kernel/mm/transparent_hugepage/enabled 2>/dev/null || echo '?'), defrag $(cat /sys/kernel/mm/transparent_hugepage/defrag 2>/dev/null || echo '?')."
    } >"$B/results.header"
    [ "$SHADE" = only ] || measure_refine
    [ "$SHADE" = 0 ] || measure_shade
fi

{
    cat "$B/results.header" 2>/dev/null || true
    if [ "$SHADE" != only ] && [ -s "$RAW" ]; then
        awk -v elapsed="$(cat "$RAW.seconds" 2>/dev/null || echo ?)" -f "$D/refine_tables.awk" "$RAW"
    fi
    if [ "$SHADE" != 0 ] && [ -s "$SRAW" ]; then
        awk -v elapsed="$(cat "$SRAW.seconds" 2>/dev/null || echo ?)" -f "$D/shade_tables.awk" "$SRAW"
    fi
} | tee "$B/results.md"
