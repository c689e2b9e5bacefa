#!/usr/bin/env bash
# The MPI layer against one process, byte for byte.
#
#   run.sh ensemble MPIEXEC tests/mpi_ensemble WORK
#     Wisdom-Holman (planets integrated on every rank) and Bulirsch-Stoer
#     runs of tests/mpi/mpi_ensemble.cpp under mpirun -np 1, 2, 3 (and 2
#     ranks x 2 threads) against run_checkpointed in one process: survivors,
#     removal records, the binned profile and the observer's snapshots
#     identical. Then a job on 2 ranks killed with SIGKILL mid-run, restarted
#     on 3 ranks, and again on 1: identical survivors, removals and profile.
#   run.sh fomalhaut MPIEXEC examples/fomalhaut_mpi WORK
#     the Fomalhaut example (a small run of two models) under mpirun -np 2, 3
#     against the one-process build: every output file identical.
#   run.sh survey MPIEXEC examples/survey CONFIG_DIR WORK
#     the survey example's small grid (one model with its planet inside the
#     star) in one process and under mpirun -np 1, 2, 3: every model's files
#     and the summary identical, the bad model reported and the others done;
#     a survey killed mid-run and restarted on another rank count: the same.
set -euo pipefail
what=$1 mpiexec=$2 prog=$3
shift 3
mpi=("$mpiexec")
if [ "$(id -u)" -eq 0 ]; then mpi+=(--allow-run-as-root); fi
mpi+=(--oversubscribe)  # 3 ranks on the 2 cores here
# No cross-memory attach between ranks in containers without ptrace rights.
export OMPI_MCA_btl_vader_single_copy_mechanism=none
fail() { echo "FAIL: $*" >&2; exit 1; }
same_files() {  # same_files A B file...
  local a=$1 b=$2
  shift 2
  for f in "$@"; do
    cmp -s "$a/$f" "$b/$f" || fail "$a/$f and $b/$f differ"
  done
}
py=/usr/bin/python3
rows() { "$py" -c "import numpy, sys; print(numpy.load(sys.argv[1]).shape[0])" "$1"; }

# kill_rank_when TEST ARG KEY: waits (up to 120 s) until `TEST ARG` holds,
# then SIGKILLs one rank process (not mpirun) whose command line has KEY.
kill_rank_when() {
  local test=$1 arg=$2 key=$3 name
  name=$(basename "$prog")
  for _ in $(seq 1200); do
    if "$test" "$arg"; then
      for pid in $(pgrep -f -- "$key" || true); do
        if [ "$(cat "/proc/$pid/comm" 2>/dev/null)" = "${name:0:15}" ]; then
          kill -KILL "$pid"
          echo "killed rank process $pid"
          return 0
        fi
      done
    fi
    sleep 0.1
  done
  fail "the run never reached the point to kill it at ($test $arg)"
}
# The run with checkpoint directory $1 has written shares of chunk 8 or later.
# run_and_kill LOG FINAL TEST ARG KEY command...: runs the command in the
# background, SIGKILLs one of its ranks when `TEST ARG` holds, and checks
# that the job failed before it wrote FINAL (else the test proves nothing).
run_and_kill() {
  local log=$1 final=$2 test=$3 arg=$4 key=$5 rc=0 job
  shift 5
  "$@" >"$log" 2>&1 &
  job=$!
  kill_rank_when "$test" "$arg" "$key"
  wait "$job" || rc=$?
  [ "$rc" -ne 0 ] || fail "the killed job exited with 0"
  [ ! -e "$final" ] || fail "the killed job finished before the kill ($final exists): the test proves nothing"
}
test_done() { [ -e "$1" ]; }
past_chunk_8() {
  local k
  k=$(find "$1" -maxdepth 1 -name 'c[0-9]*' -printf '%f\n' 2>/dev/null | tr -d c | sort -n | tail -1)
  [ -n "$k" ] && [ "$k" -ge 8 ]
}

