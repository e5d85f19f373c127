#!/usr/bin/env bash
# `labanseg eval` and `labanseg tune` end to end: the paper's Table 3 on the real CMU 86_01
# take against its motion spans, behaviour-level recall/precision, the JSON report and its
# invariants, the chart, a params file from tune read back by eval, and bad input (missing
# truth file, bad CSV line, bad params file) giving a one-line error and a non-zero exit.
# Usage: bash eval_cli.sh LABANSEG_BIN DATA_DIR
set -uo pipefail
source "$(dirname "$0")/lib/cli_test_lib.sh"

# One-line error on stderr, non-zero exit, the message containing $1.

# --- bad input (needs no data) ---------------------------------------------------------
printf 'start_frame,end_frame\n1,10\n' > "$tmp/good.csv"
printf 'start_frame,end_frame\n1,10\n20,abc\n' > "$tmp/bad.csv"
printf '{"method": "velocity", "params": {"peak_speed": "fast"}}' > "$tmp/bad_params.json"
sample="$(dirname "$0")/../../assets/takes/sample.bvh"
expect_error "missing.csv" eval "$sample" --truth "$tmp/missing.csv"
expect_error "bad.csv:3" eval "$sample" --truth "$tmp/bad.csv"
expect_error "one --truth CSV per TAKE" eval "$sample"
expect_error "unknown method 'nope'" eval "$sample" --truth "$tmp/good.csv" --method nope
expect_error "peak_speed" eval "$sample" --truth "$tmp/good.csv" --params "$tmp/bad_params.json"
expect_error "no-such-take.bvh" eval "$tmp/no-such-take.bvh" --truth "$tmp/good.csv"
expect_error "--tolerance" eval "$sample" --truth "$tmp/good.csv" --tolerance -1
expect_error "--method M is required" tune "$sample" --truth "$tmp/good.csv" --out "$tmp/p.json"
expect_error "bad.csv:3" tune "$sample" --truth "$tmp/bad.csv" --method grid --out "$tmp/p.json"

# --- the synthetic sample: tune writes a params file that eval reads back ----------------
if [ -f "$sample" ]; then
  truth="${sample%.bvh}.truth.csv"
  if "$bin" tune "$sample" --truth "$truth" --method velocity --out "$tmp/velocity.json" > "$tmp/tune.txt" 2>&1; then
    ok
    tuned=$(node -e 'const p=require(process.argv[1]); if(p.method!=="velocity"||typeof p.params.peak_speed!=="number"||!Array.isArray(p.tuned_on)) process.exit(1); console.log(p.score)' "$tmp/velocity.json") \
      || fail "tune wrote a malformed params file: $(cat "$tmp/velocity.json")"
    # eval with the tuned parameters reproduces the tuned score.
    got=$("$bin" eval "$sample" --truth "$truth" --params "$tmp/velocity.json" --json | node -e \
      'let s="";process.stdin.on("data",d=>s+=d).on("end",()=>{const j=JSON.parse(s);console.log(j.methods[0].similarity)})')
    if [ "$got" = "$tuned" ]; then ok; else fail "eval --params gives $got, tune reported $tuned"; fi
  else
    fail "tune on the sample failed: $(cat "$tmp/tune.txt")"
  fi
else
  fail "no sample take at $sample"
fi

# --- real data: CMU 86_01 ---------------------------------------------------------------
take="$data/cmu86/86_01.amc"
if [ ! -f "$take" ]; then
  if [ "${LABANSEG_REQUIRE_DATA:-0}" = "1" ]; then
    fail "shared data required (LABANSEG_REQUIRE_DATA=1) but $take is missing"
  else
    echo "SKIPPED (no shared data at $data): eval on 86_01"
  fi
else
  motions="$data/cmu86/86_01.motions.csv"
  behaviours="$data/cmu86/86_01.behaviours.csv"
  baselines="velocity,kcs,pca,grid,random"
  if "$bin" eval "$take" --truth "$motions" --behaviours "$behaviours" --method "$baselines" --chart "$tmp/fig7.png" > "$tmp/table.txt" 2> "$tmp/err"; then
    ok
    cat "$tmp/table.txt"
    for row in "Matched" "Unmatched in manual" "Unmatched in automatic" "Similarity score" \
               "Behaviour boundary recall" "Behaviour boundary precision" "Pair AUC"; do
      grep -q "^$row" "$tmp/table.txt" && ok || fail "table lacks the row '$row'"
    done
    for m in velocity kcs pca grid random; do
      grep -q " $m" "$tmp/table.txt" && ok || fail "table lacks method $m"
    done
    # A PNG was written (signature bytes 89 50 4E 47).
    if [ "$(head -c 4 "$tmp/fig7.png" | od -An -tx1 | tr -d ' \n')" = "89504e47" ]; then ok; else fail "--chart wrote no PNG"; fi
  else
    fail "eval on 86_01 failed: $(cat "$tmp/err")"
  fi
  # JSON: for every method, matched + unmatched in manual = the 13 spans; matched + unmatched
  # automatic = its segments; similarity = TP - (FP + FN) / 2; 6 interior behaviour
  # boundaries; grid's constant scores give a pair AUC of exactly 0.5.
  if "$bin" eval "$take" --truth "$motions" --behaviours "$behaviours" --method "$baselines" --json > "$tmp/eval.json" 2> "$tmp/err"; then
    if node -e '
      const j = require(process.argv[1]);
      const bad = [];
      if (j.methods.length !== 5) bad.push("expected 5 methods");
      for (const m of j.methods) {
        if (m.matched + m.unmatched_manual !== 13) bad.push(m.method + ": TP+FN != 13");
        if (m.matched + m.unmatched_auto !== m.segments) bad.push(m.method + ": TP+FP != segments");
        if (Math.abs(m.similarity - (m.matched - (m.unmatched_auto + m.unmatched_manual) / 2)) > 1e-9) bad.push(m.method + ": Eq. 3");
        if (!m.behaviour || m.behaviour.truth_boundaries !== 6) bad.push(m.method + ": behaviour boundaries != 6");
        if (m.behaviour && (m.behaviour.recall < 0 || m.behaviour.recall > 1)) bad.push(m.method + ": recall range");
      }
      const grid = j.methods.find(m => m.method === "grid");
      if (!grid || grid.pair_auc !== 0.5) bad.push("grid pair AUC != 0.5");
      const vel = j.methods.find(m => m.method === "velocity");
      if (!vel || typeof vel.pair_auc !== "number" || vel.pairs < 100) bad.push("velocity exposes no candidate pairs");
      if (bad.length) { console.log(bad.join("; ")); process.exit(1); }
    ' "$tmp/eval.json"; then ok; else fail "JSON invariants on 86_01"; fi
  else
    fail "eval --json on 86_01 failed: $(cat "$tmp/err")"
  fi
  # The same take and truth evaluated twice (two "takes"): every count doubles.
  if "$bin" eval "$take" "$take" --truth "$motions" "$motions" --method grid,velocity --json > "$tmp/twice.json" 2> "$tmp/err"; then
    node -e '
      const a = require(process.argv[1]), b = require(process.argv[2]);
      for (const m of b.methods) {
        const one = a.methods.find(x => x.method === m.method);
        if (m.matched !== 2 * one.matched || m.unmatched_auto !== 2 * one.unmatched_auto) process.exit(1);
      }' "$tmp/eval.json" "$tmp/twice.json" && ok || fail "two copies of a take do not double the counts"
  else
    fail "eval of two takes failed: $(cat "$tmp/err")"
  fi
fi

echo "eval_cli: $passes passed, $failures failed"
[ "$failures" -eq 0 ]
