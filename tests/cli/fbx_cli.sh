#!/usr/bin/env bash
# FBX on the command line: `info` lists every animation stack with its length, `--take NAME`
# chooses one (info, segment), an unknown name and every malformed fixture give a one-line error
# naming the file and exit 1, never a crash.
# Usage: bash fbx_cli.sh LABANSEG_BIN DATA_DIR
set -uo pipefail
source "$(dirname "$0")/lib/cli_test_lib.sh"
fbx="$root/tests/fixtures/fbx"
rig="$fbx/rig_two_stacks_yup_cm.fbx"

if "$bin" info "$rig" > "$tmp/out" 2> "$tmp/err" && grep -q "^format    FBX" "$tmp/out" &&
   grep -q "^takes     'Wave' 0.333 s (read; --take NAME chooses)" "$tmp/out" &&
   grep -q "^          'Idle' 0.667 s$" "$tmp/out" && grep -q "^frames    11 at 30.000 fps" "$tmp/out"; then
  ok
else
  fail "info on the two-stack rig: $(cat "$tmp/out" "$tmp/err")"
fi
if "$bin" info "$rig" --take Idle > "$tmp/out" 2> "$tmp/err" && grep -q "^frames    21 at 30.000 fps" "$tmp/out" &&
   grep -q "'Idle' 0.667 s (read" "$tmp/out"; then
  ok
else
  fail "info --take Idle: $(cat "$tmp/out" "$tmp/err")"
fi
if "$bin" info "$rig" --json > "$tmp/out" 2> "$tmp/err" &&
   python3 -c "import json,sys; a=json.load(open(sys.argv[1]))['animations']; sys.exit(not ([x['name'] for x in a]==['Wave','Idle'] and a[0]['selected']))" "$tmp/out"; then
  ok
else
  fail "info --json animations: $(cat "$tmp/out" "$tmp/err")"
fi
expect_error "no animation stack named 'Run'; the file has: 'Wave' (0.33 s), 'Idle' (0.67 s)" info "$rig" --take Run
expect_error "no animation stack named 'Run'" segment "$rig" --take Run --method velocity

for f in "$fbx"/bad_*.fbx; do expect_error "$(basename "$f"): " info "$f"; done
head -c 3000 /dev/urandom > "$tmp/random.fbx"; expect_error "random.fbx: not an FBX file" info "$tmp/random.fbx"
{ printf 'Kaydara FBX Binary  \0\x1a\0\xe8\x1c\0\0'; head -c 3000 /dev/urandom; } > "$tmp/noise.fbx"
expect_error "noise.fbx: FBX binary: " info "$tmp/noise.fbx"
head -c 9000 "$fbx/blender_arm_binary.fbx" > "$tmp/cut.fbx"; expect_error "cut.fbx: FBX binary: " info "$tmp/cut.fbx"

finish
