#!/bin/sh
# Checks the build dependencies of subshade and, when run as root on Debian,
# installs the missing ones with apt-get.  Called by `make demo` and
# `make test` (and the Python package: python3-dev, -numpy, -pytest);
# OpenSubdiv (libosd-dev, the tests' oracle) is optional here.
set -u
missing=""
have_header() { [ -f "/usr/include/$1" ] || [ -f "/usr/include/x86_64-linux-gnu/$1" ] || [ -f "/usr/include/aarch64-linux-gnu/$1" ]; }
# a library for the linker in any of the usual directories (each tried on its
# own: one `ls` of several paths fails when any of them is missing)
have_lib() {
    for d in /usr/lib/*/ /usr/lib/ /usr/lib64/; do
        [ -e "$d$1" ] && return 0
    done
    return 1
}
command -v cc >/dev/null 2>&1 || missing="$missing gcc"
command -v make >/dev/null 2>&1 || missing="$missing make"
command -v pkg-config >/dev/null 2>&1 || missing="$missing pkg-config"
have_header png.h || have_header libpng16/png.h || missing="$missing libpng-dev"
have_header freetype2/ft2build.h || missing="$missing libfreetype-dev"
have_header zlib.h || missing="$missing zlib1g-dev"
have_lib liblapack.so || missing="$missing liblapack-dev"
[ -f /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf ] || missing="$missing fonts-dejavu-core"
# the Python package (make python, its tests): Debian's interpreter, not one on PATH
py_has() { [ -x /usr/bin/python3 ] && /usr/bin/python3 -c "import $1" 2>/dev/null; }
ls /usr/include/python3*/Python.h >/dev/null 2>&1 || missing="$missing python3-dev"
py_has numpy || missing="$missing python3-numpy"
py_has pytest || missing="$missing python3-pytest"
[ -z "$missing" ] && exit 0
echo "subshade: missing build dependencies:$missing"
if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
    apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y $missing && exit 0
    echo "subshade: apt-get could not install:$missing" >&2
    exit 1
fi
echo "subshade: install them with: sudo apt-get install$missing" >&2
exit 1
