#!/usr/bin/env bash
# Regenerates docs/quality.md (issue 6: does `lma` find the boundaries an animator would cut?)
# and its heatmap PNGs, in one command:
#
#   bash docs/make_quality_report.sh [LABANSEG_BIN] [DATA_DIR]
#
# LABANSEG_BIN defaults to build/editor/labanseg, DATA_DIR to ../shared/data (the repository's
# sibling). Needs python3 (formatting only). About 10 minutes on 2 cores; work files go to a
# temporary folder that is removed at the end (KEEP_WORK=1 keeps it). HELDOUT_MODEL=FILE reuses a
# held-out model trained earlier by the command of step 1 instead of training it again.
#
# Protocol (written into the report): an Effort model is trained without the actions the chains
# are made of (Picking, Pointing, walking only: throwing and waving are held out); chains of the
# held-out throwing and waving clips give exact motion-level truth. Every method and every
# ablation variant is tuned (grid descent and line sweeps, the same budget for all) on the throwing chain and
# reported on the waving chain and on CMU 86_01 against 86_01.motions.csv.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BIN="$(realpath "${1:-$ROOT/build/editor/labanseg}")"
# Every command runs from the repository root with the data folder relative to it, so what the
# report and its pictures print is a repository-relative path (../shared/data/...), never one of
# the machine it was made on; the chains are segmented from inside the work folder for the same
# reason.
DATA="$(realpath --relative-to="$ROOT" "${2:-$ROOT/../shared/data}")"
cd "$ROOT"
WORK="$(mktemp -d)"
[ "${KEEP_WORK:-0}" = 1 ] || trap 'rm -rf "$WORK"' EXIT
THREADS="${THREADS:-2}"
EVALS="${MAX_EVALUATIONS:-120}"  # descent + line sweeps (param_tuner.h), the same for every method
START=$(date +%s)
log() { echo "[$(($(date +%s) - START)) s] $*" >&2; }

# 1. Held-out Effort model (3 of the 5 actions; fewer restarts than the default model).
mkdir -p "$WORK/corpus"
for f in "$DATA"/perform-effort/{Picking,Pointing,walking}_*.bvh; do ln -s "$(realpath "$f")" "$WORK/corpus/"; done
log "training the held-out model"
T0=$(date +%s)
if [ -n "${HELDOUT_MODEL:-}" ]; then  # a model trained by the same command earlier
  cp "$HELDOUT_MODEL" "$WORK/heldout.lsm"
else
  "$BIN" train --corpus "$WORK/corpus" --out "$WORK/heldout.lsm" --restarts 2 --threads "$THREADS" --quiet >/dev/null
fi
TRAIN_S=$(($(date +%s) - T0))
MODEL="$WORK/heldout.lsm"

# 2. Chains of the held-out actions (16 clips each, seeded).
chain() {  # ACTION SEED
  local clips
  clips=$(ls "$DATA"/perform-effort/"$1"_*.bvh | head -n 16)
  # shellcheck disable=SC2086
  "$BIN" chain $clips --out "$WORK/$1.bvh" --truth "$WORK/$1.csv" --seed "$2" >/dev/null
}
log "chains"
chain throwing 1
chain waving 2
TUNE=("$WORK/throwing.bvh" --truth "$WORK/throwing.csv")
take_args() {  # throwing|waving|86_01 -> TAKE --truth CSV
  if [ "$1" = 86_01 ]; then echo "$DATA/cmu86/86_01.amc --truth $DATA/cmu86/86_01.motions.csv";
  else echo "$WORK/$1.bvh --truth $WORK/$1.csv"; fi
}
TAKES=(throwing waving 86_01)

