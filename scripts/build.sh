#!/usr/bin/env bash
# Configures and builds keeler's tests, examples and benchmarks in build/.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/deps.sh"
# KEELER_CMAKE_ARGS: extra configure options (CI: -DKEELER_WERROR=ON).
# shellcheck disable=SC2086
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release ${KEELER_CMAKE_ARGS:-} >/dev/null
cmake --build "$root/build" -j "$(nproc)" "$@"
