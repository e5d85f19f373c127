#!/usr/bin/env bash
# Throughput of `labanseg batch` on this machine, for docs/batch.md: each shared corpus with
# --jobs 1 and --jobs 2, the median wall time of RUNS fresh runs (no output reused), as a
# markdown table, with the CPU seconds (user + system) of the median run: wall time moves with
# whatever else the machine runs, CPU time much less.
# Usage: bash docs/batch_throughput.sh [BUILD_DIR] [DATA_DIR] [RUNS]
set -euo pipefail
build="${1:-build}"
data="${2:-../shared/data}"
runs="${3:-3}"
bin="$build/editor/labanseg"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

echo "| takes | count | media s | --jobs | wall s (median of $runs) | CPU s | takes/min | media s per wall s | failed |"
echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|"
for corpus in "cmu86 cmu13 hdm05" bandai1 perform-effort; do
  inputs=()
  for c in $corpus; do inputs+=("$data/$c"); done
  for jobs in 1 2; do
    : > "$work/times"
    for r in $(seq 1 "$runs"); do
      rm -rf "$work/out"
      # "wall user system"; exit 2 (the too-short PERFORM clips) is expected
      /usr/bin/time -f "%e %U %S" -a -o "$work/times" "$bin" batch "${inputs[@]}" --out "$work/out" --jobs "$jobs" \
        > /dev/null 2>&1 || true
    done
    python3 - "$work/out/summary.json" "$work/times" "$jobs" "$corpus" <<'PY'
import json, sys
doc = json.load(open(sys.argv[1]))
# /usr/bin/time adds "Command exited with non-zero status 2" before the figures of such a run.
figures = [l.split() for l in open(sys.argv[2]) if not l.startswith("Command")]
runs = sorted((float(w), float(u) + float(s)) for w, u, s in figures)
wall, cpu = runs[(len(runs) - 1) // 2]
rows = doc["takes"]; media = sum(r["duration_s"] for r in rows)
print("| %s | %d | %.0f | %s | %.2f | %.2f | %.0f | %.0f | %d |" % (sys.argv[4], len(rows), media, sys.argv[3], wall, cpu,
      60 * len(rows) / wall, media / wall, doc["totals"]["failed"]))
PY
  done
done