# 3. Variants: NAME METHOD key=value... (start points of the descent; untuned keys stay).
VARIANTS=(
  "lma|lma|"
  "lma_arms_only|lma|limbs=2"
  "lma_deviation_score|lma|w_depth=0 w_body_depth=0 w_effort_contrast=0 w_posture=0 w_deviation=1"
  "lma_rowcol_decoder|lma|decoder=0"
  "lma_no_activity_gate|lma|min_peak_speed=0"
  "lma_limb_depth_only|lma|w_body_depth=0 w_depth=1"
  "lma_long_segments|lma|max_length_s=6"
  "lma-paper|lma-paper|"
  "lma-paper_whole_body|lma-paper|limbs=4"
  "velocity|velocity|"
  "kcs|kcs|"
  "pca|pca|"
  "grid|grid|"
  "random|random|"
)
params_json() {  # METHOD "k=v ..." -> JSON on stdout
  python3 - "$1" "$2" <<'PY'
import json, sys
method, kv = sys.argv[1], sys.argv[2]
params = {k: float(v) for k, v in (p.split("=") for p in kv.split())}
print(json.dumps({"method": method, "params": params}))
PY
}
for v in "${VARIANTS[@]}"; do
  IFS='|' read -r name method kv <<<"$v"
  params_json "$method" "$kv" >"$WORK/$name.start.json"
  log "tune $name"
  T0=$(date +%s%N)
  "$BIN" tune "${TUNE[@]}" --method "$method" --params "$WORK/$name.start.json" --out "$WORK/$name.json" \
    --max-evaluations "$EVALS" --model "$MODEL" --threads "$THREADS" >/dev/null
  T1=$(date +%s%N)
  for take in "${TAKES[@]}"; do
    # shellcheck disable=SC2046
    "$BIN" eval $(take_args "$take") --method "$method" --params "$WORK/$name.json" --model "$MODEL" \
      --threads "$THREADS" --json >"$WORK/$name.$take.eval.json"
  done
  T2=$(date +%s%N)
  echo "$(( (T1 - T0) / 1000000 )) $(( (T2 - T1) / 1000000 ))" >"$WORK/$name.time"
done

# 4. Pair AUC of each pair-score term alone (no tuning involved: the AUC reads no decoder).
TERMS=(depth single posture effort_change effort_contrast label_agreement deviation body_depth)
for t in "${TERMS[@]}"; do
  kv=""
  for u in "${TERMS[@]}"; do kv="$kv w_$u=$([ "$u" = "$t" ] && echo 1 || echo 0)"; done
  params_json lma "$kv" >"$WORK/term_$t.json"
  log "term $t"
  for take in "${TAKES[@]}"; do
    # shellcheck disable=SC2046
    "$BIN" eval $(take_args "$take") --method lma --params "$WORK/term_$t.json" --model "$MODEL" \
      --threads "$THREADS" --json >"$WORK/term_$t.$take.eval.json"
  done
done
# Every method at its defaults, per take (pair AUC needs no tuning).
for take in "${TAKES[@]}"; do
  # shellcheck disable=SC2046
  "$BIN" eval $(take_args "$take") --method lma,lma-paper,velocity,kcs,pca,grid,random --model "$MODEL" \
    --threads "$THREADS" --json >"$WORK/defaults.$take.eval.json"
done

# 5. Cost of the pair score: lma-paper vs lma on 86_01 (defaults), median of 3 runs.
cost() {  # NAME METHOD KV
  params_json "$2" "$3" >"$WORK/cost_$1.json"
  for _ in 1 2 3; do
    T0=$(date +%s%N)
    "$BIN" segment "$DATA/cmu86/86_01.amc" --method "$2" --params "$WORK/cost_$1.json" --model "$MODEL" \
      --threads 1 >/dev/null
    echo $(( ($(date +%s%N) - T0) / 1000000 ))
  done | sort -n | sed -n 2p >"$WORK/cost_$1.ms"
}
log "cost"
cost paper lma-paper ""
cost paper4 lma-paper "limbs=4"
cost lma_depth lma "w_effort_contrast=0"
cost lma lma ""

# 6. Heatmaps (the tuned parameters of lma and lma-paper).
log "heatmaps"
for m in lma lma-paper; do
  "$BIN" segment "$DATA/cmu86/86_01.amc" --method "$m" --params "$WORK/$m.json" --model "$MODEL" \
    --truth "$DATA/cmu86/86_01.motions.csv" --heatmap "$ROOT/docs/quality_86_01_$m.png" --threads "$THREADS" >/dev/null
  (cd "$WORK" && "$BIN" segment waving.bvh --method "$m" --params "$m.json" --model "$MODEL" \
    --truth waving.csv --heatmap "$ROOT/docs/quality_waving_chain_$m.png" --threads "$THREADS" >/dev/null)
done

# 7. The report.
log "report"
python3 "$ROOT/docs/quality_report.py" "$WORK" "$TRAIN_S" "$(($(date +%s) - START))" "$EVALS" "${VARIANTS[@]}" \
  >"$ROOT/docs/quality.md"
log "wrote docs/quality.md"
