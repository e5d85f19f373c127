#!/usr/bin/env bash
# The stream segmenter's latency / fidelity trade-off (docs/runtime.md, issue 20): for each
# Effort after-window and commit delay, `labanseg stream-eval` against offline `lma` on CMU
# 86_01 and 13_29 (the shipped model) and on the quality benchmark's Bandai, PERFORM and cmu86
# sources (its held-out-trained model), as markdown table rows.
#
#   bash docs/stream_tradeoff.sh WORK [LABANSEG_BIN] [DATA_DIR]
#
# WORK is a benchmark work folder kept by `WORK=DIR KEEP_WORK=1 bash docs/make_benchmark.sh`
# (it holds suite.json, benchmark.lsm and the chains). Takes ~6 minutes here.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
WORK="${1:?usage: stream_tradeoff.sh WORK [LABANSEG_BIN] [DATA_DIR]}"
BIN="${2:-$ROOT/build/editor/labanseg}"
DATA="${3:-$ROOT/../shared/data}"
cd "$ROOT"
echo "| after-window A (frames) | commit delay D (frames) | source | offline segments | ended (ratio) | matched within 0.5 s | latency median / p95 | similarity offline / stream |"
echo "|---|---|---|---|---|---|---|---|"
row() {  # A D label args...
  local a="$1" d="$2" label="$3"
  shift 3
  "$BIN" stream-eval "$@" --effort-after "$a" --commit-delay "$d" | tail -1 |
    python3 "$ROOT/docs/stream_eval_row.py" --similarity "$a" "$d" "$label"
}
for a in 0 12 20; do
  for d in 3 4 6 10; do
    row "$a" "$d" "CMU 86_01 (shipped model)" "$DATA/cmu86/86_01.amc" --truth "$DATA/cmu86/86_01.motions.csv" --model assets/models/effort.lsm
    row "$a" "$d" "CMU 13_29 (shipped model)" "$DATA/cmu13/13_29.amc" --model assets/models/effort.lsm
    for source in bandai perform cmu86; do
      row "$a" "$d" "benchmark $source" --suite "$WORK/suite.json" --source "$source" --model "$WORK/benchmark.lsm"
    done
  done
done
