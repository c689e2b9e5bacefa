#!/usr/bin/env bash
# The survey example in one process (examples/survey): its config errors
# name the file, the key and the rule (exit 2); the small survey runs its
# three planets at 15 au, reports the three inside the star (exit 3), and
# a heavier planet clears more of the belt (the chaotic zone grows as
# mu^(2/7): fewer survivors for 0.3, 1, 3 M_J).
#   survey.sh build/examples/survey examples/survey WORK
set -euo pipefail
prog=$1 configs=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }

# bad CONFIG_TEXT EXPECTED...: the survey refuses it with exit 2 and a
# message holding every EXPECTED string.
n=0
bad() {
  local text=$1
  shift
  n=$((n + 1))
  local f="$work/bad$n.toml" rc=0
  printf '%s\n' "$text" >"$f"
  "$prog" "$f" --out "$work/bad$n" >"$work/bad$n.log" 2>&1 || rc=$?
  [ "$rc" -eq 2 ] || { cat "$work/bad$n.log"; fail "config $n: exit $rc, not 2"; }
  for want in "$f" "$@"; do
    grep -qF -- "$want" "$work/bad$n.log" || { cat "$work/bad$n.log"; fail "config $n: no '$want' in the message"; }
  done
  echo "config $n refused: $(head -1 "$work/bad$n.log")"
}
good=$(cat "$configs/small.toml")
bad "${good/particles = 300/partcles = 300}" "unknown key 'belt.partcles'"
bad "${good/t_end = 3e5/t_end = -3e5}" "run.t_end = -300000" "must be a number of years"
bad "${good/planet_e = \[0.05\]/planet_e = [0.05, 1.2]}" "grid.planet_e[1] = 1.2" "must be in [0, 1)"
bad "${good/mass = 1.0 /}" "star.mass is missing" "M_sun"
bad "${good/dt = 2.0 /dt = \"two\"}" "run.dt must be a number"
bad "${good/\[grid\]/[grid}" "parsing table header"
bad "${good/seed = \[1\]/seed = [1.5]}" "grid.seed" "whole number"

rc=0
"$prog" "$configs/small.toml" --out "$work/small" >"$work/small.log" 2>&1 || rc=$?
[ "$rc" -eq 3 ] || { cat "$work/small.log"; fail "the small survey exited with $rc, not 3 (three models fail)"; }
/usr/bin/python3 - "$work/small/summary.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 6, rows
ok = [r for r in rows if r["status"] == "ok"]
bad = [r for r in rows if r["status"] == "failed"]
assert [float(r["planet_a"]) for r in ok] == [15.0] * 3, ok
assert all("inside the star" in r["message"] and float(r["planet_a"]) == 0.002 for r in bad), bad
surv = [int(r["survivors"]) for r in ok]
for r in ok:
    assert int(r["survivors"]) + int(r["removed_hill"]) + int(r["removed_far"]) == 300, r
assert surv[0] > surv[1] > surv[2], f"survivors for 0.3, 1, 3 M_J: {surv}: a heavier planet must clear more"
print("small survey:", surv, "survivors of 300 for 0.3, 1, 3 M_J; 3 models inside the star reported")
PY
