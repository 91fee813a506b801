#!/usr/bin/env bash
# One task of a Slurm job array: gltf-preview renders its share of a list of scenes.
#   sbatch --array=0-(N-1) render_array.sbatch GLTF_PREVIEW LIST OUT_DIR REPORT_DIR [render options...]
# Task K of N renders the inputs whose relative path hashes to K (--shard), skips those whose
# output is up to date (--skip-unchanged) and writes REPORT_DIR/shard-K.json. Outputs,
# reports and the task's manifest are renamed into place: a task that is killed or
# pre-empted leaves every file whole, and its re-run redoes only what is missing.
# submit.sh submits this array and the dependent merge (merge_reports.sbatch) together.
#SBATCH --job-name=gltf-preview
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
set -euo pipefail
if (( $# < 4 )); then
  echo "usage: sbatch --array=0-(N-1) $0 GLTF_PREVIEW LIST OUT_DIR REPORT_DIR [render options...]" >&2
  exit 1
fi
cli=$1 list=$2 out=$3 reports=$4
shift 4
k=${SLURM_ARRAY_TASK_ID:?not a task of a job array (sbatch --array)}
# SLURM_ARRAY_TASK_COUNT is the number of tasks; an array from 0 to N-1 has N.
n=${SLURM_ARRAY_TASK_COUNT:-$(( SLURM_ARRAY_TASK_MAX + 1 ))}
mkdir -p "$out" "$reports"
exec "$cli" render "@$list" --out-dir "$out" --shard "$k/$n" --skip-unchanged \
  --report "$reports/shard-$k.json" -q "$@"
