#!/usr/bin/env bash
# Builds tests/consumer/project three ways and runs it each time:
#   1. find_package(keeler CONFIG REQUIRED) after cmake --install to a prefix
#      that is then moved elsewhere (the package must be relocatable),
#   2. add_subdirectory(<keeler source>),
#   3. g++ $(pkg-config --cflags keeler) with the moved tree's keeler.pc.
# usage: run.sh <keeler source dir> <scratch dir>
set -euo pipefail
src="$1"
work="$2"
project="$src/tests/consumer/project"
rm -rf "$work"
mkdir -p "$work"

echo "== 1. install to one prefix, move the tree, then find_package from the new place"
cmake -S "$src" -B "$work/keeler-build" -DCMAKE_INSTALL_PREFIX="$work/prefix" \
  -DKEELER_BUILD_TESTS=OFF -DKEELER_BUILD_EXAMPLES=OFF -DKEELER_BUILD_BENCHMARKS=OFF >/dev/null
cmake --install "$work/keeler-build" >/dev/null
test -f "$work/prefix/include/keeler/keeler.hpp"
mv "$work/prefix" "$work/moved"
test ! -e "$work/prefix"
cmake -S "$project" -B "$work/fp" -DCMAKE_PREFIX_PATH="$work/moved" \
  -DKEELER_CONSUMER_MODE=find_package >/dev/null
cmake --build "$work/fp" >/dev/null
"$work/fp/consumer"

echo "== 2. add_subdirectory"
cmake -S "$project" -B "$work/sub" -DKEELER_CONSUMER_MODE=subdirectory \
  -DKEELER_SOURCE_DIR="$src" >/dev/null
cmake --build "$work/sub" >/dev/null
"$work/sub/consumer"

echo "== 3. pkg-config from the moved tree"
export PKG_CONFIG_PATH="$work/moved/share/pkgconfig"
test "$(pkg-config --modversion keeler)" = "$(sed -n 's/^project(keeler VERSION \([0-9.]*\).*/\1/p' "$src/CMakeLists.txt")"
cflags="$(pkg-config --cflags keeler)"
case "$cflags" in
  *"$work/moved/"*) ;;
  *) echo "pkg-config --cflags keeler does not point into the moved tree: $cflags" >&2; exit 1 ;;
esac
# shellcheck disable=SC2086
g++ $cflags "$project/main.cpp" -o "$work/pc-consumer"
"$work/pc-consumer"
echo "all three consumer builds passed"
