#!/usr/bin/env bash
# `labanseg segment` on a take with a long gap (the issue's "Must show": a clear message, no
# segment across it, no NaN): a real C3D take (HDM05) lengthened to 10 s with every marker
# missing for 1 s. Each method must warn once, naming the gap's native frames and seconds, and
# write no segment that has a frame inside it; a short gap (0.2 s) must not warn.
# Usage: bash segment_gaps_cli.sh LABANSEG_BIN DATA_DIR
set -uo pipefail
source "$(dirname "$0")/lib/cli_test_lib.sh"
model="$root/assets/models/effort.lsm"
c3d="$data/hdm05/HDM_dg_06-03_03_120.c3d"
if [ ! -f "$c3d" ]; then
  if [ "${LABANSEG_REQUIRE_DATA:-0}" = 1 ]; then fail "shared data required but missing: $c3d"; fi
  echo "SKIPPED (no shared data at $data): segment on a take with a long gap"
  finish
  exit
fi

# 1200 native frames at 120 Hz; frames 480-599 (0-based; 481-600 in the JSON's 1-based native
# frames) missing: 1.0 s.
python3 "$root/tests/cli/lib/make_gap_c3d.py" "$c3d" "$tmp/gap.c3d" 1200 480 599 || fail "make_gap_c3d.py"
python3 "$root/tests/cli/lib/make_gap_c3d.py" "$c3d" "$tmp/short_gap.c3d" 1200 480 503 || fail "make_gap_c3d.py"

# check_gap JSON STDERR: one warning line naming native frames ~481-600 and ~1 s, and no segment
# of the JSON with a native frame inside the gap; every number finite.
check_gap() {
  python3 - "$1" "$2" <<'PY' || return 1
import json, math, re, sys
err = [l for l in open(sys.argv[2]).read().splitlines() if "gap of" in l]
assert len(err) == 1, "expected one gap warning, got %r" % err
m = re.search(r"gap of ([0-9.]+) s without a valid pose at native frames (\d+)-(\d+) \(([0-9.]+)-([0-9.]+) s\)", err[0])
assert m, err[0]
seconds, first, last = float(m.group(1)), int(m.group(2)), int(m.group(3))
assert abs(seconds - 1.0) <= 0.1 and abs(first - 481) <= 4 and abs(last - 600) <= 4, err[0]
assert abs(float(m.group(4)) - 4.0) <= 0.05, err[0]
def finite(x):
    if isinstance(x, float): return math.isfinite(x)
    if isinstance(x, dict): return all(finite(v) for v in x.values())
    if isinstance(x, list): return all(finite(v) for v in x)
    return True
doc = json.load(open(sys.argv[1]))
assert finite(doc), "a non-finite number in the JSON"
for s in doc["segments"]:
    assert s["end_frame"] < 481 or s["start_frame"] > 600, "segment %r crosses the gap" % s
    assert 1 <= s["start_frame"] < s["end_frame"] <= doc["native_frames"], s
PY
}

run_case() {  # run_case NAME ARGS...
  local name="$1"; shift
  if "$bin" segment "$tmp/gap.c3d" "$@" --out "$tmp/$name.json" > "$tmp/out" 2> "$tmp/err" &&
     check_gap "$tmp/$name.json" "$tmp/err"; then
    ok
  else
    fail "gap take, $name: $(cat "$tmp/err")"
  fi
}

run_case velocity --method velocity
if [ -f "$model" ]; then
  # lma-paper at its threshold before the benchmark tuned it to 0.1 (docs/benchmark_start.json).
  echo '{"method": "lma-paper", "params": {"pruned_speed_threshold": 1.5}}' > "$tmp/paper.json"
  run_case lma_pruned --method lma-paper --model "$model" --params "$tmp/paper.json" --heatmap "$tmp/lma_pruned.png"
  run_case lma_dense --method lma-paper --model "$model" --search dense
  run_case lma --method lma --model "$model"
  # Without the gap handling the paper's pruned search put segments across this gap; it must
  # still find segments on both sides.
  if python3 -c "
import json, sys
s = json.load(open('$tmp/lma_pruned.json'))['segments']
sys.exit(0 if any(x['end_frame'] < 481 for x in s) and any(x['start_frame'] > 600 for x in s) else 1)"; then
    ok
  else
    fail "lma-paper: no segments on both sides of the gap"
  fi
else
  echo "SKIPPED (no default model at $model): lma methods on the gap take"
fi

# A 0.2 s gap is not long: no warning.
if "$bin" segment "$tmp/short_gap.c3d" --method velocity --out "$tmp/short.json" > "$tmp/out" 2> "$tmp/err" &&
   ! grep -q "gap of" "$tmp/err"; then
  ok
else
  fail "short gap: $(cat "$tmp/err")"
fi

finish
