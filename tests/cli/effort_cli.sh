#!/usr/bin/env bash
# `labanseg effort` and `labanseg train` end to end: the default model tells a sudden from a
# sustained clip of the same action; --json gives one object per take, in order; a frame
# range and --no-standardize work; a corrupt, truncated or wrong-version model file and bad
# command lines give a one-line error and a non-zero exit; a small training run writes a
# model that `effort` reads.
# Usage: bash effort_cli.sh LABANSEG_BIN DATA_DIR
set -uo pipefail
source "$(dirname "$0")/lib/cli_test_lib.sh"
model="$(cd "$(dirname "$0")/../.." && pwd)/assets/models/effort.lsm"

# One-line error on stderr (plus a "usage:" line for usage errors), non-zero exit, containing $1.

# --- model files that must be refused (no data needed) ---------------------------------
if [ ! -f "$model" ]; then
  fail "default model $model is missing (make it with: labanseg train --out assets/models/effort.lsm)"
else
  cp "$model" "$tmp/corrupt.lsm"
  printf '\x55' | dd of="$tmp/corrupt.lsm" bs=1 seek=200 conv=notrunc 2> /dev/null
  head -c 100 "$model" > "$tmp/truncated.lsm"
  cp "$model" "$tmp/version.lsm"
  printf '\x07' | dd of="$tmp/version.lsm" bs=1 seek=8 conv=notrunc 2> /dev/null
  printf 'not a model at all, just some text that is long enough' > "$tmp/text.lsm"
  any="$(cd "$(dirname "$0")/../.." && pwd)/assets/takes/sample.bvh"
  [ -f "$any" ] || any="$data/perform-effort/Picking_0_0_0_0.bvh"
  expect_error "corrupt.lsm: effort model: byte 24: payload checksum" effort "$any" --model "$tmp/corrupt.lsm"
  expect_error "truncated.lsm: effort model: byte 16: payload size" effort "$any" --model "$tmp/truncated.lsm"
  expect_error "format version 7" effort "$any" --model "$tmp/version.lsm"
  expect_error "magic" effort "$any" --model "$tmp/text.lsm"
  expect_error "missing.lsm" effort "$any" --model "$tmp/missing.lsm"
fi
expect_error "expected at least one TAKE" effort
expect_error "go together" effort x.bvh --start-frame 3
expect_error "unknown option --bogus" effort x.bvh --bogus 1
expect_error "--arm expects" effort x.bvh --arm both
expect_error "--out MODEL is required" train
expect_error "--restarts must be" train --out "$tmp/m.lsm" --restarts 0
expect_error "not a folder" train --out "$tmp/m.lsm" --corpus "$tmp/nowhere" --quiet

# --- the default model on real clips ----------------------------------------------------
clips="$data/perform-effort"
if [ ! -d "$clips" ]; then
  if [ "${LABANSEG_REQUIRE_DATA:-0}" = "1" ]; then
    fail "shared data required (LABANSEG_REQUIRE_DATA=1) but $clips is missing"
  else
    echo "SKIPPED (no shared data at $data): effort on perform-effort clips"
  fi
elif [ -f "$model" ]; then
  # Same action and settings, Time sustained (-1) vs sudden (+1): file order space_weight_time_flow.
  for pair in "Picking_-1_-1_-1_0 Picking_-1_-1_1_0" "waving_1_0_-1_1 waving_1_0_1_1" "throwing_0_1_-1_1 throwing_0_1_1_1"; do
    set -- $pair
    if [ ! -f "$clips/$1.bvh" ] || [ ! -f "$clips/$2.bvh" ]; then fail "missing clip of pair $pair"; continue; fi
    if ! "$bin" effort "$clips/$1.bvh" "$clips/$2.bvh" --model "$model" --json > "$tmp/pair.json" 2> "$tmp/err"; then
      fail "effort on $pair: $(cat "$tmp/err")"; continue
    fi
    if node -e '
      const a = JSON.parse(require("fs").readFileSync(process.argv[1], "utf8"));
      const ok = Array.isArray(a) && a.length === 2 &&
        a[0].take.endsWith(process.argv[2] + ".bvh") && a[1].take.endsWith(process.argv[3] + ".bvh") &&
        a[0].effort.time.winner === "sustained" && a[1].effort.time.winner === "sudden" &&
        a[0].outputs.length === 12 && a[0].standardization === "across takes";
      if (!ok) { console.log(JSON.stringify(a.map(t => [t.take, t.effort && t.effort.time]))); process.exit(1); }
    ' "$tmp/pair.json" "$1" "$2"; then ok; else fail "effort on $pair is not sustained then sudden"; fi
  done
  # Text output: one block per take with the winning element per factor.
  if "$bin" effort "$clips/Picking_-1_-1_-1_0.bvh" "$clips/Picking_-1_-1_1_0.bvh" --model "$model" > "$tmp/text" 2>&1 &&
     [ "$(grep -c '^take ' "$tmp/text")" -eq 2 ] && [ "$(grep -c -- '-> ' "$tmp/text")" -eq 8 ] &&
     grep -q 'time .*-> sudden' "$tmp/text"; then ok; else fail "text output: $(cat "$tmp/text")"; fi
  # A frame range (native frames, 1-based) and the training-set standardisation of one take.
  if "$bin" effort "$clips/Picking_-1_-1_-1_0.bvh" --start-frame 10 --end-frame 80 --no-standardize --json --model "$model" > "$tmp/range.json" &&
     node -e 'const a=JSON.parse(require("fs").readFileSync(process.argv[1],"utf8")); if(a.length!==1||a[0].start_frame!==10||a[0].end_frame!==80||a[0].standardization!=="training set") process.exit(1)' "$tmp/range.json"; then
    ok; else fail "frame range / --no-standardize"; fi
  expect_error "beyond the take" effort "$clips/Picking_-1_-1_-1_0.bvh" --start-frame 10 --end-frame 100000 --model "$model"

  # A small training run (s = 1, one restart, fixed K and hidden size) writes a model that
  # `effort` reads.
  if "$bin" train --corpus "$clips" --out "$tmp/small.lsm" --max-shift 1 --restarts 1 --saliency-rounds 1 \
       --fixed-k 12 --fixed-hidden 3 --quiet > "$tmp/train.out" 2>&1 &&
     "$bin" effort "$clips/walking_0_0_0_0.bvh" "$clips/walking_0_1_1_1.bvh" --model "$tmp/small.lsm" --json > "$tmp/small.json" &&
     node -e 'const a=JSON.parse(require("fs").readFileSync(process.argv[1],"utf8")); if(a.length!==2||a[1].outputs.length!==12) process.exit(1)' "$tmp/small.json"; then
    ok; else fail "small training run: $(cat "$tmp/train.out")"; fi
fi

echo "effort_cli: $passes passed, $failures failed"
[ "$failures" -eq 0 ]
