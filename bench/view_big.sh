#!/bin/sh
# The viewer on a big mesh: the page's size, and how long software WebGL
# (no GPU here) takes from opening the file to the first finished frame.
#   sh bench/view_big.sh MESH LEVELS [OUTDIR]
# Chromium (SwiftShader): wall time of `chromium --headless --dump-dom` on
# the page minus that on the same mesh at level 0 (browser start-up and the
# libraries), since its virtual time hides the page's own clock.  Firefox
# (Mesa llvmpipe on Xvfb, when installed): the page's own performance.now()
# at the first finished frame (data-ready-ms) and its data decoding.
set -eu
mesh=$1
levels=$2
out=${3:-$(mktemp -d)}
here=$(cd "$(dirname "$0")/.." && pwd)
ss=${SUBSHADE:-$here/build/subshade}
mkdir -p "$out"
"$ss" view "$mesh" -o "$out/big.html" --levels "$levels" 2>/dev/null | sed "s|^.*: |view: |"
"$ss" view "$mesh" -o "$out/small.html" --levels 0 2>/dev/null >/dev/null
echo "html bytes: $(wc -c <"$out/big.html")"
now() { date +%s.%N; }
chrome() {
    rm -rf "$out/profile"
    t0=$(now)
    timeout 600 chromium --headless --no-sandbox --disable-gpu --use-angle=swiftshader \
        --enable-unsafe-swiftshader --disable-background-networking --disable-component-update \
        --disable-sync --no-first-run --disable-extensions --user-data-dir="$out/profile" \
        --window-size=480,480 --hide-scrollbars --virtual-time-budget=600000 \
        --dump-dom "file://$out/$1#ui=0" 2>/dev/null | grep -q 'data-state="ready"' || echo "chromium: $1 not ready" >&2
    t1=$(now)
    echo "$t1 - $t0" | bc
}
if command -v chromium >/dev/null 2>&1; then
    small=$(chrome small.html)
    big=$(chrome big.html)
    echo "chromium: $big s for the page, $small s at level 0: $(echo "$big - $small" | bc) s for the mesh"
fi
if command -v firefox-esr >/dev/null 2>&1 && command -v xvfb-run >/dev/null 2>&1; then
    xvfb-run -a -s '-screen 0 1280x1024x24' env LIBGL_ALWAYS_SOFTWARE=1 \
        python3 "$here/tests/support/firefox_shot.py" 500 500 "file://$out/big.html#ui=0" "$out/firefox.png" 2>/dev/null |
        sed 's/^.* ready_ms/firefox: ready_ms/'
fi
uptime
