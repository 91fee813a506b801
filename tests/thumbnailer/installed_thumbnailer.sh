#!/usr/bin/env bash
# Installs the build into a scratch prefix and runs the installed .thumbnailer's Exec line
# exactly as a file manager would (%s size, %i input path, %o output path), then checks the
# picture: SIZE x SIZE, transparent corners (auto camera, no background), opaque centre.
#   installed_thumbnailer.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build="$1" src="$2"
prefix="$build/thumbnailer-prefix"
rm -rf "$prefix"
cmake --install "$build" --prefix "$prefix" >/dev/null
entry="$prefix/share/thumbnailers/gltf-preview.thumbnailer"
[[ -f "$entry" ]] || { echo "no $entry installed"; exit 1; }
[[ -f "$prefix/share/man/man1/gltf-preview.1" ]] || { echo "no man page installed"; exit 1; }
grep -qx 'MimeType=model/gltf+json;model/gltf-binary;' "$entry" || { echo "MimeType line wrong"; exit 1; }
exec_line=$(sed -n 's/^Exec=//p' "$entry")
out="$build/thumbnailer-out.png"
rm -f "$out"
# A copy of the asset in a folder with a space, as files in a home folder often are.
work="$build/thumbnailer work"
rm -rf "$work" && mkdir -p "$work" && cp -r "$src/samples/nissibeach" "$work/"
input="$work/nissibeach/nissibeach.gltf"
cmd=${exec_line//%s/128}
cmd=${cmd//%i/$(printf '%q' "$input")}
cmd=${cmd//%o/$(printf '%q' "$out")}
echo "running: $cmd"
# Only the installed tree: the installed binary must find its own OpenImageIO module. The
# sanitizer runtime's options, when set (tests/run_sanitized.sh), are the one thing kept:
# without them a sanitizer build would report what tests/lsan.supp suppresses.
keep=()
for v in ASAN_OPTIONS UBSAN_OPTIONS LSAN_OPTIONS; do
  [[ -n "${!v:-}" ]] && keep+=("$v=${!v}")
done
env -i PATH="$prefix/bin:/usr/bin:/bin" HOME="${HOME:-/tmp}" "${keep[@]}" bash -c "$cmd"
[[ -f "$out" ]] || { echo "no thumbnail written"; exit 1; }
python3 - "$out" <<'PY'
import struct, sys, zlib
data = open(sys.argv[1], 'rb').read()
assert data[:8] == b'\x89PNG\r\n\x1a\n', 'not a PNG'
w, h, depth, ctype = struct.unpack('>IIBB', data[16:26])
assert (w, h) == (128, 128), f'size {w}x{h}'
assert depth == 8 and ctype == 6, f'expected 8-bit RGBA, got depth {depth} colour type {ctype}'
pos, idat = 8, b''
while pos < len(data):
    n = struct.unpack('>I', data[pos:pos + 4])[0]
    kind = data[pos + 4:pos + 8]
    if kind == b'IDAT': idat += data[pos + 8:pos + 8 + n]
    pos += 12 + n
raw = zlib.decompress(idat)
stride = w * 4 + 1
rows, prev = [], bytearray(w * 4)
for y in range(h):
    f, line = raw[y * stride], bytearray(raw[y * stride + 1:(y + 1) * stride])
    for x in range(len(line)):
        a = line[x - 4] if x >= 4 else 0
        b = prev[x]
        c = prev[x - 4] if x >= 4 else 0
        if f == 1: line[x] = (line[x] + a) & 255
        elif f == 2: line[x] = (line[x] + b) & 255
        elif f == 3: line[x] = (line[x] + (a + b) // 2) & 255
        elif f == 4:
            p = a + b - c; pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
            line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
    rows.append(line); prev = line
alpha = lambda x, y: rows[y][x * 4 + 3]
assert alpha(0, 0) == 0 and alpha(127, 127) == 0, 'corners should be transparent'
assert alpha(64, 64) == 255, 'centre should be opaque'
print('thumbnail ok: 128x128 RGBA, transparent corners, opaque centre')
PY
