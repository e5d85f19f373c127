#!/usr/bin/env bash
# `labanseg behaviours` (issue 21): on the sample take the behaviours JSON tiles the take in native
# frames (1-based, inclusive) with a type each, --out writes the same JSON, --picture a PNG; with
# the shared data, CMU 86_01 against its behaviour truth prints the frame accuracy and finds the
# second walk's type equal to the first's; eval --behaviours reports the same accuracy once per
# take; bad input and bad options are one-line errors.
# Usage: bash behaviours_cli.sh LABANSEG_BIN DATA_DIR
set -uo pipefail
source "$(dirname "$0")/lib/cli_test_lib.sh"
sample="$root/assets/takes/sample.bvh"

if "$bin" behaviours "$sample" --json --out "$tmp/b.json" --picture "$tmp/b.png" > "$tmp/stdout.json" 2> "$tmp/err" &&
   python3 - "$tmp/stdout.json" "$tmp/b.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
assert j == json.load(open(sys.argv[2])), "--out differs from stdout"
assert j["format"] == "labanseg-behaviours" and j["version"] == 1
b = j["behaviours"]
assert b and b[0]["start_frame"] == 1 and b[-1]["end_frame"] == j["native_frames"], b
for x, y in zip(b, b[1:]):
    assert y["start_frame"] == x["end_frame"] + 1, (x, y)
    assert y["type"] != x["type"], "neighbours of one type must be joined"
assert all(0 <= x["type"] < j["types"] and 0.0 <= x["type_similarity"] <= 1.0 for x in b)
PY
then ok; else fail "behaviours --json --out on the sample: $(cat "$tmp/err")"; fi
if [ -s "$tmp/b.png" ] && [ "$(head -c 4 "$tmp/b.png" | tail -c 3)" = "PNG" ]; then ok; else fail "--picture wrote no PNG"; fi

if [ -d "$data/cmu86" ]; then
  if "$bin" behaviours "$data/cmu86/86_01.amc" --truth "$data/cmu86/86_01.behaviours.csv" --json > "$tmp/86.json" 2> "$tmp/86.err" &&
     grep -qE "frame accuracy against .*: strict [0-9.]+ %, tolerant [0-9.]+ %" "$tmp/86.err" &&
     python3 - "$tmp/86.json" <<'PY'
import json, sys
b = json.load(open(sys.argv[1]))["behaviours"]
# 86_01 opens with a walk (native 1-550) and walks again from 1151 to 1980: the behaviours
# covering the middle of each get one type.
def type_at(frame):
    return next(x["type"] for x in b if x["start_frame"] <= frame <= x["end_frame"])
assert type_at(275) == type_at(1565), b
PY
  then ok; else fail "behaviours on 86_01: $(cat "$tmp/86.err")"; fi
  if "$bin" eval "$data/cmu86/86_01.amc" --truth "$data/cmu86/86_01.motions.csv" \
       --behaviours "$data/cmu86/86_01.behaviours.csv" --method velocity > "$tmp/eval.txt" 2>&1 &&
     grep -qE "86_01.amc: [0-9]+ behaviours of [0-9]+ types \([0-9]+ labels\): strict" "$tmp/eval.txt" &&
     grep -q "Motion type purity" "$tmp/eval.txt" && grep -q "motion types of the truth spans" "$tmp/eval.txt"; then
    ok; else fail "eval --behaviours: $(cat "$tmp/eval.txt")"; fi
else
  echo "SKIPPED (no shared data): behaviours on CMU 86_01"
fi

expect_error "missing.bvh" behaviours "$tmp/missing.bvh"
expect_error "expected one TAKE file" behaviours
expect_error "--kernel-s must be at least" behaviours "$sample" --kernel-s 0
expect_error "--peak-fraction is 0..1" behaviours "$sample" --peak-fraction 2
expect_error "--type-distance is a distance in body units" eval "$sample" --truth "$root/assets/takes/sample.truth.csv" \
  --method velocity --type-distance 0
finish
