#!/usr/bin/env bash
# The layering of issue "One plan for what a scene needs": the app files (viewer/app) call no
# GL function and include no GL header (their GL work is viewer/render's), and only
# viewer/platform knows GLFW (the window app uses GlfwWindow's listener interface).
# tinygltf is loader/gltf's alone: only its files include tiny_gltf.h or its internal headers
# (validate.h, fs_confine.h, compressed.h), besides the fuzz harnesses that test them.
# Usage: check_boundaries.sh SOURCE_DIR RULE, RULE = app-no-gl | glfw-in-platform |
# tinygltf-in-gltf.
# Prints every offending line (file:line: text) and exits 1 when there is one.
set -u
src=$1
rule=$2
cd "$src" || exit 2

# The source files under the given folders, with // comments removed, as "file:line:code".
code_lines() {
  find "$@" -type f \( -name '*.cpp' -o -name '*.cc' -o -name '*.c' -o -name '*.h' -o -name '*.hpp' \) -print0 |
    sort -z | xargs -0 awk '{ line = $0; sub(/\/\/.*/, "", line); print FILENAME ":" FNR ": " line }'
}

case $rule in
  app-no-gl)
    [ -d viewer/app ] || { echo "no viewer/app under $src"; exit 2; }
    # GL calls (gl + capital; the project's glSsaa / glMsaa are options.h's sampling
    # defaults, not GL), GL constants and types, and the GL headers.
    bad=$(code_lines viewer/app |
      sed -E 's/(^|[^A-Za-z0-9_])gl(Ssaa|Msaa)[ \t]*\(/\1project_sampling(/g' |
      grep -E '(^[^:]*:[0-9]+: .*([^A-Za-z0-9_]|^)gl[A-Z][A-Za-z0-9_]*[ \t]*\()|([^A-Za-z0-9_]GL_[A-Z0-9_]+)|([^A-Za-z0-9_]GL(enum|int|uint|sizei|float|boolean|bitfield|char|double)([^A-Za-z0-9_]|$))|(#[ \t]*include[ \t]*[<"](glad/|GL/|gl/gl\.h|gl/objects\.h|GLES))')
    what="viewer/app calls GL or includes a GL header (move the GL work into viewer/render)"
    ;;
  glfw-in-platform)
    dirs=()
    for d in viewer loader tests bench fuzz samples shaders; do [ -d "$d" ] && dirs+=("$d"); done
    [ ${#dirs[@]} -gt 0 ] || { echo "no source folders under $src"; exit 2; }
    bad=$(code_lines "${dirs[@]}" | grep -v '^viewer/platform/' |
      grep -E '([^A-Za-z0-9_]glfw[A-Z][A-Za-z0-9_]*)|GLFWwindow|GLFW_[A-Z0-9_]+|#[ \t]*include[ \t]*[<"]GLFW/')
    what="GLFW outside viewer/platform (use GlfwWindow and its WindowListener)"
    ;;
  tinygltf-in-gltf)
    dirs=()
    for d in viewer loader tests bench samples; do [ -d "$d" ] && dirs+=("$d"); done
    [ -d loader/gltf ] || { echo "no loader/gltf under $src"; exit 2; }
    bad=$(code_lines "${dirs[@]}" | grep -v '^loader/gltf/' |
      grep -E '#[ \t]*include[ \t]*[<"](tiny_gltf\.h|gltf/(validate|fs_confine|compressed)\.h)')
    what="tinygltf or loader/gltf's internal headers outside loader/gltf (use loader.h and scene.h)"
    ;;
  *)
    echo "unknown rule $rule"
    exit 2
    ;;
esac

if [ -n "$bad" ]; then
  echo "$what:"
  echo "$bad"
  exit 1
fi
echo "ok: $rule"
