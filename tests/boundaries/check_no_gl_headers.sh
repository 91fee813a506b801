#!/usr/bin/env bash
# No CPU-only file compiles a GL header (docs/architecture.md, "Layers, one direction"):
#  1. every source file of the CPU-only code (loader/, viewer/plan, viewer/reference,
#     viewer/app) is compiled with -DGP_NO_GL_HEADERS (read from the build's
#     compile_commands.json), so that the build stops where one reaches viewer/gl/gl.h;
#  2. that guard works: viewer/gl/gl.h with the define does not compile, with its message;
#  3. the headers the app files include from viewer/render compile with the define, with
#     glad's header on the include path.
# Usage: check_no_gl_headers.sh SOURCE_DIR BUILD_DIR CXX GLAD_INCLUDE_DIR GLM_INCLUDE_DIRS
set -u
src=$1 build=$2 cxx=$3 glad=$4 glm=$5
status=0
db="$build/compile_commands.json"
[ -f "$db" ] || { echo "no $db"; exit 2; }
missing=$(python3 - "$src" "$db" <<'PY'
import json, os, sys
src, db = os.path.realpath(sys.argv[1]), sys.argv[2]
cpu = ('loader/', 'viewer/plan/', 'viewer/reference/', 'viewer/app/')
seen = 0
for e in json.load(open(db)):
    f = os.path.realpath(e['file'])
    if not f.startswith(src + '/'):
        continue
    rel = f[len(src) + 1:]
    if not rel.startswith(cpu) or not rel.endswith('.cpp'):
        continue
    seen += 1
    if '-DGP_NO_GL_HEADERS' not in e['command']:
        print(rel + ' (' + e.get('output', '') + ')')
if seen < 20:
    print('only %d CPU-only files in the compile commands' % seen)
PY
)
if [ -n "$missing" ]; then
  echo "CPU-only files compiled without GP_NO_GL_HEADERS:"
  echo "$missing"
  status=1
fi
inc=(-I"$src/viewer" -I"$src/loader" -I"$glad")
for d in $glm; do [ "$d" = /usr/include ] || inc+=(-isystem "$d"); done  # /usr/include is the default (and -isystem of it breaks libstdc++)
out=$(echo '#include "gl/gl.h"' | "$cxx" -std=c++20 -fsyntax-only -x c++ -DGP_NO_GL_HEADERS "${inc[@]}" - 2>&1)
if [ $? -eq 0 ] || ! grep -q "a CPU-only file includes the OpenGL header" <<<"$out"; then
  echo "viewer/gl/gl.h compiled with GP_NO_GL_HEADERS, or failed for another reason:"
  echo "$out" | head -5
  status=1
fi
for h in render/renderer.h render/offscreen.h render/window_target.h platform/headless_context.h platform/glfw_context.h; do
  out=$(echo "#include \"$h\"" | "$cxx" -std=c++20 -fsyntax-only -x c++ -DGP_NO_GL_HEADERS "${inc[@]}" - 2>&1) || {
    echo "$h does not compile without GL:"
    echo "$out" | head -5
    status=1
  }
done
[ $status -eq 0 ] && echo "ok: no CPU-only file compiles a GL header"
exit $status
