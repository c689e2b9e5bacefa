#!/bin/bash
# A Slurm job for keeler's MPI programs: one job over several nodes, one
# rank per core (the particles of a run are split over ranks; threads
# within a rank are optional, see docs/parallel.md). Submit with
#   sbatch docs/slurm/keeler_survey.sbatch
# from the keeler checkout, after `bash scripts/build.sh` on the cluster
# (with the cluster's MPI module loaded, so that CMake finds that MPI).
#SBATCH --job-name=keeler-survey
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=32          # ranks per node: the cores of one node
#SBATCH --cpus-per-task=1             # threads per rank (keeler's own threads, no OpenMP)
#SBATCH --time=24:00:00
#SBATCH --output=keeler-%j.log
#SBATCH --signal=B:TERM@120           # time to spare before the limit
#SBATCH --requeue                     # a preempted job is started again
set -euo pipefail
# Checkpoints and outputs on a file system every node sees (not /tmp).
out=${SCRATCH:-$PWD}/keeler/fomalhaut_grid
# A survey: models shared out to the ranks as they come free; a requeued or
# resubmitted job goes on from the finished models and the checkpoints.
srun --cpu-bind=cores build/examples/survey_mpi examples/survey/fomalhaut_grid.toml --out "$out"
# Or one large ensemble over all ranks (the paper's run, 10^4 parents per
# model; with 10^6 parents use --particles 1000000):
#   srun --cpu-bind=cores build/examples/fomalhaut_mpi --threads "$SLURM_CPUS_PER_TASK" \
#        --out "${SCRATCH:-$PWD}/keeler/fomalhaut"
