#!/usr/bin/env bash
# Start-up, wall time and peak memory of whole renders with two builds side by side (for
# the image decoders: stb before, libpng + libjpeg-turbo after), alternating run by run,
# on a PNG scene (the worksheet sample: PNG faces and normal map) and a JPEG scene
# (nissibeach: six JPEG faces), 256x256; plus `info` (parse, probe, no GL) on each.
#   bench/decoders_bench.sh BEFORE_CLI AFTER_CLI
set -euo pipefail
# shellcheck source=bench/common.sh
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
before="$1"
after="$2"
runs="${RUNS:-11}"
bench_tmp
echo "machine: $(machine)"
echo
declare -A t rss
cases=(png_render jpeg_render png_info jpeg_info)
for ((i = 0; i < runs; i++)); do
  for c in "${cases[@]}"; do
    for side in before after; do
      cli=${!side}
      case $c in
        png_render) cmd=("$cli" render "$src/samples/worksheet/worksheet.gltf" --size 256 -o "$tmp/a.png") ;;
        jpeg_render) cmd=("$cli" render "$src/samples/nissibeach/nissibeach.gltf" --size 256 -o "$tmp/a.png") ;;
        png_info) cmd=("$cli" info "$src/samples/worksheet/worksheet.gltf") ;;
        jpeg_info) cmd=("$cli" info "$src/samples/nissibeach/nissibeach.gltf") ;;
      esac
      s=$(now)
      /usr/bin/time -f "%M" -o "$tmp/rss" "${cmd[@]}" >/dev/null 2>&1
      t[$c.$side]+="$(echo "$(now) - $s" | bc) "
      rss[$c.$side]+="$(cat "$tmp/rss") "
    done
  done
done
echo "## Whole process, $runs runs each, alternating (wall s median (min..max); peak RSS MB median)"
echo "| case | before | after | after / before | RSS before | RSS after |"
echo "|---|---|---|---|---|---|"
for c in "${cases[@]}"; do
  # shellcheck disable=SC2086
  printf '| %s | %s | %s | %.2fx | %.0f | %.0f |\n' "$c" "$(stats ${t[$c.before]})" "$(stats ${t[$c.after]})" \
    "$(echo "$(median ${t[$c.after]}) / $(median ${t[$c.before]})" | bc -l)" \
    "$(echo "$(median ${rss[$c.before]}) / 1024" | bc -l)" "$(echo "$(median ${rss[$c.after]}) / 1024" | bc -l)"
done
