#!/usr/bin/env bash
# `eval --suite` and `tune --suite` (benchmark_suite.h, docs/benchmark.md): a suite of two
# sources (the sample take twice, once with a role file it does not need), tuning with a source
# held out names the others, eval of one source labels its takes and reports boundary F1, and
# misuse (--source without --suite, both --source and --hold-out, an unknown source, takes and a
# suite together) is a one-line error.
# Usage: bash suite_cli.sh LABANSEG_BIN DATA_DIR
set -uo pipefail
source "$(dirname "$0")/lib/cli_test_lib.sh"
mkdir -p "$tmp/suite"
cp "$root/assets/takes/sample.bvh" "$root/assets/takes/sample.truth.csv" "$tmp/suite/"
echo '{"pelvis": "Hips"}' > "$tmp/suite/roles.json"
cat > "$tmp/suite/suite.json" <<'JSON'
{"version": 1, "sources": [
  {"name": "first", "takes": [{"take": "sample.bvh", "truth": "sample.truth.csv"}]},
  {"name": "second", "takes": [{"take": "sample.bvh", "truth": "sample.truth.csv", "roles": "roles.json"}]},
  {"name": "shown", "tuned": false, "takes": [{"take": "sample.bvh", "behaviours": "sample.truth.csv"}]}]}
JSON
suite="$tmp/suite/suite.json"

if "$bin" tune --suite "$suite" --hold-out first --method velocity --max-evaluations 5 --out "$tmp/p.json" \
     > "$tmp/out" 2> "$tmp/err" && grep -q "on 1 source(s) (second)" "$tmp/out" && [ -s "$tmp/p.json" ]; then
  ok; else fail "tune --hold-out: $(cat "$tmp/out" "$tmp/err")"; fi
# Without --hold-out every tuned source, never the reported-only one.
if "$bin" tune --suite "$suite" --method grid --max-evaluations 3 --out "$tmp/g.json" > "$tmp/out" 2> "$tmp/err" &&
   grep -q "on 2 source(s) (first, second)" "$tmp/out"; then ok; else fail "tune --suite: $(cat "$tmp/out" "$tmp/err")"; fi
if "$bin" eval --suite "$suite" --source second --method velocity --params "$tmp/p.json" --json > "$tmp/e.json" 2> "$tmp/err" &&
   python3 - "$tmp/e.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
assert [t["source"] for t in j["takes"]] == ["second"], j["takes"]
m = j["methods"][0]
b = m["boundary"]
assert 0.0 <= b["f1"] <= 1.0 and b["truth_boundaries"] > 0, b
assert m["per_take"][0]["manual_spans"] > 0
PY
then ok; else fail "eval --suite --source: $(cat "$tmp/err")"; fi
# The reported-only source: behaviour truth without motion truth.
if "$bin" eval --suite "$suite" --source shown --method velocity --json > "$tmp/s.json" 2> "$tmp/err" &&
   python3 -c "import json,sys; m=json.load(open(sys.argv[1]))['methods'][0]; assert m['behaviour']['truth_boundaries'] > 0" "$tmp/s.json"; then
  ok; else fail "eval of a behaviours-only source: $(cat "$tmp/err")"; fi
if "$bin" eval --suite "$suite" --method velocity > "$tmp/out" 2> "$tmp/err" && grep -q "Boundary F1" "$tmp/out"; then
  ok; else fail "eval --suite table: $(cat "$tmp/err")"; fi

# --fixed holds a tuned parameter at its start; --learn-pair-weights fits lma's weights first.
echo '{"method": "velocity", "params": {"peak_speed": 7}}' > "$tmp/start.json"
if "$bin" tune --suite "$suite" --method velocity --params "$tmp/start.json" --fixed peak_speed --max-evaluations 6 \
     --out "$tmp/f.json" > "$tmp/out" 2> "$tmp/err" && grep -q "peak_speed *7 .*(fixed)" "$tmp/out" &&
   python3 -c "import json,sys; assert json.load(open(sys.argv[1]))['params']['peak_speed'] == 7" "$tmp/f.json"; then
  ok; else fail "tune --fixed: $(cat "$tmp/out" "$tmp/err")"; fi
model="$root/assets/models/effort.lsm"
# --free tunes a parameter that is not tuned by default (lma's behaviour candidates).
if [ -f "$model" ]; then
  echo '{"method": "lma", "params": {"behaviour_fraction": 0.5}}' > "$tmp/b.json"
  if "$bin" tune --suite "$suite" --method lma --model "$model" --params "$tmp/b.json" \
       --free behaviour_fraction,behaviour_score --max-evaluations 4 --out "$tmp/b_out.json" > "$tmp/out" 2> "$tmp/err" &&
     grep -q "behaviour_fraction .*(freed)" "$tmp/out" && grep -q "max_length_s .*(not tuned)" "$tmp/out"; then
    ok; else fail "tune --free: $(cat "$tmp/out" "$tmp/err")"; fi
fi
expect_error "--free: method velocity has no parameter 'nope'" tune --suite "$suite" --method velocity --free nope \
  --out "$tmp/x.json"
if [ -f "$model" ]; then
  if "$bin" tune --suite "$suite" --method lma --model "$model" --learn-pair-weights --max-evaluations 3 \
       --out "$tmp/l.json" > "$tmp/out" 2> "$tmp/err" &&
     grep -q "learned pair weights from [0-9]* candidate pairs ([0-9]* matching a truth span)" "$tmp/out" &&
     python3 - "$tmp/out" "$tmp/l.json" <<'PY'
import json, re, sys
learned = dict(re.findall(r"(w_\w+)=(-?[0-9.]+)", open(sys.argv[1]).read().split("\n")[0]))
params = json.load(open(sys.argv[2]))["params"]
assert learned and all(abs(params[k] - float(v)) < 1e-9 for k, v in learned.items()), (learned, params)
PY
  then
    ok; else fail "tune --learn-pair-weights: $(cat "$tmp/out" "$tmp/err")"; fi
else
  echo "SKIPPED (no default model at $model): tune --learn-pair-weights"
fi
expect_error "--learn-pair-weights is for --method lma" tune --suite "$suite" --method velocity --learn-pair-weights \
  --out "$tmp/x.json"
expect_error "--fixed: method velocity has no parameter 'nope'" tune --suite "$suite" --method velocity --fixed nope \
  --out "$tmp/x.json"

expect_error "--source and --hold-out need --suite FILE" eval "$root/assets/takes/sample.bvh" \
  --truth "$root/assets/takes/sample.truth.csv" --source first
expect_error "not both" tune --suite "$suite" --source first --hold-out second --method grid --out "$tmp/x.json"
expect_error "no source named 'third' (sources: first, second, shown)" tune --suite "$suite" --hold-out third \
  --method grid --out "$tmp/x.json"
expect_error "not both" eval "$root/assets/takes/sample.bvh" --truth "$root/assets/takes/sample.truth.csv" --suite "$suite"
echo '{"version": 1, "sources": [{"name": "a"}]}' > "$tmp/bad.json"
expect_error "bad.json: /sources/0: expected a non-empty array \"takes\"" eval --suite "$tmp/bad.json"
finish
