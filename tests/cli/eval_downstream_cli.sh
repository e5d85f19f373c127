#!/usr/bin/env bash
# `labanseg eval --downstream` (paper Table 4): on CMU 86_01 against its labelled motion spans
# the JSON has a manual column and one per method with consistent counts (correct <= scored <=
# segments; the manual column scores its 13 spans), the text shows the Table 4 rows; a truth
# file without labels skips the check with a note and still exits 0; `eval --list-features`
# prints the 33 relational features.
# Usage: bash eval_downstream_cli.sh LABANSEG_BIN DATA_DIR
set -uo pipefail
source "$(dirname "$0")/lib/cli_test_lib.sh"

rows=$("$bin" eval --list-features | grep -c '^| [0-9]')
[ "$rows" -eq 33 ] && ok || fail "--list-features printed $rows features, expected 33"

sample="$(dirname "$0")/../../assets/takes/sample.bvh"
printf 'start_frame,end_frame\n31,73\n94,161\n' > "$tmp/unlabelled.csv"
if "$bin" eval "$sample" --truth "$tmp/unlabelled.csv" --method grid --downstream > "$tmp/out.txt" 2> "$tmp/err"; then
  grep -q "skipped: no manual span has a label" "$tmp/out.txt" && ok || fail "no skip note: $(cat "$tmp/out.txt")"
else
  fail "eval --downstream without labels failed: $(cat "$tmp/err")"
fi

take="$data/cmu86/86_01.amc"
if [ ! -f "$take" ]; then
  if [ "${LABANSEG_REQUIRE_DATA:-0}" = "1" ]; then
    fail "shared data required (LABANSEG_REQUIRE_DATA=1) but $take is missing"
  else
    echo "SKIPPED (no shared data at $data): eval --downstream on 86_01"
  fi
else
  motions="$data/cmu86/86_01.motions.csv"
  if "$bin" eval "$take" --truth "$motions" --method grid,velocity --downstream > "$tmp/table.txt" 2> "$tmp/err"; then
    cat "$tmp/table.txt" | sed -n '/Downstream/,$p'
    for row in "Downstream classification" "86_01.amc" "All (this take)" "Segments scored" "Spans recognised"; do
      grep -q "^$row" "$tmp/table.txt" && ok || fail "table lacks the row '$row'"
    done
  else
    fail "eval --downstream on 86_01 failed: $(cat "$tmp/err")"
  fi
  if "$bin" eval "$take" --truth "$motions" --method grid,velocity --downstream --json > "$tmp/eval.json" 2> "$tmp/err"; then
    if node -e '
      const d = require(process.argv[1]).downstream, bad = [];
      if (!d || !d.trained) bad.push("not trained");
      else {
        if (d.training_spans !== 13) bad.push("training spans " + d.training_spans);
        if (d.classes.join(",") !== "jump,kick,move,punch,turn") bad.push("classes " + d.classes);
        if (d.columns.map(c => c.method).join(",") !== "manual,grid,velocity") bad.push("columns");
        for (const c of d.columns) {
          if (!(c.correct <= c.scored && c.scored <= c.segments)) bad.push(c.method + ": counts");
          if (c.spans !== 13 || c.spans_recognised > 13) bad.push(c.method + ": spans");
        }
        const m = d.columns[0];
        if (m.scored !== 13 || m.correct < 10) bad.push("manual column " + m.correct + "/" + m.scored);
      }
      if (bad.length) { console.log(bad.join("; ")); process.exit(1); }' "$tmp/eval.json"; then ok; else fail "downstream JSON invariants"; fi
  else
    fail "eval --downstream --json on 86_01 failed: $(cat "$tmp/err")"
  fi
fi

echo "eval_downstream_cli: $passes passed, $failures failed"
[ "$failures" -eq 0 ]
