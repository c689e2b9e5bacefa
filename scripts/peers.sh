#!/usr/bin/env bash
# keeler and REBOUND side by side on this machine, written to docs/peers.md.
# Usage: scripts/peers.sh <REBOUND source tree> [rounds]   (default 3 rounds,
# about a minute each on 2 cores). How to get REBOUND's source: docs/peers.md.
# The runs alternate (REBOUND, keeler, ...) and the page shows medians over
# the rounds; run it on an otherwise idle machine. The raw output stays in
# build-peers/peers.jsonl.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
rebound="${1:?usage: scripts/peers.sh <REBOUND source tree> [rounds]}"
rounds="${2:-3}"
bash "$root/scripts/deps.sh"
cmake -S "$root" -B "$root/build-peers" -DCMAKE_BUILD_TYPE=Release -DKEELER_REBOUND_SOURCE="$(cd "$rebound" && pwd)" \
  -DKEELER_BUILD_TESTS=OFF -DKEELER_BUILD_EXAMPLES=OFF -DKEELER_WITH_MPI=OFF >/dev/null
cmake --build "$root/build-peers" -j "$(nproc)" --target rebound_side_by_side
out="$root/build-peers/peers.jsonl"
# REBOUND prints its warnings on stdout too: keep the JSON lines only.
"$root/build-peers/benchmarks/peers/rebound_side_by_side" "$rounds" 2>/dev/null | grep '^{' >"$out"
/usr/bin/python3 "$root/scripts/peer_tables.py" "$out" >"$root/docs/peers.md"
echo "wrote docs/peers.md from $out"
