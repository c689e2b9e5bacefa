#!/usr/bin/env bash
# The main job: the Fomalhaut example, Chiang et al. (2009) Steps 1-4 for the
# paper's five planet masses (about 10 minutes on 2 cores), then its figures.
#
#   bash scripts/run.sh                     # the paper: 10^4 parents, 10^8 yr, all models
#   bash scripts/run.sh --preset quick      # a one-minute check of the pipeline
#   bash scripts/run.sh --preset calibrate  # a_pl found for a_half = 133 au (sec. 3.2.2), ~80 min on 2 Zen 3 cores
#   bash scripts/run.sh my_disk.toml        # a run described by your own file
#
# A preset is examples/fomalhaut/<preset>.toml. Arguments go to the program
# (build/examples/fomalhaut --help lists them).
# Output in fomalhaut_out/<preset>/ (report.md, summary.csv, per model
# profiles.csv and .npy states, figures/); finished work is kept there and a
# rerun goes on from it.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/deps.sh" plots
bash "$root/scripts/build.sh" --target fomalhaut
preset=paper
args=("$@")
for ((i = 0; i < ${#args[@]}; i++)); do
  if [[ "${args[$i]}" == "--preset" && $((i + 1)) -lt ${#args[@]} ]]; then preset="${args[$((i + 1))]}"; fi
  if [[ "${args[$i]}" == *.toml ]]; then preset="$(basename "${args[$i]}" .toml)"; fi
done
out="fomalhaut_out/$preset"
for ((i = 0; i < ${#args[@]}; i++)); do
  if [[ "${args[$i]}" == "--out" && $((i + 1)) -lt ${#args[@]} ]]; then out="${args[$((i + 1))]}"; fi
done
"$root/build/examples/fomalhaut" "$@"
if [[ -f "$out/calibration.md" && ! -f "$out/report.md" ]]; then  # a calibration: its table, no figures
  cat "$out/calibration.md"
  exit 0
fi
/usr/bin/python3 "$root/examples/fomalhaut/plots.py" "$out"
cat "$out/report.md"
