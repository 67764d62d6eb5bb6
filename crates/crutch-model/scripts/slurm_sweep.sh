#!/usr/bin/env bash
# A crutch-model sweep as a Slurm job array: each array task solves one
# shard of the grid (a set of chains, warm-started exactly as in the whole
# sweep) into its own directory; a dependent job merges them.
#
#   sbatch --array=1-8 crates/crutch-model/scripts/slurm_sweep.sh
#   sbatch --dependency=afterok:<array job id> --wrap \
#     "crutch-model sweep merge results/grid/shard-* --out results/grid"
#
# A task that is interrupted (time limit, preemption) resumes where it
# stopped when resubmitted: finished points are read back from the shard's
# sweep.jsonl. Any array-job engine works the same way: run task K of N as
# `--shard K/N` with its own --out.
#SBATCH --job-name=crutch-sweep
#SBATCH --cpus-per-task=2
#SBATCH --time=04:00:00
set -euo pipefail
N=${SLURM_ARRAY_TASK_COUNT:?run as a job array (sbatch --array=1-N)}
K=${SLURM_ARRAY_TASK_ID:?run as a job array (sbatch --array=1-N)}
OUT=${OUT:-results/grid}
export RAYON_NUM_THREADS=${SLURM_CPUS_PER_TASK:-2}
crutch-model sweep \
  --param model.crutch_shortening_m=0.02:0.06:9 \
  --param model.body_mass_kg=60:90:4 \
  --param model.n_hip=0:4:5 \
  --shard "$K/$N" --out "$OUT/shard-$K"
