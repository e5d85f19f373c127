#!/usr/bin/env bash
# Regenerates docs/benchmark.md and its pictures (issue 19): every segmentation method on every
# source of real and synthetic takes, each reported on a source it was not tuned on.
#
#   bash docs/make_benchmark.sh [LABANSEG_BIN] [DATA_DIR]
#
# LABANSEG_BIN defaults to build/editor/labanseg, DATA_DIR to ../shared/data (the repository's
# sibling). Needs python3. Work files go to a temporary folder that is removed at the end
# (KEEP_WORK=1 keeps it, WORK=DIR chooses it); JOBS=N commands run at once (default 2, one
# thread each); MAX_EVALUATIONS=N is the tuner's budget per method and fold (default 30).
# The protocol is written into the report (docs/benchmark.py builds the suite, tunes and
# evaluates).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BIN="$(realpath "${1:-$ROOT/build/editor/labanseg}")"
# Every path the report prints is repository-relative (../shared/data/...), never one of the
# machine it was made on: the commands run from the repository root.
DATA="$(realpath --relative-to="$ROOT" "${2:-$ROOT/../shared/data}")"
cd "$ROOT"
exec python3 "$ROOT/docs/benchmark.py" --bin "$BIN" --data "$DATA" --out docs/benchmark.md
