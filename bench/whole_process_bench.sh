#!/usr/bin/env bash
# The whole process, before and after (docs/performance.md): two builds side by side,
# alternating runs, medians with min..max, peak memory (/usr/bin/time -v's maximum resident
# set), the machine and the ratio after / before. Not a test.
#   bench/whole_process_bench.sh BEFORE_CLI AFTER_CLI [HEAVY_MODEL] [RUNS]
# BEFORE_CLI / AFTER_CLI: two gltf-preview binaries (e.g. a build of the commit before the
# change and this one). HEAVY_MODEL: a .gltf/.glb with large textures for the 256 thumbnail
# case (DamagedHelmet; without it, the stand-in bench/heavy_textures writes is used, from
# the AFTER build folder).
# Cases:
#   worksheet_512   render samples/worksheet/worksheet.gltf at 512 x 512, defaults, warm caches
#   worksheet_cold  the same with an empty Mesa shader cache each run (a first run)
#   heavy_thumb_256 thumbnail -s 256 of HEAVY_MODEL, warm caches
#   heavy_thumb_fresh  the same with a cache folder only thumbnails have used (XDG_CACHE_HOME):
#                   as on a desktop where nothing but the thumbnailer runs the tool, whose
#                   sandboxed worker writes Mesa's shader cache but not the prefilter cache
#   heavy_thumb_idle   heavy_thumb_256 after 2 s of idle: this VM hands freed memory back to
#                   its host within about a second, and a process's first touch of each page
#                   then costs 1.0-1.7 ms/MB instead of 0.09 (docs/performance.md)
#   batch_100_j2    thumbnails per second: 100 copies of the samples at 256 x 256, -j 2
set -euo pipefail
# shellcheck source=bench/common.sh
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
before=$(realpath "$1") after=$(realpath "$2")
heavy="${3:-}"
runs="${4:-${RUNS:-7}}"
bench_tmp
if [[ -z "$heavy" ]]; then
  gen="$(dirname "$after")/../bench/heavy_textures"
  [[ -x "$gen" ]] || { echo "no HEAVY_MODEL and no $gen (build the heavy_textures target)"; exit 1; }
  "$gen" "$tmp/heavy" 2048
  heavy="$tmp/heavy/heavy.gltf"
  heavy_name="stand-in: one primitive, five 2048x2048 JPEG images (bench/heavy_textures)"
else
  heavy_name="$(basename "$heavy")"
fi
echo "machine: $(machine)"
echo "load average before: $(load_average)"
echo "runs: $runs per case and binary, alternating before/after"

sample_copies "$tmp/in" 100

# One run of case $1 with binary $2; prints "seconds peak_kb" (batch: "thumbnails/s peak_kb").
# The time is the process's own, from bash's clock around it (no `date`, `env` or
# /usr/bin/time started in between: those cost a few milliseconds each here); the peak
# resident set comes from a second, untimed run of the same command under /usr/bin/time -v.
one() {
  local c=$1 bin=$2 s e
  local cmd=()
  case $c in
    worksheet_512 | worksheet_cold) cmd=("$bin" render "$src/samples/worksheet/worksheet.gltf" -o "$tmp/w.png") ;;
    heavy_thumb_256 | heavy_thumb_fresh | heavy_thumb_idle) cmd=("$bin" thumbnail -s 256 "$heavy" "$tmp/h.png") ;;
    batch_100_j2) rm -rf "$tmp/o"; cmd=("$bin" render "$tmp/in" --size 256 --camera auto -j 2 -q --out-dir "$tmp/o") ;;
  esac
  # (one runs in its own subshell: the export ends with it.)
  cold() { [[ $c != worksheet_cold ]] || { rm -rf "$tmp/mesa-cold"; mkdir -p "$tmp/mesa-cold"; export MESA_SHADER_CACHE_DIR="$tmp/mesa-cold"; }; }
  cold
  [[ $c != heavy_thumb_fresh ]] || export XDG_CACHE_HOME="$tmp/thumb-cache-$(echo "$bin" | md5sum | cut -c1-8)"
  [[ $c != heavy_thumb_idle ]] || sleep 2
  s=$EPOCHREALTIME
  "${cmd[@]}" >/dev/null 2>&1
  e=$EPOCHREALTIME
  cold
  [[ $c == batch_100_j2 ]] && rm -rf "$tmp/o"
  /usr/bin/time -v -o "$tmp/time" "${cmd[@]}" >/dev/null 2>&1
  local kb; kb=$(awk -F: '/Maximum resident/ {gsub(/ /, "", $2); print $2}' "$tmp/time")
  if [[ $c == batch_100_j2 ]]; then echo "$(echo "100 / ($e - $s)" | bc -l) $kb"; else echo "$(echo "$e - $s" | bc -l) $kb"; fi
}

cases=(worksheet_512 worksheet_cold heavy_thumb_256 heavy_thumb_fresh heavy_thumb_idle batch_100_j2)
declare -A t m
# Warm the caches (page cache, Mesa's shader cache, the prefilter cache) for both binaries.
for c in worksheet_512 heavy_thumb_256 heavy_thumb_fresh; do one $c "$before" >/dev/null; one $c "$after" >/dev/null; done
for ((i = 0; i < runs; i++)); do
  for c in "${cases[@]}"; do
    # Alternate which binary goes first, so that a drift of the shared machine hits both.
    if ((i % 2)); then order=(after before); else order=(before after); fi
    for b in "${order[@]}"; do
      bin=$before; [[ $b == after ]] && bin=$after
      read -r v kb < <(one "$c" "$bin")
      t[$c.$b]+="$v "
      m[$c.$b]+="$kb "
    done
  done
done
echo "heavy model: $heavy_name"
echo
echo "| case | unit | before, median (min..max) | after, median (min..max) | after / before | peak RSS MB before | after |"
echo "|---|---|---|---|---|---|---|"
for c in "${cases[@]}"; do
  unit="s"; [[ $c == batch_100_j2 ]] && unit="thumbnails/s"
  # shellcheck disable=SC2086
  printf '| %s | %s | %s | %s | %.2fx | %.0f | %.0f |\n' "$c" "$unit" "$(stats ${t[$c.before]})" "$(stats ${t[$c.after]})" \
    "$(echo "$(median ${t[$c.after]}) / $(median ${t[$c.before]})" | bc -l)" \
    "$(echo "$(median ${m[$c.before]}) / 1024" | bc -l)" "$(echo "$(median ${m[$c.after]}) / 1024" | bc -l)"
done
echo "load average after: $(load_average)"
