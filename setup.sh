#!/usr/bin/env bash
# gltf-preview setup: installs what a fresh Debian 12 machine lacks, builds, and then
#   ./setup.sh render   renders the worksheet sample to out/worksheet.png (the default)
#   ./setup.sh test     runs the whole test suite (also under ASan/UBSan where available)
# As root, missing Debian packages are installed with apt-get; otherwise the exact
# apt-get line is printed and the script stops.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")"
mode="${1:-render}"
build="${GP_BUILD_DIR:-build}"
jobs="${GP_JOBS:-$(nproc)}"

packages=(build-essential cmake pkg-config libtinygltf-dev libopenimageio-dev libglm-dev
          libosmesa6-dev libglfw3-dev libstb-dev nlohmann-json3-dev python3-glad libgtest-dev
          libpng-dev libdeflate-dev libturbojpeg0-dev libseccomp-dev libmeshoptimizer-dev libdraco-dev libwebp-dev)
if [[ "$mode" == test ]]; then
  # The window tests (Xvfb, and xdotool for real input events), the glTF validator (node), the
  # assimp corpus, the sanitizer build (clang, its runtimes, and llvm-14 for llvm-symbolizer)
  # and the fuzz harness; Slurm and munge for the one-node cluster of tests/slurm/; the tools
  # that make the compressed test assets (tests/compressed); gnuplot for the bench plots
  # (bench/run_sweep.sh, bench/pbr_sweep.sh).
  packages+=(xvfb xauth xdotool assimp-testmodels clang libclang-rt-14-dev llvm-14 slurm-wlm munge
             gltfpack draco webp gnuplot-nox)
  # node and npm for the glTF validator: Debian's packages unless another install provides them.
  command -v node >/dev/null && command -v npm >/dev/null || packages+=(nodejs npm)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if (( ${#missing[@]} )); then
  if [[ $(id -u) -eq 0 ]]; then
    echo "setup: installing ${missing[*]}" >&2
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
  else
    echo "setup: missing packages; run:" >&2
    echo "  sudo apt-get install -y ${missing[*]}" >&2
    exit 1
  fi
fi

cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
if [[ "$mode" == render ]]; then
  # Only what the render runs: the command-line tool and the modules it opens (OpenImageIO,
  # Draco, WebP; the test suite, the window and the benchmarks wait for ./setup.sh test).
  cmake --build "$build" -j "$jobs" --target gltf-preview gltf-preview-oiio gltf-preview-draco gltf-preview-webp
else
  cmake --build "$build" -j "$jobs"
fi

case "$mode" in
  render)
    mkdir -p out
    "$build/viewer/gltf-preview" render samples/worksheet/worksheet.gltf -o out/worksheet.png
    echo "setup: wrote out/worksheet.png"
    ;;
  test)
    ctest --test-dir "$build" --output-on-failure -j "$jobs"
    if [[ "${GP_SKIP_FUZZ:-0}" != 1 ]]; then
      # Each libFuzzer harness over its committed corpus, from a fixed seed for a fixed number
      # of executions (the same run on every machine): any crash fails (docs/fuzzing.md).
      fuzz/run_fuzz.sh ci
    fi
    if [[ -x tests/run_sanitized.sh && "${GP_SKIP_SANITIZED:-0}" != 1 ]]; then
      # The whole suite again under ASan, LeakSanitizer and UBSan (docs/limits.md).
      tests/run_sanitized.sh
    fi
    ;;
  *)
    echo "usage: ./setup.sh [render|test]" >&2
    exit 1
    ;;
esac
