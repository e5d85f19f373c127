#!/usr/bin/env bash
# `labanseg stream-eval` (issue 20): the runtime stream against offline `lma` on a take. On the
# sample take (and CMU 86_01 with its truth when the shared data is there): the total line with
# the offline count, the body stream's ended events, no overlap, the latency; --list prints both
# sets of segments; a budget of 0 gives the same counts; bad input and bad options are one-line
# errors.
# Usage: bash stream_eval_cli.sh LABANSEG_BIN DATA_DIR
set -uo pipefail
source "$(dirname "$0")/lib/cli_test_lib.sh"
sample="$root/assets/takes/sample.bvh"
truth="$root/assets/takes/sample.truth.csv"

# total: offline N, ended M (Rx), matched P %, overlaps 0, latency median A s p95 B s[, similarity ...]
check_total() {  # check_total FILE LABEL
  local line
  line=$(grep '^total:' "$1")
  if [ -z "$line" ]; then fail "$2: no total line"; return; fi
  local offline ended
  offline=$(sed -E 's/.*offline ([0-9]+),.*/\1/' <<< "$line")
  ended=$(sed -E 's/.*ended ([0-9]+) .*/\1/' <<< "$line")
  if [ "$offline" -gt 0 ] && [ "$ended" -gt 0 ]; then ok; else fail "$2: no segments: $line"; fi
  if grep -q 'overlaps 0,' <<< "$line"; then ok; else fail "$2: overlapping events: $line"; fi
  if grep -qE 'latency median [0-9.]+ s p95 [0-9.]+ s' <<< "$line"; then ok; else fail "$2: no latency: $line"; fi
}

"$bin" stream-eval "$sample" --truth "$truth" --list > "$tmp/sample.txt" 2> "$tmp/sample.err" || fail "stream-eval on the sample: $(cat "$tmp/sample.err")"
check_total "$tmp/sample.txt" "sample"
if grep -q 'similarity offline' "$tmp/sample.txt"; then ok; else fail "sample: no similarity with --truth"; fi
if grep -q '^  offline:' "$tmp/sample.txt" && grep -q '^  ended:' "$tmp/sample.txt"; then ok; else fail "sample: --list printed no segments"; fi

# The work budget moves when events come, never what they are: the same counts without one.
"$bin" stream-eval "$sample" --ranges-per-second 0 > "$tmp/at_once.txt" 2>&1 || fail "stream-eval --ranges-per-second 0"
a=$(grep '^total:' "$tmp/sample.txt" | sed -E 's/, latency.*//')
b=$(grep '^total:' "$tmp/at_once.txt" | sed -E 's/, latency.*//')
if [ "$a" = "$b" ]; then ok; else fail "budget changed the decisions: '$a' vs '$b'"; fi

if [ -d "$data/cmu86" ]; then
  "$bin" stream-eval "$data/cmu86/86_01.amc" --truth "$data/cmu86/86_01.motions.csv" > "$tmp/86.txt" 2>&1 || fail "stream-eval on 86_01: $(cat "$tmp/86.txt")"
  check_total "$tmp/86.txt" "86_01"
else
  echo "SKIPPED (no shared data): stream-eval on CMU 86_01"
fi

expect_error "missing.bvh" stream-eval "$tmp/missing.bvh"
expect_error "give TAKE... or --suite FILE" stream-eval
expect_error "--frobnicate" stream-eval "$sample" --frobnicate 1
expect_error "commit_delay_frames must be in" stream-eval "$sample" --commit-delay 400
expect_error "effort_after_frames" stream-eval "$sample" --effort-after 99
finish
