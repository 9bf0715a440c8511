#!/bin/sh
# The memory estimate of each command (what --max-memory is compared with)
# against the peak resident memory of the same command, on the benchmark
# meshes and on extreme faces and valences.  Prints a Markdown table.
#
#   sh bench/budget.sh          (after `make bench`; BUILD=build by default)
set -eu
B=${BUILD:-build}
S=$B/subshade
D=$(mktemp -d)
trap 'rm -rf "$D"' EXIT
"$B/bench/gen_meshes" "$D" >/dev/null
# one 60000-gon, and a disc of 20000 triangles around one vertex of valence 20000
awk 'BEGIN { k = 60000; for (i = 0; i < k; i++) printf "v %.9f %.9f 0\n", cos(6.283185307179586 * i / k), sin(6.283185307179586 * i / k);
             printf "f"; for (i = 1; i <= k; i++) printf " %d", i; printf "\n" }' >"$D/ngon_60000.obj"
awk 'BEGIN { k = 20000; print "v 0 0 1"; for (i = 0; i < k; i++) printf "v %.9f %.9f 0\n", cos(6.283185307179586 * i / k), sin(6.283185307179586 * i / k);
             for (i = 0; i < k; i++) printf "f 1 %d %d\n", i + 2, (i + 1) % k + 2 }' >"$D/fan_20000.obj"
# a 40x40 grid with a texture coordinate at every vertex, and the same with its middle row and
# column of edges infinitely sharp (sector tables, the face-varying channel)
grid() { awk -v crease=$1 'BEGIN { n = 40
    for (j = 0; j <= n; j++) for (i = 0; i <= n; i++) printf "v %g %g 0\nvt %g %g\n", i / n, j / n, i / n, j / n
    for (j = 0; j < n; j++) for (i = 0; i < n; i++) { a = j * (n + 1) + i + 1; b = a + 1; c = b + n + 1; d = a + n + 1
        printf "f %d/%d %d/%d %d/%d %d/%d\n", a, a, b, b, c, c, d, d }
    for (i = 0; crease && i < n; i++) { a = n / 2 * (n + 1) + i; b = i * (n + 1) + n / 2
        printf "t crease 2/1/0 %d %d 10\nt crease 2/1/0 %d %d 10\n", a, a + 1, b, b + n + 1 } }'; }
grid 0 >"$D/uv_grid_40.obj"
grid 1 >"$D/sharp_uv_grid_40.obj"

row() { # CMD MESH OUT ARGS...: estimate (from a refusal) and peak (a full run)
    cmd=$1 mesh=$2 out=$3
    shift 3
    small=$(($(stat -c %s "$D/$mesh.obj") + 1024))
    est=$("$S" "$cmd" "$D/$mesh.obj" -o "$D/$out" "$@" --max-memory $small 2>&1 |
        sed -n 's/.*would need about \([0-9.]*\) \([KMG]\)iB.*/\1 \2/p' |
        awk '{ print $2 == "G" ? $1 * 1024 : $2 == "K" ? $1 / 1024 : $1 }')
    /usr/bin/time -f %M -o "$D/peak" "$S" "$cmd" "$D/$mesh.obj" -o "$D/$out" "$@" --no-fsync >/dev/null 2>&1 ||
        /usr/bin/time -f %M -o "$D/peak" "$S" "$cmd" "$D/$mesh.obj" -o "$D/$out" "$@" >/dev/null 2>&1
    peak=$(tail -1 "$D/peak")
    echo "$cmd $mesh $* $est $peak" | awk '{ p = $NF / 1024; e = $(NF - 1); $NF = ""; $(NF - 1) = "";
        printf "| %s | %.1f | %.1f | %.2f |\n", $0, e, p, e / p }'
}

echo "| job | estimate MiB | peak MiB | estimate / peak |"
echo "|---|---:|---:|---:|"
for m in catmark_10k catmark_100k loop_10k loop_100k fan_20000; do
    for L in 1 2 3; do
        row subdivide $m o.ply --levels $L
        row subdivide $m o.ply --levels $L --limit
        row shade $m o.ply --levels $L
        row shade $m o.ply --levels $L --all-fields
    done
done
for m in catmark_100k loop_100k; do
    row render $m o.png --levels 3
    row compare $m o.png --levels 2 --size 256x256 --fields nL,A3 --sweep p=0.5,1,2,4
done
row render catmark_10k o.png --levels 2 --size 2048x2048 --samples 16
row subdivide ngon_60000 o.obj --levels 1
row shade ngon_60000 o.ply --levels 1
for m in uv_grid_40 sharp_uv_grid_40; do
    row subdivide $m o.ply --levels 4
    row subdivide $m o.ply --levels 4 --limit
    row shade $m o.ply --levels 4
    row shade $m o.ply --levels 4 --all-fields
    row compare $m o.png --levels 3 --size 256x256
    row view $m o.html --levels 4
done
