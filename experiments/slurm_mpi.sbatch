#!/bin/bash
# An example Slurm batch script for kickbench under MPI (docs/mpi.md): one rank per node, a
# trial thread per core, rank 0 writes the results. Submit from the checkout (on a file
# system every node sees), after building it (make build-cli):
#   sbatch --nodes=4 experiments/slurm_mpi.sbatch experiments/table3.toml results/table3
# Resubmitting the same command resumes an unfinished run (any number of nodes).
#SBATCH --job-name=kickbench
#SBATCH --nodes=2
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=16
#SBATCH --time=02:00:00
#SBATCH --output=kickbench-%j.log
set -euo pipefail
SUITE=${1:?usage: sbatch experiments/slurm_mpi.sbatch SUITE.toml OUT}
OUT=${2:?usage: sbatch experiments/slurm_mpi.sbatch SUITE.toml OUT}
cd "${SLURM_SUBMIT_DIR:-.}"
# --kill-on-bad-exit: a task that dies ends the job at once (otherwise the other ranks end it
# after KICKBENCH_MPI_TIMEOUT_S of silence). --cpu-bind=none: the rank's threads may use
# every core Slurm gave it.
srun --kill-on-bad-exit=1 --mpi=pmix --cpu-bind=none \
  build/kickbench run "$SUITE" --mpi --threads "${SLURM_CPUS_PER_TASK:-0}" --out "$OUT"
