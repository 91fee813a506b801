#!/usr/bin/env bash
# Submits a sharded render of a list of scenes to Slurm: an array of N tasks
# (render_array.sbatch) and a merge of their reports that waits for the array
# (merge_reports.sbatch). docs/scale.md explains the recipe.
#   bench/slurm/submit.sh [-n N] [--wait] [--logs DIR] GLTF_PREVIEW LIST OUT_DIR REPORT_DIR [render options...]
# Prints the two job ids ("ARRAY MERGE"); --wait returns when the merge has run, with its
# exit code (0: every shard report merged; the merged report's summary.exit_code is the
# batch's). OUT_DIR, REPORT_DIR and LIST must be on storage every node sees.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
n=4 wait=() logs=
while (( $# )); do
  case "$1" in
    -n) n=$2; shift 2 ;;
    --wait) wait=(--wait); shift ;;
    --logs) logs=$2; shift 2 ;;
    *) break ;;
  esac
done
if (( $# < 4 )); then
  sed -n '2,9p' "${BASH_SOURCE[0]}" >&2
  exit 1
fi
cli=$1 list=$2 out=$3 reports=$4
shift 4
logs=${logs:-$reports}
mkdir -p "$out" "$reports" "$logs"
array=$(sbatch --parsable --array="0-$(( n - 1 ))" --output="$logs/render-%A_%a.out" \
          "$here/render_array.sbatch" "$cli" "$list" "$out" "$reports" "$@")
array=${array%%;*}
merge=$(sbatch --parsable "${wait[@]}" --dependency="afterany:$array" --output="$logs/merge-%j.out" \
          "$here/merge_reports.sbatch" "$cli" "$reports" "$n" "$reports/all.json") || {
  code=$?
  echo "$array ${merge%%;*}"
  exit $code
}
echo "$array ${merge%%;*}"
