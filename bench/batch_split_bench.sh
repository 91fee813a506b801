#!/usr/bin/env bash
# The split of a batch between worker processes (-j) and llvmpipe's threads per worker
# (LP_NUM_THREADS), docs/performance.md: thumbnails per second over 100 copies of the
# samples at 256 x 256 for each pair, in alternating rounds; medians with min..max. Not a test.
#   bench/batch_split_bench.sh CLI [RUNS]
set -euo pipefail
src="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cli=$(realpath "$1")
runs="${2:-5}"
source "$src/bench/stats.sh"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/in"
for ((k = 0; k < 100; k++)); do
  case $((k % 3)) in
    0) cp -r "$src/samples/worksheet" "$tmp/in/s$k" ;;
    1) cp -r "$src/samples/nissibeach" "$tmp/in/s$k" ;;
    2) cp -r "$src/tests/data/builtin" "$tmp/in/s$k" ;;
  esac
done
echo "machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores," \
  "Mesa $(dpkg-query -W -f '${Version}' libosmesa6 2>/dev/null || echo '?')"
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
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
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
