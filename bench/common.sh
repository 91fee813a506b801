# shellcheck shell=bash
# Shared by the bench scripts, each of which sources it first (after `set -euo pipefail`):
#   $src                 the source tree
#   now                  seconds since the epoch, with nanoseconds
#   stats V...           "median (min..max)" of its arguments
#   median V...          their median
#   machine              the machine in one line: cores, CPU model, memory, Mesa's version
#   load_average         the 1, 5 and 15-minute load averages
#   bench_tmp            makes $tmp, a temporary folder removed when the script exits
#   sample_copies DIR N  N copies of the samples (worksheet, nissibeach, tests/data/builtin in
#                        turn) as DIR/s0 .. DIR/s{N-1}
#   dated_machine R      the machine line of docs/error-vs-time.md, renderer R
#   put_generated DOC MARK FILE
#                        puts FILE between DOC's <!-- MARK:begin --> and <!-- MARK:end -->
src="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

# Seconds, from bash's own clock (no process started for it).
now() { echo "$EPOCHREALTIME"; }
stats() {
  printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {m = (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2;
    printf "%.3f (%.3f..%.3f)", m, a[1], a[NR]}'
}
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
cpu_model() { grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'; }
machine() {
  echo "$(nproc) cores, $(cpu_model), $(free -g | awk '/Mem:/ {print $2}') GiB," \
    "Mesa $(dpkg-query -W -f '${Version}' libosmesa6 2>/dev/null || echo '?')"
}
load_average() { cut -d' ' -f1-3 /proc/loadavg; }

bench_tmp() {
  tmp="$(mktemp -d)"
  trap 'rm -rf "$tmp"' EXIT
}

sample_copies() {
  local dir=$1 n=$2 k
  mkdir -p "$dir"
  for ((k = 0; k < n; k++)); do
    case $((k % 3)) in
      0) cp -r "$src/samples/worksheet" "$dir/s$k" ;;
      1) cp -r "$src/samples/nissibeach" "$dir/s$k" ;;
      2) cp -r "$src/tests/data/builtin" "$dir/s$k" ;;
    esac
  done
}

dated_machine() { echo "$(date -u +%Y-%m-%d): $(cpu_model), $(nproc) cores, $1; $(uname -sr)"; }

put_generated() {
  local doc=$1 mark=$2 gen=$3
  if [ -f "$doc" ] && grep -q "<!-- $mark:begin -->" "$doc"; then
    awk -v gen="$gen" -v begin="<!-- $mark:begin -->" -v end="<!-- $mark:end -->" '
      index($0, begin) { print; while ((getline line < gen) > 0) print line; skip = 1; next }
      index($0, end) { skip = 0 }
      !skip { print }' "$doc" > "$doc.tmp"
    mv "$doc.tmp" "$doc"
    echo "updated $doc"
  else
    echo "$doc has no $mark markers; generated text is in $gen"
  fi
}
