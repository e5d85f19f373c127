#!/usr/bin/env bash
# `labanseg chain` end to end: three real perform-effort clips (one of them the 60 fps clip)
# chained into a BVH take whose frame count is the sum of the (resampled) clips, transitions
# and holds; the truth CSV has one span per clip with its action label; the same seed gives
# the same bytes, another seed other holds; `labanseg eval` scores the chain; bad input
# (mismatched skeleton, missing clip, missing options, refused 60 fps clip) gives a one-line
# error naming the clip and a non-zero exit.
# Usage: bash chain_cli.sh LABANSEG_BIN DATA_DIR
set -uo pipefail
source "$(dirname "$0")/lib/cli_test_lib.sh"

sample="$(dirname "$0")/../../assets/takes/sample.bvh"
expect_error "give at least one CLIP" chain --out "$tmp/c.bvh" --truth "$tmp/c.csv"
expect_error "--out TAKE.bvh and --truth FILE.csv are required" chain "$sample"
expect_error "no-such-clip.bvh" chain "$tmp/no-such-clip.bvh" --out "$tmp/c.bvh" --truth "$tmp/c.csv"
expect_error "--min-hold exceeds --max-hold" chain "$sample" --out "$tmp/c.bvh" --truth "$tmp/c.csv" --min-hold 2 --max-hold 1

pe="$data/perform-effort"
if [ ! -d "$pe" ]; then
  if [ "${LABANSEG_REQUIRE_DATA:-0}" = "1" ]; then
    fail "shared data required (LABANSEG_REQUIRE_DATA=1) but $pe is missing"
  else
    echo "SKIPPED (no shared data at $data): chain of perform-effort clips"
  fi
else
  clips=("$pe/Picking_1_0_1_1.bvh" "$pe/Pointing_0_0_0_0.bvh" "$pe/waving_-1_1_0_1.bvh")
  expect_error "sample.bvh: skeleton differs from" chain "${clips[0]}" "$sample" --out "$tmp/c.bvh" --truth "$tmp/c.csv"
  expect_error "Pointing_0_0_0_0.bvh: clip is at 60" chain "${clips[@]}" --no-resample --out "$tmp/c.bvh" --truth "$tmp/c.csv"
  [ ! -e "$tmp/c.bvh" ] && ok || fail "a failed chain left $tmp/c.bvh behind"

  if "$bin" chain "${clips[@]}" --seed 3 --out "$tmp/a.bvh" --truth "$tmp/a.csv" > "$tmp/chain.txt" 2> "$tmp/err"; then
    ok
    cat "$tmp/chain.txt"
    frames() { "$bin" info --json "$1" | node -e 'let s="";process.stdin.on("data",d=>s+=d).on("end",()=>console.log(JSON.parse(s).frames))'; }
    total=$(frames "$tmp/a.bvh")
    # Parts at 30 fps: the 60 fps clip of N frames becomes (N - 1) / 2 + 1 frames.
    p0=$(frames "${clips[0]}"); p1=$(frames "${clips[1]}"); p2=$(frames "${clips[2]}")
    p1=$(( (p1 - 1) / 2 + 1 ))
    transition=$(sed -n 's/^transitions \([0-9]*\) frames; holds \(.*\) frames$/\1/p' "$tmp/chain.txt")
    holds=$(sed -n 's/^transitions \([0-9]*\) frames; holds \(.*\) frames$/\2/p' "$tmp/chain.txt")
    hold_sum=0; for h in $holds; do hold_sum=$((hold_sum + h)); done
    want=$((p0 + p1 + p2 + 2 * transition + hold_sum))
    if [ -n "$transition" ] && [ "$total" -eq "$want" ]; then ok; else fail "chain has $total frames, expected $want"; fi
    # Truth: header, three spans with the action labels, in order, inside the take, and the
    # span lengths equal to the parts.
    if node -e '
      const fs = require("fs");
      const rows = fs.readFileSync(process.argv[1], "utf8").trim().split("\n");
      const [want, total] = [process.argv[2].split(",").map(Number), Number(process.argv[3])];
      if (rows[0] !== "start_frame,end_frame,label,arm") process.exit(1);
      const spans = rows.slice(1).map(r => r.split(","));
      const labels = spans.map(s => s[2]).join(" ");
      if (labels !== "Picking Pointing waving") { console.log("labels " + labels); process.exit(1); }
      let prev = 0;
      spans.forEach((s, i) => {
        const [a, b] = [Number(s[0]), Number(s[1])];
        if (b - a + 1 !== want[i] || a <= prev || b > total) { console.log("span " + s); process.exit(1); }
        prev = b;
      });' "$tmp/a.csv" "$p0,$p1,$p2" "$total"; then ok; else fail "truth CSV: $(cat "$tmp/a.csv")"; fi
    # Deterministic per seed.
    "$bin" chain "${clips[@]}" --seed 3 --out "$tmp/b.bvh" --truth "$tmp/b.csv" --quiet > /dev/null 2>&1
    cmp -s "$tmp/a.bvh" "$tmp/b.bvh" && cmp -s "$tmp/a.csv" "$tmp/b.csv" && ok || fail "same seed, different output"
    "$bin" chain "${clips[@]}" --seed 4 --out "$tmp/d.bvh" --truth "$tmp/d.csv" --quiet > /dev/null 2>&1
    cmp -s "$tmp/a.csv" "$tmp/d.csv" && fail "seeds 3 and 4 gave the same truth" || ok
    # The chain is a take `eval` scores: every clip span is counted once.
    if "$bin" eval "$tmp/a.bvh" --truth "$tmp/a.csv" --method grid,velocity --json > "$tmp/eval.json" 2> "$tmp/err"; then
      node -e 'const j=require(process.argv[1]); for (const m of j.methods) if (m.matched + m.unmatched_manual !== 3) process.exit(1);' "$tmp/eval.json" \
        && ok || fail "eval on the chain does not see 3 spans"
    else
      fail "eval on the chain failed: $(cat "$tmp/err")"
    fi
  else
    fail "chain failed: $(cat "$tmp/err")"
  fi
fi

echo "chain_cli: $passes passed, $failures failed"
[ "$failures" -eq 0 ]
