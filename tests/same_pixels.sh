#!/usr/bin/env bash
# Proof that a change moved no pixel: renders every sample and every test asset (the hostile
# inputs included: their messages and exit codes must not move either) with two gltf-preview
# binaries, before and after (and three models of the assimp-testmodels package: a binary
# glTF, a textured box and a scene with several meshes), in every worksheet part (the default and --part 1..4) and under
# a few option sets, and requires the same exit code, the same stderr and output files that
# are byte-identical or, where the encoder changed, identical pixel for pixel (AFTER's
# `compare --tolerance 0,0`; such files are counted). Each option set is one batch per binary (one context, -q). Not a ctest test
# (it needs a second binary); run by hand:
#   tests/same_pixels.sh BEFORE/gltf-preview AFTER/gltf-preview [OUT_DIR] [--size N]
# Exit 0 when everything matches, 1 with the differing cases listed otherwise.
set -u
if [ $# -lt 2 ]; then
  echo "usage: $0 BEFORE_BINARY AFTER_BINARY [OUT_DIR] [--size N]" >&2
  exit 2
fi
before=$(realpath "$1") after=$(realpath "$2") out="" size=96
shift 2
while [ $# -gt 0 ]; do
  case $1 in
    --size) size=$2; shift 2 ;;
    *) out=$1; shift ;;
  esac
done
[ -n "$out" ] || out=$(mktemp -d)
root=$(cd "$(dirname "$0")/.." && pwd)
mapfile -t scenes < <(cd "$root" && find samples tests/data -name '*.gltf' -o -name '*.glb' | sort)
assimp=/usr/share/assimp/models/glTF2
for f in BoxTextured-glTF/BoxTextured.gltf 2CylinderEngine-glTF-Binary/2CylinderEngine.glb \
         BoxBadNormals-glTF-Binary/BoxBadNormals.glb; do
  if [ ! -f "$assimp/$f" ]; then
    echo "same_pixels: $assimp/$f is missing (apt-get install assimp-testmodels)" >&2
    exit 2
  fi
  scenes+=("$assimp/$f")
done
mapfile -t spheres < <(cd "$root" && ls samples/*/*.gltf tests/data/builtin/*.gltf)
# Option sets: the parts, then the HDR and environment options, then the CPU reference.
optsets=("" "--part 1" "--part 2" "--part 3" "--part 4"
         "--exposure 1.5 --tonemap neutral" "--tonemap clamp --env-rotate 37" "--roughness --no-cache"
         "--background none --tangent-frame uv" "--camera auto --part 3 --background #336699"
         "--renderer cpu --ssaa 1")
failed=0
for i in "${!optsets[@]}"; do
  opts=${optsets[$i]}
  list=("${scenes[@]}")
  case $opts in *"--renderer cpu"*) list=("${spheres[@]}") ;; esac
  for side in before after; do
    bin=$before; [ $side = after ] && bin=$after
    # One output folder for both sides, so that messages naming it compare equal.
    rm -rf "$out/work"; mkdir -p "$out/work" "$out/$side"
    # shellcheck disable=SC2086
    (cd "$root" && "$bin" render "${list[@]}" $opts --size "$size" -q --out-dir "$out/work" \
       2> "$out/$side/set$i.err"; echo $? > "$out/$side/set$i.rc")
    rm -rf "$out/$side/set$i"; mv "$out/work" "$out/$side/set$i"
  done
  why=""
  cmp -s "$out/before/set$i.rc" "$out/after/set$i.rc" ||
    why="exit $(cat "$out/before/set$i.rc") -> $(cat "$out/after/set$i.rc");"
  cmp -s "$out/before/set$i.err" "$out/after/set$i.err" || why="$why stderr differs;"
  d=$(diff -rq "$out/before/set$i" "$out/after/set$i" | grep -v '^Files .* differ$')
  [ -n "$d" ] && why="$why $d"
  recoded=0
  while read -r a b; do
    if "$after" compare "$a" "$b" --tolerance 0,0 > /dev/null 2>&1; then recoded=$((recoded + 1))
    else why="$why $b: pixels differ;"; fi
  done < <(diff -rq "$out/before/set$i" "$out/after/set$i" | sed -n 's/^Files \(.*\) and \(.*\) differ$/\1 \2/p')
  n=$(ls "$out/after/set$i" | wc -l)
  if [ -n "$why" ]; then
    echo "DIFFERS: '$opts': $why"
    failed=$((failed + 1))
  else
    echo "same: '$opts': ${#list[@]} scenes, $n images ($recoded with other bytes, the same pixels), exit $(cat "$out/after/set$i.rc")"
  fi
done
echo "same_pixels: ${#optsets[@]} option sets, $failed differ (outputs in $out)"
[ $failed -eq 0 ]
