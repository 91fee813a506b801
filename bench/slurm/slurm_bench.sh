#!/usr/bin/env bash
# Throughput across the engine (docs/scale.md): thumbnails per second of a Slurm job array
# (bench/slurm/submit.sh, TASKS tasks, on a one-node cluster started here with
# local_cluster.sh) against one batch process (-j 1) over the same files, alternating; plus
# what the extrapolation in docs/scale.md needs: the per-file cost of one process and the
# bytes each thumbnail reads.
#   bench/slurm/slurm_bench.sh [BUILD_DIR]      (FILES=80 TASKS=4 SIZE=128 RUNS=3)
# Needs slurm-wlm and munge (./setup.sh test installs them).
set -euo pipefail
# shellcheck source=bench/common.sh
# shellcheck source=bench/common.sh
source "$(dirname "${BASH_SOURCE[0]}")/../common.sh"
build="${1:-$src/build}"
cli="$build/viewer/gltf-preview"
files=${FILES:-80} tasks=${TASKS:-4} size=${SIZE:-128} runs=${RUNS:-3}
work=$(mktemp -d)
source "$src/bench/slurm/local_cluster.sh"
cleanup() { cluster_stop; rm -rf "$work"; }
cluster_start "$work/cluster" >/dev/null || exit 1
trap cleanup EXIT
echo "machine: $(machine)"

# The worksheet (a normal map and six faces: 8 files, ~130 KB) turned by $files angles.
python3 - "$src/samples/worksheet" "$work/scenes" "$files" <<'PY'
import json, math, os, shutil, sys
src, dst, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
doc = json.load(open(os.path.join(src, "worksheet.gltf")))
os.makedirs(dst)
for name in os.listdir(src):
    if name != "worksheet.gltf": shutil.copy(os.path.join(src, name), dst)
for i in range(n):
    a = math.radians(360.0 * i / n)
    doc["nodes"][0]["rotation"] = [0.0, math.sin(a / 2), 0.0, math.cos(a / 2)]
    json.dump(doc, open(os.path.join(dst, "s%04d.gltf" % i), "w"))
PY
(cd "$work/scenes" && ls s*.gltf) > "$work/scenes/all.list"
bytes=$(( $(du -cb "$work"/scenes/s0000.gltf "$work"/scenes/*.png "$work"/scenes/*.bin | tail -1 | cut -f1) ))

declare -A t
for ((i = 0; i < runs; i++)); do
  rm -rf "$work/one" "$work/array" "$work/reports"
  s=$(now)
  "$cli" render "@$work/scenes/all.list" --out-dir "$work/one" --size "$size" -q
  t[batch]+="$(echo "$(now) - $s" | bc) "
  s=$(now)
  "$src/bench/slurm/submit.sh" -n "$tasks" --wait "$cli" "$work/scenes/all.list" "$work/array" "$work/reports" \
    --size "$size" >/dev/null
  t[array]+="$(echo "$(now) - $s" | bc) "
  cmp -s "$work/one/s0000.png" "$work/array/s0000.png" || { echo "outputs differ"; exit 1; }
done
# The per-file cost inside one process: the batch's total over its files, from --report.
"$cli" render "@$work/scenes/all.list" --out-dir "$work/one" --size "$size" -q --report "$work/one.json"
per_file=$(python3 -c "import json; s = json.load(open('$work/one.json'))['summary']; print('%.1f' % (s['total_ms'] / s['files']))")

echo "## $files scenes (the worksheet, $size x $size), $runs runs each, alternating"
echo "| engine | wall s, median (min..max) | thumbnails/s (median) |"
echo "|---|---|---|"
for m in batch array; do
  med=$(median ${t[$m]})
  label=$([[ $m == batch ]] && echo "one batch process (-j 1)" || echo "Slurm array, $tasks tasks (submit to merge)")
  echo "| $label | $(stats ${t[$m]}) | $(echo "scale=2; $files / $med" | bc) |"
done
echo
echo "per-file cost in one process: $per_file ms; bytes read per thumbnail (scene, buffer, images): $bytes"
