#!/usr/bin/env bash
# Regenerates docs/behaviours.md and its pictures (issue 21): behaviour settings chosen on clip
# chains (Bandai, PERFORM runs, Bandai style runs, Bandai martial) and reported on CMU 86_01 and
# 13_29; motion types on the clip chains.
#
#   bash docs/make_behaviours.sh [LABANSEG_BIN] [DATA_DIR]
#
# LABANSEG_BIN defaults to build/editor/labanseg, DATA_DIR to ../shared/data (the repository's
# sibling). Needs python3. Chains go to a temporary folder (WORK=DIR keeps them there); JOBS=N
# commands run at once (default 2).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BIN="$(realpath "${1:-$ROOT/build/editor/labanseg}")"
# Every path the report prints is repository-relative (../shared/data/...): the commands run
# from the repository root.
DATA="$(realpath --relative-to="$ROOT" "${2:-$ROOT/../shared/data}")"
cd "$ROOT"
exec python3 "$ROOT/docs/behaviours.py" --bin "$BIN" --data "$DATA" --out docs/behaviours.md
