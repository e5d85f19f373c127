#!/usr/bin/env bash
# What parts the stream's decisions from offline `lma`'s on the quality benchmark's Bandai chains
# (docs/runtime.md, "What running causally costs"; issue 20): the stream as shipped against the
# stream given offline's statistics (a training-set-standardised model, so that both standardise
# the nets' inputs alike, then also the take's offline pair-term moments), each at the shipped
# after-window (A = 0) and offline's (A = 20), for commit delays of the shipped 4 frames, 30 and
# 100 (3.3 s, as long as the longest candidate). Markdown table rows. A second table compares the
# stream at its defaults with offline deciding as locally as the stream (`lma`'s
# decoder_commit_frames 4, effort_after_end 0) on every suite source and on CMU 86_01 and 13_29
# with the shipped model.
#
#   bash docs/stream_causality.sh WORK [LABANSEG_BIN] [DATA_DIR]
#
# WORK is a benchmark work folder kept by `WORK=DIR KEEP_WORK=1 bash docs/make_benchmark.sh`
# (suite.json, benchmark.lsm, the training corpus); the training-set-standardised model is
# trained from its corpus into WORK/benchmark_training_stats.lsm (as docs/benchmark.py trains it).
# ~16 minutes here.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
WORK="${1:?usage: stream_causality.sh WORK [LABANSEG_BIN] [DATA_DIR]}"
BIN="${2:-$ROOT/build/editor/labanseg}"
DATA="${3:-$ROOT/../shared/data}"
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

echo
echo "| offline decides | stream statistics | source | offline segments | ended | matched within 0.5 s | latency median / p95 | similarity offline / stream |"
echo "|---|---|---|---|---|---|---|---|"
LOCAL="$WORK/local_decisions.params.json"
echo '{"method": "lma", "params": {"decoder_commit_frames": 4, "effort_after_end": 0}}' >"$LOCAL"
local_row() {  # offline-label statistics-label source-label stream-eval args...
  local offline="$1" statistics="$2" source="$3"
  shift 3
  "$BIN" stream-eval "$@" | tail -1 | python3 "$ROOT/docs/stream_eval_row.py" --similarity "$offline" "$statistics" "$source"
}
for source in bandai perform cmu86; do
  suite=(--suite "$WORK/suite.json" --source "$source")
  local_row "whole take (shipped)" "running (shipped)" "benchmark $source" "${suite[@]}" --model "$WORK/benchmark.lsm"
  local_row "locally" "running (shipped)" "benchmark $source" "${suite[@]}" --model "$WORK/benchmark.lsm" --params "$LOCAL"
  local_row "locally" "training-set inputs, running pair terms" "benchmark $source" "${suite[@]}" --model "$TRAINING" --params "$LOCAL"
  local_row "locally" "training-set inputs, offline pair terms" "benchmark $source" "${suite[@]}" --model "$TRAINING" --params "$LOCAL" --offline-moments
done
for take in cmu86/86_01 cmu13/13_29; do
  truth=()
  [ -f "$DATA/$take.motions.csv" ] && truth=(--truth "$DATA/$take.motions.csv")
  for offline in whole locally; do
    params=()
    label="whole take (shipped)"
    [ "$offline" = locally ] && params=(--params "$LOCAL") && label="locally"
    local_row "$label" "running (shipped)" "CMU $(basename "$take") (shipped model)" "$DATA/$take.amc" "${truth[@]}" \
      --model assets/models/effort.lsm "${params[@]}"
  done
done
