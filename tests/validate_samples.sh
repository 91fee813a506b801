#!/usr/bin/env bash
# Validates glTF assets with the Khronos glTF-Validator (npm package gltf-validator).
#
#   tests/validate_samples.sh [FILE.gltf|FILE.glb ...]
#
# Without arguments it validates every .gltf/.glb under samples/.
# The validator is installed once into ${GLTF_VALIDATOR_DIR:-$HOME/.cache/gltf-preview/npm}
# (needs node and npm; the npm registry must be reachable the first time).
# Exit status: 0 when no file has errors, 1 when some file has errors,
# 2 when the validator could not be installed or run.
set -euo pipefail

script_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo_root="$(cd "${script_dir}/.." && pwd)"
validator_dir="${GLTF_VALIDATOR_DIR:-${HOME}/.cache/gltf-preview/npm}"

for tool in node npm; do
  if ! command -v "${tool}" >/dev/null 2>&1; then
    echo "validate_samples.sh: ${tool} is not installed (Debian: apt-get install nodejs npm)." >&2
    exit 2
  fi
done

if [[ ! -f "${validator_dir}/node_modules/gltf-validator/package.json" ]]; then
  echo "validate_samples.sh: installing gltf-validator into ${validator_dir}" >&2
  mkdir -p "${validator_dir}"
  if ! npm install --prefix "${validator_dir}" --no-audit --no-fund gltf-validator >&2; then
    echo "validate_samples.sh: npm install of gltf-validator into ${validator_dir} failed." >&2
    exit 2
  fi
fi

files=("$@")
if [[ ${#files[@]} -eq 0 ]]; then
  while IFS= read -r -d '' f; do
    files+=("${f}")
  done < <(find "${repo_root}/samples" -type f \( -name '*.gltf' -o -name '*.glb' \) -print0 | sort -z)
fi
if [[ ${#files[@]} -eq 0 ]]; then
  echo "validate_samples.sh: no .gltf or .glb files found under ${repo_root}/samples." >&2
  exit 2
fi

GLTF_VALIDATOR_DIR="${validator_dir}" exec node "${script_dir}/validate_samples.mjs" "${files[@]}"
