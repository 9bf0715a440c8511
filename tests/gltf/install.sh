#!/bin/sh
# Installs the Khronos glTF-Validator pinned in tests/gltf/package-lock.json
# into OUT_DIR/npm with `npm ci`, for tests/test_gltf.c.  Without node and
# npm (or when npm ci fails) it says so and leaves nothing: the tests then
# skip with that reason.  usage: sh tests/gltf/install.sh OUT_DIR
set -u
out=$1
src=$(dirname "$0")
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
    echo "subshade: glTF-Validator not installed: node and npm not found (Debian: apt-get install nodejs npm)" >&2
    exit 0
fi
mkdir -p "$out/npm"
if cmp -s "$src/package-lock.json" "$out/npm/package-lock.json" && [ -f "$out/npm/node_modules/gltf-validator/package.json" ]; then
    exit 0
fi
cp "$src/package.json" "$src/package-lock.json" "$out/npm/"
(cd "$out/npm" && npm ci --ignore-scripts --no-audit --no-fund) || {
    rm -rf "$out/npm/package-lock.json" "$out/npm/node_modules"
    echo "subshade: glTF-Validator not installed: npm ci of tests/gltf/package-lock.json failed" >&2
}
exit 0
