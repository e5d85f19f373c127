#!/usr/bin/env bash
# `labanseg batch` (issue 23's "Must show"): a folder of takes in every format the loaders read
# (BVH, ASF/AMC, C3D, glTF) with one corrupt file, segmented
#   1. in one run (--jobs 2): every take's segments JSON, summary.csv/.json, the corrupt take
#      reported with a one-line error naming it, exit code 2;
#   2. in 3 shards run at once, then --merge: the same segments files and the same merged
#      summary (but the time taken and "reused" columns), each take in exactly one shard;
#   3. killed half way and rerun: the rerun reuses what the killed run finished (records and
#      segments untouched) and does the rest, ending with the same outputs as run 1;
# and Slurm's environment choosing the shard, --heatmaps, usage errors (exit 1).
# Usage: bash batch_cli.sh LABANSEG_BIN DATA_DIR
set -uo pipefail
source "$(dirname "$0")/lib/cli_test_lib.sh"
sample="$root/assets/takes/sample.bvh"

lib="$tmp/lib"
mkdir -p "$lib/synthetic" "$lib/broken"
cp "$sample" "$lib/synthetic/sample.bvh"
for i in 1 2 3 4 5; do cp "$sample" "$lib/synthetic/copy_$i.bvh"; done  # enough work to kill a run half way
head -c 2000 "$sample" > "$lib/broken/cut_short.bvh"
# A glTF take: the sample exported as one clip (labanseg export; the glTF loader reads it back).
"$bin" segment "$sample" --method grid --out "$tmp/grid.json" > /dev/null 2>&1 &&
  "$bin" export "$sample" --segments "$tmp/grid.json" --accept 1 --out "$lib/synthetic/sample_clip.glb" > /dev/null 2>&1 ||
  fail "making the glTF take"
