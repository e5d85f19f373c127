#!/usr/bin/env bash
# `labanseg segment` end to end on the embedded sample take: every method writes the segments
# JSON of DESIGN.md; the LMA methods draw the heatmap PNG; bad input gives a one-line error and
# a non-zero exit. Real takes (86_01, a long gap-free ASF/AMC) run when the shared data exists.
# Usage: bash segment_cli.sh LABANSEG_BIN DATA_DIR
set -uo pipefail
source "$(dirname "$0")/lib/cli_test_lib.sh"
sample="$root/assets/takes/sample.bvh"
model="$root/assets/models/effort.lsm"

# Checks a segments JSON: the DESIGN.md fields, frames within the take, no NaN.
check_json() {
  python3 - "$1" "$2" <<'PY' || return 1
import json, math, sys
doc = json.load(open(sys.argv[1]))
assert doc["format"] == "labanseg-segments" and doc["version"] == 1
assert doc["method"] == sys.argv[2], doc["method"]
n = doc["native_frames"]
for s in doc["segments"]:
    for k in ("id", "start_frame", "end_frame", "start_s", "end_s", "confidence", "limb"):
        assert k in s, k
    assert 1 <= s["start_frame"] < s["end_frame"] <= n, s
    assert 0.0 <= s["confidence"] <= 1.0
    assert all(math.isfinite(v) for v in (s["start_s"], s["end_s"], s["confidence"]))
    for outputs in s.get("effort", {}).values():
        assert len(outputs) == 3 and all(math.isfinite(v) for v in outputs)
assert len(doc["segments"]) > 0
PY
}

# kcs and random at their values before the benchmark tuned them (docs/benchmark_start.json):
# tuned on all sources they propose nothing on the sample, and check_json reads segments.
echo '{"method": "kcs", "params": {"min_swing": 0.5}}' > "$tmp/kcs.params.json"
echo '{"method": "random", "params": {"keep_fraction": 0.3}}' > "$tmp/random.params.json"
for m in velocity kcs pca grid random; do
  params=()
  [ -f "$tmp/$m.params.json" ] && params=(--params "$tmp/$m.params.json")
  if "$bin" segment "$sample" --method "$m" "${params[@]}" --out "$tmp/$m.json" > "$tmp/out" 2> "$tmp/err" && check_json "$tmp/$m.json" "$m"; then
    ok
  else
    fail "segment --method $m: $(cat "$tmp/err")"
  fi
done

if [ -f "$model" ]; then
  for search in pruned dense; do
    if "$bin" segment "$sample" --method lma-paper --model "$model" --search "$search" --out "$tmp/lma_$search.json" \
         --heatmap "$tmp/lma_$search.png" --truth "$root/assets/takes/sample.truth.csv" > "$tmp/out" 2> "$tmp/err" &&
       check_json "$tmp/lma_$search.json" lma-paper && [ -s "$tmp/lma_$search.png" ]; then
      ok
    else
      fail "segment lma-paper --search $search: $(cat "$tmp/err")"
    fi
  done
  # Identical across runs and thread counts.
  "$bin" segment "$sample" --method lma-paper --model "$model" --threads 1 --out "$tmp/t1.json" > /dev/null 2>&1
  "$bin" segment "$sample" --method lma-paper --model "$model" --threads 2 --out "$tmp/t2.json" > /dev/null 2>&1
  if cmp -s "$tmp/t1.json" "$tmp/t2.json"; then ok; else fail "lma-paper differs between 1 and 2 threads"; fi
else
  echo "SKIPPED (no default model at $model): lma-paper segmentation"
fi

# Bad input.
head -c 2000 "$sample" > "$tmp/truncated.bvh"
expect_error "truncated.bvh" segment "$tmp/truncated.bvh" --method velocity
expect_error "unknown method" segment "$sample" --method nope
expect_error "no such\|cannot open" segment "$tmp/missing.bvh" --method velocity
expect_error "needs an Effort model\|not a\|effort model" segment "$sample" --method lma-paper --model "$tmp/truncated.bvh"
expect_error "--search" segment "$sample" --method velocity --search dense
# A take shorter than the shortest segment (20 frames at 30 Hz = 0.67 s).
python3 - "$sample" "$tmp/short.bvh" <<'PY'
import sys
text = open(sys.argv[1]).read()
head, motion = text.split("MOTION", 1)
lines = motion.strip().splitlines()
frames = lines[2:2 + 12]
open(sys.argv[2], "w").write(head + "MOTION\nFrames: 12\n" + lines[1] + "\n" + "\n".join(frames) + "\n")
PY
expect_error "needs at least 20" segment "$tmp/short.bvh" --method velocity
[ -f "$model" ] && expect_error "needs at least 20" segment "$tmp/short.bvh" --method lma-paper --model "$model"

if [ -d "$data" ]; then
  if "$bin" segment "$data/cmu86/86_01.amc" --method velocity --out "$tmp/86.json" > "$tmp/out" 2> "$tmp/err" &&
     check_json "$tmp/86.json" velocity; then ok; else fail "86_01 velocity: $(cat "$tmp/err")"; fi
elif [ "${LABANSEG_REQUIRE_DATA:-0}" = 1 ]; then
  fail "shared data required but missing: $data"
else
  echo "SKIPPED (no shared data at $data): segment on 86_01"
fi

echo "$passes passed, $failures failed"
[ "$failures" -eq 0 ]
