#!/usr/bin/env bash
# tests/prefault/tests.cmake: PROBE OBJECT MODULE CLI SCENE OUT_DIR EXPECTED (true: the CLI's
# second start names the module; false in a sanitized build, which does not start again)
set -euo pipefail
probe=$1 object=$2 module=$3 cli=$4 scene=$5 out=$6 expected=$7
mkdir -p "$out"
without=$(env -u LD_AUDIT "$probe" "$object")
with=$(LD_AUDIT="$module" "$probe" "$object")
echo "Private_Dirty of the RELRO mapping: $without kB without the module, $with kB with it"
# Without the module the kernel copies what the relocation writes (a page, or a large folio
# of up to 512 kB where it uses one): never the whole object.
[[ $with -ge 1024 ]] || { echo "FAIL: the module did not fault the 1 MiB in"; exit 1; }
[[ $without -lt 1024 ]] || { echo "FAIL: without the module the object was faulted in anyway"; exit 1; }
# The second start names the module, unless GP_PREFAULT=0.
timings() { env -u LD_AUDIT -u GLIBC_TUNABLES "$@" render "$scene" --size 32 -o "$out/w.png" --timings 2>&1 | tail -n 1; }
on=$(timings "$cli")
off=$(GP_PREFAULT=0 timings "$cli")
grep -q "\"prefault_audit\": $expected" <<< "$on" || { echo "FAIL: prefault_audit is not $expected: $on"; exit 1; }
grep -q '"prefault_audit": false' <<< "$off" || { echo "FAIL: GP_PREFAULT=0 named it: $off"; exit 1; }
echo "prefault_audit: $expected by default, false with GP_PREFAULT=0"
