#!/usr/bin/env bash
# labanseg-editor from the command line, headless under Xvfb: a screenshot of a real take, and
# one-line errors with a non-zero exit for bad input. Usage: editor_cli.sh EDITOR DATA_DIR SCRATCH
set -euo pipefail
editor="$1"; data="$2"; scratch="$3"
rm -rf "$scratch"; mkdir -p "$scratch"
export LABANSEG_AUTOSAVE_DIR="$scratch/autosave" LABANSEG_CONFIG_DIR="$scratch/config"
# LABANSEG_GL_PRELOAD: what a sanitizer build preloads into GL programs (cmake/labanseg_gl_tests.cmake).
xvfb() { xvfb-run -a -s "-screen 0 1600x900x24" env ${LABANSEG_GL_PRELOAD:+LD_PRELOAD="$LABANSEG_GL_PRELOAD"} "$@"; }
fail() { echo "FAIL: $*"; exit 1; }

xvfb "$editor" "$data/cmu86/86_01.amc" --screenshot "$scratch/shot.png" --frames 3 \
  --panel-screenshots "$scratch/panel" > "$scratch/out.txt" 2>&1 || { cat "$scratch/out.txt"; fail "screenshot run"; }
python3 - "$scratch" <<'PY'
import struct, sys
d = sys.argv[1]
def size(p):
    with open(p, 'rb') as f:
        h = f.read(24)
    assert h[:8] == b'\x89PNG\r\n\x1a\n', p
    return struct.unpack('>II', h[16:24])
assert size(d + '/shot.png') == (1600, 900), size(d + '/shot.png')
for p in ['viewport', 'timeline', 'heatmap', 'effort', 'parameters', 'state-machine']:
    w, h = size(d + '/panel-' + p + '.png')
    assert w > 200 and h > 100, (p, w, h)
PY

# Bad input: a missing take, a file that is not a take, a bad option. One line, non-zero.
check_error() {
  local expect="$1"; shift
  if xvfb "$editor" "$@" > "$scratch/err.txt" 2>&1; then fail "expected failure: $*"; fi
  grep -q -- "$expect" "$scratch/err.txt" || { cat "$scratch/err.txt"; fail "message lacks '$expect'"; }
}
check_error "nope.bvh" "$scratch/nope.bvh" --screenshot "$scratch/x.png"
printf 'HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0\n' > "$scratch/bad.bvh"
check_error "bad.bvh:" "$scratch/bad.bvh" --screenshot "$scratch/x.png"
check_error "unknown option --frobnicate" --frobnicate
check_error "--frames expects a number" --frames lots
# --roles: a take whose joint names no detector knows opens with a role file and fails without.
root="$(cd "$(dirname "$0")/../.." && pwd)"
python3 - "$root/assets/takes/sample.bvh" "$scratch/renamed.bvh" "$scratch/roles.json" <<'PY'
import json, re, sys
text = open(sys.argv[1]).read()
names = re.findall(r"(?:ROOT|JOINT)\s+(\S+)", text)
new = {n: "J%02d" % i for i, n in enumerate(names)}
open(sys.argv[2], "w").write(re.sub(r"((?:ROOT|JOINT)\s+)(\S+)", lambda m: m.group(1) + new[m.group(2)], text))
roles = {"sternum": "Spine2", "head": "Head", "pelvis": "Hips", "left_shoulder": "LeftArm",
         "left_elbow": "LeftForeArm", "left_wrist": "LeftHand", "right_shoulder": "RightArm",
         "right_elbow": "RightForeArm", "right_wrist": "RightHand"}
json.dump({k: new[v] for k, v in roles.items()}, open(sys.argv[3], "w"))
PY
xvfb "$editor" "$scratch/renamed.bvh" --roles "$scratch/roles.json" --screenshot "$scratch/roles.png" --frames 2 \
  > "$scratch/out.txt" 2>&1 || { cat "$scratch/out.txt"; fail "--roles screenshot run"; }
check_error "no joint found for role(s) sternum" "$scratch/renamed.bvh" --screenshot "$scratch/x.png"
echo "editor_cli: 2 passed, 0 failed"
