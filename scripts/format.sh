#!/usr/bin/env bash
# Formats keeler's C++ files with clang-format 16 (.clang-format).
#   bash scripts/format.sh           # in place
#   bash scripts/format.sh --check   # CI: fails, listing the files, if any would change
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
fmt=${CLANG_FORMAT:-clang-format-16}
mapfile -t files < <(git ls-files '*.hpp' '*.cpp')
if [ "${1:-}" = --check ]; then
  bad=()
  for f in "${files[@]}"; do
    "$fmt" --dry-run -Werror "$f" >/dev/null 2>&1 || bad+=("$f")
  done
  if [ ${#bad[@]} -ne 0 ]; then
    echo "not formatted (run bash scripts/format.sh):" >&2
    printf '  %s\n' "${bad[@]}" >&2
    exit 1
  fi
  echo "formatting: ${#files[@]} files as .clang-format says"
else
  "$fmt" -i "${files[@]}"
fi
