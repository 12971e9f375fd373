#!/bin/bash
# `holoplan bench` as a Slurm job array: array task I of N runs shard I/N into BENCH_OUT/shard-I.
# The bench options are this script's arguments (everything but --shard and --out, which it adds):
#
#   sbatch --array=1-8 benchmarks/slurm/bench_array.sbatch \
#       --maps maps/a.yaml maps/b.map@0.1 --vehicle vehicles/factory-agv.yaml \
#       --planners holoplan,RRTConnect,BIT* --queries auto:20 --runs 5 --time-limit 1
#   sbatch --dependency=afterok:JOBID --wrap 'holoplan bench merge --out bench-JOBID/merged bench-JOBID/shard-*'
#
# Environment: HOLOPLAN (the binary; default `holoplan` on PATH), BENCH_OUT (default bench-JOBID in the
# submission folder; it must be on a file system every node sees). The array's size is N: give every
# task of `--array=1-N` (a task re-run, by hand or by --requeue, resumes its shard where it stopped).
# holoplan replaces this shell (exec), so Slurm's SIGTERM at the time limit reaches it: it stops the
# run in progress, rebuilds the shard's summary from the runs it finished and exits 130.
#SBATCH --job-name=holoplan-bench
#SBATCH --cpus-per-task=1
#SBATCH --mem=4G
#SBATCH --time=02:00:00
#SBATCH --output=holoplan-bench-%A_%a.out
set -euo pipefail

if [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then
  echo "bench_array.sbatch: not an array task; submit it with sbatch --array=1-N" >&2
  exit 2
fi
task_min=${SLURM_ARRAY_TASK_MIN:-1}
count=${SLURM_ARRAY_TASK_COUNT:-$((SLURM_ARRAY_TASK_MAX - task_min + 1))}
shard=$((SLURM_ARRAY_TASK_ID - task_min + 1))
out=${BENCH_OUT:-bench-${SLURM_ARRAY_JOB_ID}}

# The BLAS and OpenMP libraries under Ipopt may start a thread per core of the node; one keeps each
# task within its --cpus-per-task, so that its times are comparable with the other tasks'.
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-1} OPENBLAS_NUM_THREADS=${OPENBLAS_NUM_THREADS:-1}
exec "${HOLOPLAN:-holoplan}" bench "$@" --no-progress --shard "$shard/$count" --out "$out/shard-$shard"
