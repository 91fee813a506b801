#!/usr/bin/env bash
# A real distributed run (docs/scale.md): a one-node Slurm cluster started here (munged with
# a test key, slurmctld and slurmd with a generated slurm.conf in a scratch folder), a 4-task
# job array over 40 scenes through bench/slurm/submit.sh, the merge of the shard reports, and
# every output byte-identical to one single-process batch's; then the same submission with
# --skip-unchanged renders nothing. The daemons are stopped by pid at the end, also when the
# test fails; a cluster that does not start fails the test with the daemons' log lines.
#   tests/slurm/slurm_array_test.sh GLTF_PREVIEW SOURCE_DIR SCRATCH_DIR
set -uo pipefail
cli=$1 src=$2 work=$3
rm -rf "$work"
mkdir -p "$work"/{scenes,single,array,reports,logs}
source "$src/bench/slurm/local_cluster.sh"
fail() {
  cluster_fail "$@"
  exit 1
}
cluster_start "$work/cluster" || exit 1

# 40 scenes: the worksheet turned by 40 angles, s0.gltf and s1.gltf in each of 20 folders, so
# that every name is shared and the batch gives them the suffixes -2 ... -20.
python3 - "$src/samples/worksheet" "$work/scenes" <<'PY' || fail "cannot make the scenes"
import json, math, os, shutil, sys
src, dst = sys.argv[1], sys.argv[2]
doc = json.load(open(os.path.join(src, "worksheet.gltf")))
for i in range(40):
    folder = os.path.join(dst, "f%02d" % (i % 20))
    os.makedirs(folder, exist_ok=True)
    for name in os.listdir(src):
        if name != "worksheet.gltf" and not os.path.exists(os.path.join(folder, name)):
            shutil.copy(os.path.join(src, name), folder)
    a = math.radians(9 * i)
    doc["nodes"][0]["rotation"] = [0.0, math.sin(a / 2), 0.0, math.cos(a / 2)]
    json.dump(doc, open(os.path.join(folder, "s%d.gltf" % (i // 20)), "w"))
PY
(cd "$work/scenes" && find . -name '*.gltf' | sort) > "$work/scenes/all.list"
(( $(wc -l < "$work/scenes/all.list") == 40 )) || fail "expected 40 scenes"

opts=(--size 24 --ssaa 1)
"$cli" render "@$work/scenes/all.list" --out-dir "$work/single" "${opts[@]}" -q --report "$work/single.json" \
  || fail "the single-process batch failed"

submit() {
  "$src/bench/slurm/submit.sh" -n 4 --wait --logs "$work/logs" "$cli" "$work/scenes/all.list" "$work/array" \
    "$work/reports" "${opts[@]}"
}
ids=$(submit) || { cat "$work"/logs/* 2>/dev/null; fail "the array or its merge failed (jobs $ids)"; }
echo "jobs: $ids"
all=$work/reports/all.json
python3 - "$all" "$work/single" "$work/array" 40 rendered <<'PY' || { cat "$work"/logs/*; fail "first submission"; }
import json, os, sys
all, single, array, n, what = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4]), sys.argv[5]
r = json.load(open(all))
s = r["summary"]
print("merged:", {k: s[k] for k in ("files", "rendered", "skipped", "failed", "exit_code")}, "shards:",
      [p["files"] for p in s["shards"]])
assert s["files"] == n and s["failed"] == 0 and s["exit_code"] == 0 and not s["missing"], s
assert len(s["shards"]) == 4 and min(p["files"] for p in s["shards"]) > 0, s
assert s[what] == n, (what, s)
outs = sorted(os.path.basename(f["output"]) for f in r["files"])
assert len(set(outs)) == n, "an output twice"
names = sorted(f for f in os.listdir(single) if f.endswith(".png"))
assert names == outs, (names, outs)
assert sorted(f for f in os.listdir(array) if f.endswith(".png")) == names
for f in names:
    a, b = open(os.path.join(single, f), "rb").read(), open(os.path.join(array, f), "rb").read()
    assert a == b, f + " differs from the single-process batch"
left = [f for f in os.listdir(array) if f.startswith(".gltf-preview-tmp-")]
assert not left, left
PY
# Again: every output is up to date, nothing is rendered.
ids=$(submit) || { cat "$work"/logs/* 2>/dev/null; fail "the second submission failed (jobs $ids)"; }
echo "jobs: $ids"
python3 - "$all" "$work/single" "$work/array" 40 skipped <<'PY' || fail "second submission"
import json, sys
s = json.load(open(sys.argv[1]))["summary"]
print("merged again:", {k: s[k] for k in ("files", "rendered", "skipped", "failed", "exit_code")})
assert s["files"] == 40 and s["skipped"] == 40 and s["rendered"] == 0 and s["exit_code"] == 0, s
PY
echo "PASS"