case "$what" in
ensemble)
  work=$1
  rm -rf "$work"
  mkdir -p "$work"
  outs=(particles.npy removals.npy profile.npy observed.npy)
  for kind in wh bs; do
    ref="$work/$kind-serial"
    "$prog" serial "$kind" "$ref" "$ref.ckpt"
    n=$(rows "$ref/particles.npy") r=$(rows "$ref/removals.npy")
    echo "$kind: one process: $n survivors, $r removals, $(rows "$ref/observed.npy") observed rows"
    [ "$n" -gt 0 ] && [ "$r" -gt 0 ] || fail "$kind: the reference run must keep some particles and remove some"
    for np in 1 2 3; do
      d="$work/$kind-np$np"
      "${mpi[@]}" -np "$np" "$prog" mpi "$kind" "$d" "$d.ckpt"
      same_files "$ref" "$d" "${outs[@]}"
      echo "$kind: -np $np identical to one process"
    done
    d="$work/$kind-np2-t2"
    "${mpi[@]}" -np 2 "$prog" mpi "$kind" "$d" "$d.ckpt" 2
    same_files "$ref" "$d" "${outs[@]}"
    echo "$kind: -np 2 with 2 threads each identical"
    # A finished run run again reads its checkpoint and computes nothing.
    "${mpi[@]}" -np 3 "$prog" mpi "$kind" "$d.again" "$d.ckpt" 2
    same_files "$ref" "$d.again" particles.npy removals.npy profile.npy
  done

  # Killed mid-run on 2 ranks, restarted on 3, then the finished run on 1.
  d="$work/wh-killed"
  run_and_kill "$work/killed.log" "$d/particles.npy" past_chunk_8 "$d.ckpt" "$d.ckpt" \
    "${mpi[@]}" -np 2 "$prog" mpi wh "$d" "$d.ckpt" 1 150
  "${mpi[@]}" -np 3 "$prog" mpi wh "$d" "$d.ckpt"
  same_files "$work/wh-serial" "$d" particles.npy removals.npy profile.npy
  echo "wh: killed on 2 ranks, restarted on 3: identical"
  "${mpi[@]}" -np 1 "$prog" mpi wh "$d.np1" "$d.ckpt"
  same_files "$work/wh-serial" "$d.np1" particles.npy removals.npy profile.npy
  echo "wh: its checkpoint read back on 1 rank: identical"
  ;;
survey)
  configs=$1 work=$2
  serial=${prog%_mpi}
  rm -rf "$work"
  mkdir -p "$work"
  cfg="$configs/small.toml"
  run_survey() {  # run_survey OUT command...: the survey must end with status 3 (some models failed)
    local out=$1 rc=0
    shift
    "$@" "$cfg" --out "$out" >"$out.log" 2>&1 || rc=$?
    [ "$rc" -eq 3 ] || { cat "$out.log"; fail "survey into $out exited with $rc, not 3 (models failed)"; }
  }
  compare_survey() {
    same_files "$1" "$2" summary.csv
    for m in "$1"/model_*/; do
      m=$(basename "$m")
      [ -e "$1/$m/result.csv" ] || continue
      same_files "$1/$m" "$2/$m" survivors.npy removals.npy result.csv
    done
  }
  ref="$work/serial"
  run_survey "$ref" "$serial"
  ok=$(grep -c ',ok,' "$ref/summary.csv" || true)
  bad=$(grep -c ',failed,.*inside the star' "$ref/summary.csv" || true)
  [ "$ok" -eq 3 ] && [ "$bad" -eq 3 ] || fail "the summary must have 3 models run and 3 inside the star, has $ok and $bad"
  echo "survey: one process: $ok models ran, $bad reported inside the star"
  for np in 1 2 3; do
    run_survey "$work/np$np" "${mpi[@]}" -np "$np" "$prog"
    compare_survey "$ref" "$work/np$np"
    echo "survey: -np $np identical to one process"
  done
  # Killed on 2 ranks once the first model is done, restarted on 3.
  d="$work/killed"
  mkdir -p "$d"
  run_and_kill "$d.log" "$d/summary.csv" test_done "$d/model_0/result.csv" "$d" \
    "${mpi[@]}" -np 2 "$prog" "$cfg" --out "$d"
  run_survey "$d" "${mpi[@]}" -np 3 "$prog"
  compare_survey "$ref" "$d"
  echo "survey: killed on 2 ranks, restarted on 3: identical"
  ;;
fomalhaut)
  work=$1
  serial=${prog%_mpi}
  rm -rf "$work"
  mkdir -p "$work"
  args=(--preset paper --experiments off --particles 300 --t-age 2e5 --chunk 5e4 --t-col 2e3 --models 1,10)
  "$serial" "${args[@]}" --out "$work/serial" >"$work/serial.log"
  for np in 2 3; do
    d="$work/np$np"
    "${mpi[@]}" -np "$np" "$prog" "${args[@]}" --out "$d" >"$d.log"
    for m in M1 M10; do
      same_files "$work/serial/$m" "$d/$m" parents.npy parents_start.npy profiles.csv parents_averaged.csv resonances.csv \
        trajectory_beta0.1.npy $(cd "$work/serial/$m" && ls grains_beta*.npy)
    done
    # summary.csv: all but the wall times (its last two columns)
    cmp -s <(cut -d, -f1-22 "$work/serial/summary.csv") <(cut -d, -f1-22 "$d/summary.csv") ||
      fail "summary.csv of $d differs from one process's"
    [ "$(head -1 "$work/serial/summary.csv" | cut -d, -f23)" = seconds_step1 ] || fail "summary.csv's columns moved"
    echo "fomalhaut: -np $np identical to one process"
  done
  ;;
*)
  fail "unknown test '$what'"
  ;;
esac
echo "all identical"
