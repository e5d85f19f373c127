#!/usr/bin/env bash
# What parts the stream's decisions from offline `lma`'s on the quality benchmark's Bandai chains
# (docs/runtime.md, "What running causally costs"; issue 20): the stream as shipped against the
# stream given offline's statistics (a training-set-standardised model, so that both standardise
# the nets' inputs alike, then also the take's offline pair-term moments), each at the shipped
# after-window (A = 0) and offline's (A = 20), for commit delays of the shipped 4 frames, 30 and
# 100 (3.3 s, as long as the longest candidate). Markdown table rows.
#
#   bash docs/stream_causality.sh WORK [LABANSEG_BIN]
#
# WORK is a benchmark work folder kept by `WORK=DIR KEEP_WORK=1 bash docs/make_benchmark.sh`
# (suite.json, benchmark.lsm, the training corpus); the training-set-standardised model is
# trained from its corpus into WORK/benchmark_training_stats.lsm. ~10 minutes here.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
WORK="${1:?usage: stream_causality.sh WORK [LABANSEG_BIN]}"
BIN="${2:-$ROOT/build/editor/labanseg}"
cd "$ROOT"
TRAINING="$WORK/benchmark_training_stats.lsm"
[ -f "$TRAINING" ] || "$BIN" train --corpus "$WORK/corpus" --out "$TRAINING" --restarts 2 --threads 2 --quiet --no-standardize
echo "| statistics | after-window A | commit delay D | offline segments | ended | matched within 0.5 s | latency median / p95 |"
echo "|---|---|---|---|---|---|---|"
row() {  # label A D args...
  local label="$1" a="$2" d="$3"
  shift 3
  "$BIN" stream-eval --suite "$WORK/suite.json" --source bandai --effort-after "$a" --commit-delay "$d" "$@" | tail -1 |
    python3 "$ROOT/docs/stream_eval_row.py" "$label" "$a" "$d"
}
for a in 0 20; do
  for d in 4 30 100; do
    row "running inputs and pair terms (shipped)" "$a" "$d" --model "$WORK/benchmark.lsm"
    row "training-set inputs, running pair terms" "$a" "$d" --model "$TRAINING"
    row "training-set inputs, offline pair terms" "$a" "$d" --model "$TRAINING" --offline-moments
  done
done
