#!/usr/bin/env bash
# The job after a render array (submit.sh makes it depend on the array with afterany, so it
# runs whether or not every task succeeded): one report from the N shard reports.
#   sbatch --dependency=afterany:ARRAY_JOB merge_reports.sbatch GLTF_PREVIEW REPORT_DIR N ALL.json
# A shard that left no report is named on stderr and makes this job exit 2 (the merged report
# of the others is written all the same, with the missing ones listed).
#SBATCH --job-name=gltf-preview-merge
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
set -euo pipefail
if (( $# != 4 )); then
  echo "usage: sbatch $0 GLTF_PREVIEW REPORT_DIR N ALL.json" >&2
  exit 1
fi
cli=$1 reports=$2 n=$3 all=$4
shards=()
for (( k = 0; k < n; ++k )); do shards+=("$reports/shard-$k.json"); done
exec "$cli" report merge "${shards[@]}" -o "$all"
