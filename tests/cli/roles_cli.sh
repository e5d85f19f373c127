#!/usr/bin/env bash
# `--roles FILE.json` on every command that opens a take (info, segment, effort, eval, tune):
# a take whose joint names no detector knows (the sample take with every joint renamed J00,
# J01, ...) runs with a role file and fails without it, with a one-line error naming the
# missing roles (and, when a role file was given but lacks them, that file). `info` says which
# roles came from the file. One role file applies to every take of eval and tune.
# Usage: bash roles_cli.sh LABANSEG_BIN DATA_DIR
set -uo pipefail
source "$(dirname "$0")/lib/cli_test_lib.sh"
sample="$root/assets/takes/sample.bvh"
truth="$root/assets/takes/sample.truth.csv"
model="$root/assets/models/effort.lsm"

# The sample take with joints renamed J00.. in file order; roles.json maps them back.
python3 - "$sample" "$tmp/renamed.bvh" "$tmp/roles.json" "$tmp/partial.json" <<'PY'
import json, re, sys
text = open(sys.argv[1]).read()
names = re.findall(r"(?:ROOT|JOINT)\s+(\S+)", text)
new = {n: "J%02d" % i for i, n in enumerate(names)}
text = re.sub(r"((?:ROOT|JOINT)\s+)(\S+)", lambda m: m.group(1) + new[m.group(2)], text)
open(sys.argv[2], "w").write(text)
roles = {"sternum": "Spine2", "head": "Head", "pelvis": "Hips", "left_shoulder": "LeftArm",
         "left_elbow": "LeftForeArm", "left_wrist": "LeftHand", "right_shoulder": "RightArm",
         "right_elbow": "RightForeArm", "right_wrist": "RightHand", "left_hip": "LeftUpLeg",
         "left_knee": "LeftLeg", "left_ankle": "LeftFoot", "right_hip": "RightUpLeg",
         "right_knee": "RightLeg", "right_ankle": "RightFoot"}
json.dump({k: new[v] for k, v in roles.items()}, open(sys.argv[3], "w"))
partial = {k: new[v] for k, v in roles.items() if k not in ("head", "right_wrist")}
json.dump(partial, open(sys.argv[4], "w"))
PY
take="$tmp/renamed.bvh"
missing="no joint found for role(s) sternum, head, pelvis"

# info: with the file every role is found and marked; without, roles are MISSING (exit 0).
if "$bin" info "$take" --roles "$tmp/roles.json" > "$tmp/out" 2> "$tmp/err" &&
   grep -q "required roles found, legs found" "$tmp/out" &&
   grep -q "left_wrist=J09 (from roles file)" "$tmp/out" &&
   grep -q "roles file $tmp/roles.json" "$tmp/out"; then ok; else fail "info --roles: $(cat "$tmp/out" "$tmp/err")"; fi
if "$bin" info "$take" > "$tmp/out" 2>&1 && grep -q "required roles MISSING" "$tmp/out" &&
   ! grep -q "from roles file" "$tmp/out"; then ok; else fail "info without --roles: $(cat "$tmp/out")"; fi
if "$bin" info "$take" --roles "$tmp/partial.json" --json > "$tmp/info.json" 2> "$tmp/err" &&
   python3 - "$tmp/info.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
assert j["role_sources"]["left_wrist"] == "roles file", j["role_sources"]
assert j["role_sources"]["head"] == "missing", j["role_sources"]
assert j["roles"]["left_wrist"] == ["J09"] and j["roles"]["head"] == []
assert j["roles_file"].endswith("partial.json") and not j["required_roles_found"]
PY
then ok; else fail "info --json --roles: $(cat "$tmp/err")"; fi
# Detected roles are marked detected.
if "$bin" info "$sample" --json > "$tmp/s.json" && python3 -c "
import json,sys; j=json.load(open('$tmp/s.json')); assert set(j['role_sources'].values()) == {'detected'}, j['role_sources']"
then ok; else fail "info --json on the sample: roles not all detected"; fi

# segment
if "$bin" segment "$take" --method velocity --roles "$tmp/roles.json" --out "$tmp/seg.json" > "$tmp/out" 2> "$tmp/err" &&
   [ -s "$tmp/seg.json" ]; then ok; else fail "segment --roles: $(cat "$tmp/err")"; fi
expect_error "$missing" segment "$take" --method velocity --out "$tmp/seg2.json"
expect_error "renamed.bvh: no joint found for role(s) head, right_wrist (neither detected nor in the roles file $tmp/partial.json)" \
  segment "$take" --method velocity --roles "$tmp/partial.json" --out "$tmp/seg3.json"
expect_error "nope.json" segment "$take" --method velocity --roles "$tmp/nope.json"

# effort
if [ -f "$model" ]; then
  if "$bin" effort "$take" "$take" --model "$model" --roles "$tmp/roles.json" --json > "$tmp/out" 2> "$tmp/err"; then
    ok; else fail "effort --roles: $(cat "$tmp/err")"; fi
  expect_error "$missing" effort "$take" --model "$model"
  expect_error "partial.json" effort "$take" --model "$model" --roles "$tmp/partial.json"
else
  echo "SKIPPED (no $model): effort --roles"
fi

# eval and tune: one role file for every take.
if "$bin" eval "$take" "$take" --truth "$truth" "$truth" --method velocity --roles "$tmp/roles.json" > "$tmp/out" 2> "$tmp/err"; then
  ok; else fail "eval --roles: $(cat "$tmp/err")"; fi
expect_error "$missing" eval "$take" --truth "$truth" --method velocity
expect_error "partial.json" eval "$sample" "$take" --truth "$truth" "$truth" --method velocity --roles "$tmp/partial.json"
if "$bin" tune "$take" --truth "$truth" --method velocity --max-evaluations 3 --out "$tmp/p.json" --roles "$tmp/roles.json" > "$tmp/out" 2> "$tmp/err" &&
   [ -s "$tmp/p.json" ]; then ok; else fail "tune --roles: $(cat "$tmp/err")"; fi
expect_error "$missing" tune "$take" --truth "$truth" --method velocity --out "$tmp/p2.json"

# The usage text names --roles for each of these commands.
"$bin" help > "$tmp/help"
for c in info segment effort eval tune; do
  if grep "^  labanseg $c " "$tmp/help" | grep -q -- "--roles FILE.json"; then ok; else fail "help: $c lacks --roles"; fi
done

finish
