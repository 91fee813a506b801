#!/usr/bin/env bash
# Thumbnails at scale: (1) what leaving out saves on a scene without normal map and without
# environment, (2) thumbnails per second for 1, 10 and 100 files, one process each vs one
# batch process (-j 1) vs two workers (-j 2). Runs alternate; medians with min..max.
#   bench/thumbnails_bench.sh [BUILD_DIR]
set -euo pipefail
# shellcheck source=bench/common.sh
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
build="${1:-$src/build}"
cli="$build/viewer/gltf-preview"
runs="${RUNS:-11}"
bench_tmp
echo "machine: $(machine)"
echo

scene="$src/tests/data/builtin/sphere.gltf"
oiio=$(ldconfig -p | awk '/libOpenImageIO.so.2/ {print $NF; exit}')
declare -A t rss
modes=(lean with_oiio with_cube_env)
for ((i = 0; i < runs; i++)); do
  for m in "${modes[@]}"; do
    case $m in
      lean) cmd=("$cli" render "$scene" --size 256 -o "$tmp/a.png") ;;
      # What linking OpenImageIO at start would cost: the loader maps its ~260 libraries.
      with_oiio) cmd=(env LD_PRELOAD="$oiio" "$cli" render "$scene" --size 256 -o "$tmp/a.png") ;;
      # What carrying a cube environment would cost: six JPEG faces decoded, uploaded, mipmapped.
      with_cube_env) cmd=("$cli" render "$scene" --size 256 --env "$src/samples/nissibeach" -o "$tmp/a.png") ;;
    esac
    s=$(now)
    /usr/bin/time -f "%M" -o "$tmp/rss" "${cmd[@]}" 2>/dev/null
    t[$m]+="$(echo "$(now) - $s" | bc) "
    rss[$m]+="$(cat "$tmp/rss") "
  done
done
echo "## Leaving out (tests/data/builtin/sphere.gltf, 256x256, $runs runs each, alternating)"
echo "| configuration | wall s, median (min..max) | peak RSS MB, median | vs lean |"
echo "|---|---|---|---|"
lean=$(median ${t[lean]})
for m in "${modes[@]}"; do
  # shellcheck disable=SC2086
  printf '| %s | %s | %.0f | %.2fx |\n' "$m" "$(stats ${t[$m]})" "$(echo "$(median ${rss[$m]}) / 1024" | bc -l)" \
    "$(echo "$(median ${t[$m]}) / $lean" | bc -l)"
done
echo

# Batch throughput over copies of the three samples.
sample_copies "$tmp/in" 100
mapfile -t all < <(find "$tmp/in" -name '*.gltf' | sort -V)
echo "## Batch throughput (thumbnails per second, 256x256, auto camera)"
echo "| files | one process each | one batch, -j 1 | batch, -j 2 | -j 2 vs one each |"
echo "|---|---|---|---|---|"
for n in 1 10 100; do
  files=("${all[@]:0:$n}")
  reps=$(( n == 100 ? 3 : (n == 10 ? 5 : runs) ))
  declare -A tp=()
  for ((i = 0; i < reps; i++)); do
    rm -rf "$tmp/o"; mkdir -p "$tmp/o"
    s=$(now); for f in "${files[@]}"; do "$cli" render "$f" --size 256 --camera auto -o "$tmp/o/x.png" 2>/dev/null; done
    tp[each]+="$(echo "$n / ($(now) - $s)" | bc -l) "
    s=$(now); "$cli" render "${files[@]}" --size 256 --camera auto --out-dir "$tmp/o" -q
    tp[j1]+="$(echo "$n / ($(now) - $s)" | bc -l) "
    s=$(now); "$cli" render "${files[@]}" --size 256 --camera auto --out-dir "$tmp/o" -q -j 2
    tp[j2]+="$(echo "$n / ($(now) - $s)" | bc -l) "
  done
  # shellcheck disable=SC2086
  printf '| %d | %s | %s | %s | %.2fx |\n' "$n" "$(stats ${tp[each]})" "$(stats ${tp[j1]})" "$(stats ${tp[j2]})" \
    "$(echo "$(median ${tp[j2]}) / $(median ${tp[each]})" | bc -l)"
  unset tp
done
