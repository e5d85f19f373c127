#!/usr/bin/env bash
# `labanseg export` end to end on the synthetic sample take: a good export (GLB magic, the
# printed clip table, the sidecar state machine), --accept and --names, and bad input (segments
# outside the take, zero-length and overlapping clips, duplicate and empty names, a segments file
# from another take, a bad state machine, bad options) giving a one-line error, a non-zero exit,
# an existing output left byte for byte unchanged and no new output created.
# Usage: bash export_cli.sh LABANSEG_BIN DATA_DIR
set -uo pipefail
source "$(dirname "$0")/lib/cli_test_lib.sh"
here="$(cd "$(dirname "$0")" && pwd)"
take="$here/../../assets/takes/sample.bvh"

# segments FILE TAKE FRAMES FPS "ID:START:END:LIMB ..." — a segments file (1-based frames).
segments() {
  local file="$1" take_name="$2" frames="$3" fps="$4" list="$5" first=1
  {
    printf '{"format": "labanseg-segments", "version": 1, "take": "%s", "native_fps": %s,' "$take_name" "$fps"
    printf ' "native_frames": %s, "classifier_fps": 30, "method": "truth", "segments": [' "$frames"
    for s in $list; do
      IFS=: read -r id start end limb <<< "$s"
      [ $first -eq 1 ] || printf ', '
      first=0
      printf '{"id": %s, "start_frame": %s, "end_frame": %s, "start_s": 0, "end_s": 0, "confidence": 0.5, "limb": "%s"}' \
        "$id" "$start" "$end" "$limb"
    done
    printf ']}\n'
  } > "$file"
}

# expect_refusal TEXT ARGS...: exit 1 or 2, stderr one line (then the usage for usage errors)
# containing TEXT, $tmp/existing.glb unchanged, $tmp/new.glb absent (ARGS name one of them
# with --out; each case runs twice, once per output).
expect_refusal() {
  local want="$1"; shift
  for out in "$tmp/existing.glb" "$tmp/new.glb"; do
    "$bin" export "$@" --out "$out" > "$tmp/stdout" 2> "$tmp/err"
    local rc=$?
    local lines
    lines=$(wc -l < "$tmp/err")
    if [ "$rc" -eq 0 ]; then fail "exit 0 for: $*"; return; fi
    if ! grep -q -- "$want" "$tmp/err"; then fail "error for '$*' lacks '$want': $(cat "$tmp/err")"; return; fi
    # An input error is one line; a usage error (exit 2) is one line, then the usage text.
    if { [ "$rc" -ne 2 ] && [ "$lines" -ne 1 ]; } || { [ "$rc" -eq 2 ] && ! sed -n 2p "$tmp/err" | grep -q '^usage:'; }; then
      fail "error for '$*' is not one line: $(cat "$tmp/err")"; return
    fi
    if ! cmp -s "$tmp/existing.glb" "$tmp/existing.before"; then fail "existing output changed by: $*"; return; fi
    if [ -e "$tmp/new.glb" ]; then fail "new output written by: $*"; return; fi
    if [ "$(ls -A "$tmp" | grep -c '\.tmp')" -ne 0 ]; then fail "temporary file left by: $*"; return; fi
  done
  ok
}

printf 'previous export\n' > "$tmp/existing.glb"
cp "$tmp/existing.glb" "$tmp/existing.before"
good="1:31:73:left_arm 2:94:161:right_arm 3:190:224:right_leg"
segments "$tmp/good.json" "assets/takes/sample.bvh" 1549 30 "$good"

# --- bad input ----------------------------------------------------------------------------
segments "$tmp/outside.json" sample.bvh 1549 30 "1:31:73:left_arm 2:1500:1550:right_arm"
expect_refusal "clip 'right_arm_02' (segment 2, frames 1500-1550) ends after the take's last frame 1549" \
  "$take" --segments "$tmp/outside.json"
