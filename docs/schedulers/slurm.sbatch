#!/bin/bash
# A cosim sweep as a Slurm job array: each task runs one shard of the grid, and the first task
# submits the merge as a job that waits for the whole array (afterok: it runs only if every
# task succeeded). Submit it from the repository that holds your scenarios, on a file system
# every node shares, with cosim on the PATH:
#   sbatch docs/schedulers/slurm.sbatch
# `--shard slurm` reads SLURM_ARRAY_TASK_ID, _MIN, _MAX and _COUNT: the array may start at any
# id (1-4 below runs shards 0 to 3 of 4) but must be contiguous (no `:step`, no list), or cosim
# refuses it (exit 2) before it runs. Change the grid (--vary) and the array (--array) to yours:
# the merge takes whatever count the array has. A task that fails stops the merge; resubmit it
# alone (sbatch --array=3 ...) and then the merge line below by hand.
#SBATCH --job-name=cosim-sweep
#SBATCH --array=1-4
#SBATCH --cpus-per-task=2
#SBATCH --time=03:00:00
#SBATCH --output=cosim-sweep-%A_%a.log
set -euo pipefail
cosim sweep scenarios/straight.toml --vary speed=0.2:0.8:0.2 --vary mu=0.3,0.4 --shard slurm --out out/sweep
if [ "$SLURM_ARRAY_TASK_ID" = "$SLURM_ARRAY_TASK_MIN" ]; then
  sbatch --dependency=afterok:"$SLURM_ARRAY_JOB_ID" --job-name=cosim-sweep-merge --output=cosim-sweep-merge-%j.log --wrap \
    "cosim sweep-merge out/sweep out/sweep/sweep.shard-*-of-$SLURM_ARRAY_TASK_COUNT.csv"
fi
