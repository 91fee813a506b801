#!/usr/bin/env bash
# The split of a batch between worker processes (-j) and llvmpipe's threads per worker
# (LP_NUM_THREADS), docs/performance.md: thumbnails per second over 100 copies of the
# samples at 256 x 256 for each pair, in alternating rounds; medians with min..max. Not a test.
#   bench/batch_split_bench.sh CLI [RUNS]
set -euo pipefail
# shellcheck source=bench/common.sh
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
cli=$(realpath "$1")
runs="${2:-5}"
bench_tmp
sample_copies "$tmp/in" 100
echo "machine: $(machine)"
echo "load average before: $(load_average)"
# "jobs:threads"; threads "-" leaves LP_NUM_THREADS unset (llvmpipe: one per core, or the
# tool's own default for -j).
splits=(1:- 1:1 1:2 2:- 2:1 2:2 3:1 4:1 4:0)
declare -A tp
"$cli" render "$tmp/in/s0" --size 256 --camera auto -q --out-dir "$tmp/o" >/dev/null 2>&1
for ((i = 0; i < runs; i++)); do
  for sp in "${splits[@]}"; do
    j=${sp%:*} th=${sp#*:}
    envs=(-u LP_NUM_THREADS)
    [[ $th != - ]] && envs=(LP_NUM_THREADS="$th")
    rm -rf "$tmp/o"
    s=$(now)
    env "${envs[@]}" "$cli" render "$tmp/in" --size 256 --camera auto -j "$j" -q --out-dir "$tmp/o"
    tp[$sp]+="$(echo "100 / ($(now) - $s)" | bc -l) "
  done
done
echo "| -j | LP_NUM_THREADS | thumbnails/s, median (min..max) |"
echo "|---|---|---|"
for sp in "${splits[@]}"; do
  # shellcheck disable=SC2086
  printf '| %s | %s | %s |\n' "${sp%:*}" "${sp#*:}" "$(stats ${tp[$sp]})"
done
echo "load average after: $(load_average)"