segments "$tmp/zero.json" sample.bvh 1549 30 "1:31:73:left_arm 2:94:94:right_arm"
expect_refusal "has zero length" "$take" --segments "$tmp/zero.json"
segments "$tmp/overlap.json" sample.bvh 1549 30 "1:31:73:left_arm 2:60:161:right_arm"
expect_refusal "overlap" "$take" --segments "$tmp/overlap.json"
segments "$tmp/other_name.json" 86_01.amc 1549 30 "$good"
expect_refusal "was made for take '86_01.amc', not 'sample.bvh'" "$take" --segments "$tmp/other_name.json"
segments "$tmp/other_frames.json" sample.bvh 4579 30 "$good"
expect_refusal "was made for a take of 4579 native frames; sample.bvh has 1549" "$take" --segments "$tmp/other_frames.json"
segments "$tmp/other_fps.json" sample.bvh 1549 120 "$good"
expect_refusal "was made for a take at 120 fps; sample.bvh is at 30 fps" "$take" --segments "$tmp/other_fps.json"
printf '1 wave\n3 wave\n' > "$tmp/dup.txt"
expect_refusal "have the same name" "$take" --segments "$tmp/good.json" --names "$tmp/dup.txt"
printf '1 point\n2\n' > "$tmp/empty.txt"
expect_refusal "empty.txt:2: segment 2 has no name" "$take" --segments "$tmp/good.json" --names "$tmp/empty.txt"
printf '{"2": ""}' > "$tmp/empty.json"
expect_refusal "the name of segment 2 is empty" "$take" --segments "$tmp/good.json" --names "$tmp/empty.json"
expect_refusal "has no segment 9 (asked for by --accept)" "$take" --segments "$tmp/good.json" --accept 1,9
expect_refusal "'x' is not a segment id" "$take" --segments "$tmp/good.json" --accept 1,x
printf '{"format": "labanseg-state-machine", "version": 1, "initial": "a", "states": [{"name": "a", "clip": 5}], "transitions": []}' > "$tmp/sm.json"
expect_refusal "sm.json: state 1 'a' plays clip 5, expected 0..2" "$take" --segments "$tmp/good.json" --state-machine "$tmp/sm.json"
expect_refusal "--states is clips or types" "$take" --segments "$tmp/good.json" --states kinds
expect_refusal "--order is sequence or random" "$take" --segments "$tmp/good.json" --states types --order shuffled
expect_refusal "--states and --order do not apply" "$take" --segments "$tmp/good.json" --state-machine "$tmp/sm.json" --states types
expect_refusal "missing.json" "$take" --segments "$tmp/missing.json"
expect_refusal "--segments FILE.json is required" "$take"
"$bin" export "$take" --segments "$tmp/good.json" --out "$tmp/x.gltf" 2> "$tmp/err"
[ $? -eq 2 ] && grep -q -- "--out must name a .glb file" "$tmp/err" && ok || fail "--out x.gltf: $(cat "$tmp/err")"
"$bin" export "$take" --segments "$tmp/good.json" --out "$tmp/none/x.glb" 2> "$tmp/err"
[ $? -eq 1 ] && grep -q "does not exist" "$tmp/err" && [ "$(wc -l < "$tmp/err")" -eq 1 ] && ok || fail "missing folder: $(cat "$tmp/err")"

# --- a good export replaces the existing file whole ------------------------------------------
printf '{"3": "kick", "1": "point"}' > "$tmp/names.json"
if "$bin" export "$take" --segments "$tmp/good.json" --accept 3,1 --names "$tmp/names.json" \
     --sidecar "$tmp/machine.json" --out "$tmp/existing.glb" > "$tmp/stdout" 2> "$tmp/err"; then
  if [ "$(head -c 4 "$tmp/existing.glb")" = "glTF" ]; then ok; else fail "no GLB magic"; fi
  grep -q "wrote $tmp/existing.glb: 2 clips, 27 joints" "$tmp/stdout" && ok || fail "summary: $(cat "$tmp/stdout")"
  grep -Eq '^0 +point +1 +31 +73 +1\.400' "$tmp/stdout" && grep -Eq '^1 +kick +3 +190 +224 +1\.133' "$tmp/stdout" \
    && ok || fail "clip table: $(cat "$tmp/stdout")"
  grep -q '"initial": "point"' "$tmp/machine.json" && grep -q '"to": "kick"' "$tmp/machine.json" \
    && ok || fail "sidecar: $(cat "$tmp/machine.json")"
  grep -q '"state_machine"' "$tmp/existing.glb" && ok || fail "no state machine in the GLB's JSON"
else
  fail "good export failed: $(cat "$tmp/err")"
fi

# --- --accept non-overlapping on overlapping per-limb segments ------------------------------
segments "$tmp/limbs.json" sample.bvh 1549 30 "1:31:73:left_arm 2:40:80:right_arm 3:94:161:right_arm"
"$bin" export "$take" --segments "$tmp/limbs.json" --out "$tmp/limbs.glb" > /dev/null 2> "$tmp/err"
[ $? -eq 1 ] && grep -q "overlap" "$tmp/err" && ok || fail "overlapping --accept all: $(cat "$tmp/err")"
if "$bin" export "$take" --segments "$tmp/limbs.json" --accept non-overlapping --out "$tmp/limbs.glb" > "$tmp/stdout" 2> "$tmp/err"; then
  grep -q ": 2 clips," "$tmp/stdout" && grep -Eq '^0 +left_arm_01 ' "$tmp/stdout" && grep -Eq '^1 +right_arm_03 ' "$tmp/stdout" \
    && ok || fail "non-overlapping: $(cat "$tmp/stdout")"
else
  fail "--accept non-overlapping failed: $(cat "$tmp/err")"
fi

echo "$passes passed, $failures failed"
[ "$failures" -eq 0 ]