if [ -d "$data/cmu86" ]; then
  mkdir -p "$lib/cmu" "$lib/hdm05" "$lib/bandai" "$lib/perform"
  cp "$data/cmu86/86.asf" "$data/cmu86/86_01.amc" "$data/cmu13/13.asf" "$data/cmu13/13_29.amc" "$lib/cmu/"
  cp "$data/hdm05/HDM_dg_06-03_03_120.c3d" "$data/hdm05/HDM_dg.asf" "$data/hdm05/HDM_dg_06-03_03_120.amc" "$lib/hdm05/"
  for f in $(ls "$data/bandai1"/*.bvh | head -12); do cp "$f" "$lib/bandai/"; done
  for f in $(ls "$data/perform-effort"/*.bvh | head -6); do cp "$f" "$lib/perform/"; done
else
  if [ "${LABANSEG_REQUIRE_DATA:-0}" = 1 ]; then fail "shared data required but missing: $data"; fi
  echo "SKIPPED (no shared data at $data): batch over real CMU, HDM05, Bandai and PERFORM takes (synthetic ones only)"
fi
takes=$(find "$lib" -name '*.bvh' -o -name '*.amc' -o -name '*.c3d' -o -name '*.glb' | wc -l)

# summary_body DIR: summary.csv without the seconds and reused columns (they differ between runs).
summary_body() {
  python3 - "$1/summary.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
for r in rows:
    r.pop("seconds"); r.pop("reused")
    print(",".join(r.values()))
PY
}
segments_files() { (cd "$1" && find . -name '*.segments.json' | sort); }
same_segments() {  # same_segments DIR_A DIR_B: the same segments files, byte for byte
  [ "$(segments_files "$1")" = "$(segments_files "$2")" ] || return 1
  for f in $(segments_files "$1"); do cmp -s "$1/$f" "$2/$f" || return 1; done
}

# 1. One run.
"$bin" batch "$lib" --out "$tmp/one" --jobs 2 > "$tmp/one.out" 2> "$tmp/one.err"
rc=$?
if [ $rc -eq 2 ]; then ok; else fail "one run: exit $rc, expected 2 (one corrupt take): $(tail -3 "$tmp/one.err")"; fi
python3 - "$tmp/one" "$takes" <<'PY' && ok || fail "one run: summary"
import csv, json, os, sys
out, takes = sys.argv[1], int(sys.argv[2])
rows = list(csv.DictReader(open(os.path.join(out, "summary.csv"))))
assert len(rows) == takes, (len(rows), takes)
doc = json.load(open(os.path.join(out, "summary.json")))
assert doc["totals"]["takes"] == takes and doc["totals"]["failed"] == 1, doc["totals"]
formats = {r["format"] for r in rows if r["status"] == "ok"}
bad = [r for r in rows if r["status"] == "failed"]
assert len(bad) == 1 and bad[0]["take"] == "lib/broken/cut_short.bvh", bad
assert "cut_short.bvh:" in bad[0]["error"] and "\n" not in bad[0]["error"], bad[0]["error"]
for r in rows:
    if r["status"] != "ok": continue
    seg = json.load(open(os.path.join(out, r["take"] + ".segments.json")))
    assert len(seg["segments"]) == int(r["segments"]), r
    assert seg["method"] == "lma", seg["method"]
    assert float(r["duration_s"]) > 0.5, r
print(sorted(formats))
assert {"BVH", "glTF"} <= formats, formats
if takes > 9: assert {"ASF/AMC", "C3D"} <= formats, formats
PY
if grep -q "lib/broken/cut_short.bvh: failed: .*cut_short.bvh:[0-9]*: " "$tmp/one.err"; then ok; else fail "the failed take's log line: $(cat "$tmp/one.err")"; fi

# 2. Three shards at once, then merged.
pids=()
for i in 0 1 2; do
  "$bin" batch "$lib" --out "$tmp/sharded" --shard "$i/3" > "$tmp/shard$i.out" 2>&1 &
  pids+=($!)
done
codes=""
for p in "${pids[@]}"; do wait "$p"; codes="$codes $?"; done
if [ "$(echo $codes | tr ' ' '\n' | sort | tr -d '\n')" = "002" ]; then ok; else fail "shard exit codes:$codes (expected two 0 and one 2)"; fi
"$bin" batch --merge "$tmp/sharded" > "$tmp/merge.out" 2>&1
rc=$?
if [ $rc -eq 2 ]; then ok; else fail "merge: exit $rc: $(cat "$tmp/merge.out")"; fi
if [ "$(summary_body "$tmp/sharded")" = "$(summary_body "$tmp/one")" ]; then ok; else
  fail "merged summary differs from the one run's: $(diff <(summary_body "$tmp/sharded") <(summary_body "$tmp/one"))"; fi
if same_segments "$tmp/sharded" "$tmp/one"; then ok; else fail "sharded segments files differ from the one run's"; fi
total=0
for i in 0 1 2; do
  n=$(python3 -c "import json,sys; print(len(json.load(open(sys.argv[1]))['takes']))" "$tmp/sharded/summary.shard-$i-of-3.json")
  total=$((total + n))
done
if [ "$total" -eq "$takes" ]; then ok; else fail "the shards hold $total takes, the library $takes"; fi

# Slurm's environment chooses the same shard as --shard (array 1-3: task 2 is shard 1 of 3).
SLURM_ARRAY_TASK_ID=2 SLURM_ARRAY_TASK_MIN=1 SLURM_ARRAY_TASK_COUNT=3 "$bin" batch "$lib" --out "$tmp/slurm" > /dev/null 2>&1
if cmp -s <(python3 -c "import json,sys; print([t['take'] for t in json.load(open(sys.argv[1]))['takes']])" "$tmp/slurm/summary.shard-1-of-3.json") \
          <(python3 -c "import json,sys; print([t['take'] for t in json.load(open(sys.argv[1]))['takes']])" "$tmp/sharded/summary.shard-1-of-3.json"); then
  ok; else fail "SLURM_ARRAY_TASK_ID=2 (of 1-3) did not run shard 1 of 3"; fi

# 3. Killed half way, then rerun.
"$bin" batch "$lib" --out "$tmp/killed" --jobs 1 > "$tmp/killed.out" 2>&1 &
pid=$!
records=0
for _ in $(seq 1 600); do
  records=$(find "$tmp/killed" -name '*.batch.json' 2> /dev/null | wc -l)
  [ "$records" -ge 2 ] && break
  sleep 0.02
done
kill -9 "$pid" 2> /dev/null
wait "$pid" 2> /dev/null
records=$(find "$tmp/killed" -name '*.batch.json' | wc -l)
if [ "$records" -ge 2 ] && [ "$records" -lt $((takes - 1)) ]; then ok; else
  fail "the run was to be killed half way: $records of $((takes - 1)) takes done"; fi
find "$tmp/killed" -name '*.batch.json' -printf '%p %T@\n' | sort > "$tmp/before"
"$bin" batch "$lib" --out "$tmp/killed" --jobs 1 > "$tmp/rerun.out" 2> "$tmp/rerun.err"
rc=$?
if [ $rc -eq 2 ]; then ok; else fail "rerun: exit $rc"; fi
reused=$(grep -c ": up to date" "$tmp/rerun.err")
if [ "$reused" -eq "$records" ]; then ok; else fail "rerun reused $reused takes, the killed run had finished $records"; fi
find "$tmp/killed" -name '*.batch.json' -printf '%p %T@\n' | sort | grep -F -x -f "$tmp/before" > "$tmp/kept"
if cmp -s "$tmp/before" "$tmp/kept"; then ok; else fail "the rerun rewrote takes the killed run had finished"; fi
if same_segments "$tmp/killed" "$tmp/one" && [ "$(summary_body "$tmp/killed")" = "$(summary_body "$tmp/one")" ]; then ok; else
  fail "after the rerun, outputs differ from the one run's"; fi
if ! find "$tmp/killed" -name '*.tmp*' | grep -q .; then ok; else fail "temporary files left: $(find "$tmp/killed" -name '*.tmp*')"; fi

# --heatmaps: a PNG beside the segments.
"$bin" batch "$lib/synthetic/sample.bvh" --out "$tmp/heat" --heatmaps > /dev/null 2>&1
if [ "$(head -c 4 "$tmp/heat/sample.bvh.heatmap.png" 2> /dev/null | od -An -c | tr -d ' ')" = "211PNG" ]; then ok; else
  fail "--heatmaps wrote no PNG"; fi

# Usage errors: exit 1, one line (then the usage).
expect_usage() {  # expect_usage TEXT ARGS...
  local want="$1"; shift
  "$bin" batch "$@" > /dev/null 2> "$tmp/err"
  local rc=$?
  if [ $rc -eq 1 ] && grep -q -- "$want" "$tmp/err"; then ok; else fail "batch $*: exit $rc, stderr $(cat "$tmp/err")"; fi
}
expect_usage "expected at least one INPUT" --out "$tmp/x"
expect_usage "--out DIR is required" "$lib"
expect_usage "outside 0..2" "$lib" --out "$tmp/x" --shard 3/3
expect_usage "no such file or folder" "$tmp/missing" --out "$tmp/x"
export JOB_COMPLETION_INDEX=1  # a Kubernetes Indexed Job's pod, without the Job's completions
expect_usage "--shard-count" "$lib" --out "$tmp/x"
unset JOB_COMPLETION_INDEX
rm -f "$tmp/sharded/summary.shard-2-of-3.json"
expect_usage "shard(s) 2 of 3" --merge "$tmp/sharded"
finish
