#!/bin/sh
# Rendering benchmark: subshade's software renderer against Mesa's llvmpipe
# (EGL surfaceless + OpenGL ES 3), same scenes, same camera, same run.
#
#   sh bench/run_render.sh          catmark_10k and loop_10k at levels 2 and 4
#   FRAMES=9 sh bench/run_render.sh more frames per row (default 5)
#
# Scenes: bench/gen_meshes inputs shaded to level L (limit positions and
# n_L), polygons fanned into triangles.  Frames: 1024x1024; subshade with 4
# samples per pixel (2x2 supersampling; working memory reused from frame to
# frame); llvmpipe with 4x MSAA (resolved by a blit), and with 2x2
# supersampling (a 2048x2048 buffer filtered down) - the same per-sample work.
# Each row is its own process; "min" and "median" are over the frames after
# the first; "cpu" is the process CPU time of the fastest frame (all threads).
# llvmpipe's thread count is LP_NUM_THREADS.  Prints a markdown table and
# writes it to $BUILD/bench/render_results.md.
set -eu
BUILD=${BUILD:-build}
FRAMES=${FRAMES:-5}
B=$BUILD/bench
[ "${SKIP_BUILD:-0}" = 1 ] || make BUILD="$BUILD" "$B/bench_render" "$B/render_peer" "$B/gen_meshes" >&2
mkdir -p "$B/meshes"
[ -f "$B/meshes/catmark_10k.obj" ] || "$B/gen_meshes" "$B/meshes" >&2
export EGL_PLATFORM=surfaceless LIBGL_ALWAYS_SOFTWARE=1
RAW=$B/render_results.raw
: >"$RAW"
for spec in catmark_10k:2 catmark_10k:4 loop_10k:2 loop_10k:4; do
    mesh=${spec%%:*} level=${spec##*:}
    for t in 1 2; do
        echo "== $mesh L$level threads $t" >&2
        echo "mesh=$mesh level=$level $("$B/bench_render" "$B/meshes/$mesh.obj" "$level" --threads "$t" --frames "$FRAMES")" >>"$RAW"
        echo "mesh=$mesh level=$level $(LP_NUM_THREADS=$t "$B/render_peer" "$B/meshes/$mesh.obj" "$level" --aa msaa --frames "$FRAMES")" >>"$RAW"
        echo "mesh=$mesh level=$level $(LP_NUM_THREADS=$t "$B/render_peer" "$B/meshes/$mesh.obj" "$level" --aa ssaa --frames "$FRAMES")" >>"$RAW"
    done
done
OUT=$B/render_results.md
{
    echo "| input | level | triangles | threads | renderer | min ms | median ms | cpu ms | first ms |"
    echo "|---|---|---|---|---|---|---|---|---|"
    sed -e 's/RESULT //' -e 's/renderer="[^"]*" //' "$RAW" | awk '{
        for (i = 1; i <= NF; i++) { split($i, kv, "="); v[kv[1]] = kv[2] }
        name = v["peer"] == "subshade" ? "subshade 2x2 SSAA" : v["peer"] == "llvmpipe-msaa4" ? "llvmpipe 4x MSAA" : "llvmpipe 2x2 SSAA"
        printf "| %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", v["mesh"], v["level"], v["tris"], v["threads"], name, v["min_ms"], v["median_ms"], v["cpu_min_ms"], v["first_ms"]
    }'
} | tee "$OUT"
echo "load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)" | tee -a "$OUT"
