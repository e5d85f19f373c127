#!/usr/bin/env bash
# `labanseg info` on good takes of every format (exit 0, roles found) and on every malformed
# fixture (a one-line error naming the file, non-zero exit, never a crash).
# Usage: bash info_cli.sh LABANSEG_BIN DATA_DIR
set -uo pipefail
source "$(dirname "$0")/lib/cli_test_lib.sh"
fixtures="$root/tests/fixtures"

good() {
  if "$bin" info "$@" > "$tmp/out" 2> "$tmp/err" && grep -q "required roles found" "$tmp/out"; then
    passes=$((passes + 1))
  else
    fail "info $*: $(cat "$tmp/err")"
  fi
}

# bad EXPECTED_FILE ARGS...: the error must name EXPECTED_FILE.
bad() {
  local named="$1"; shift
  "$bin" info "$@" > "$tmp/out" 2> "$tmp/err"
  local rc=$?
  # 1 = input error; 128+ would be a crash.
  if [ "$rc" -ne 1 ]; then fail "info $* exited $rc: $(cat "$tmp/err")"; return; fi
  if [ "$(wc -l < "$tmp/err")" -ne 1 ] || ! grep -q "$(basename "$named")" "$tmp/err"; then
    fail "info $*: not a one-line error naming the file: $(cat "$tmp/err")"; return
  fi
  passes=$((passes + 1))
}

good "$root/assets/takes/sample.bvh"
for f in "$fixtures"/bvh/bad_*.bvh; do bad "$f" "$f"; done
for f in "$fixtures"/asf/bad_*.amc; do
  asf="$fixtures/asf/two_bone.asf"
  bad "$f" "$f" --asf "$asf"
done
for f in "$fixtures"/asf/bad_*.asf; do bad "$f" "$fixtures/asf/two_bone.amc" --asf "$f"; done
head -c 3000 /dev/urandom > "$tmp/random.c3d"; bad "$tmp/random.c3d" "$tmp/random.c3d"
head -c 3000 /dev/urandom > "$tmp/random.glb"; bad "$tmp/random.glb" "$tmp/random.glb"
head -c 3000 /dev/urandom > "$tmp/random.bvh"; bad "$tmp/random.bvh" "$tmp/random.bvh"
head -c 3000 /dev/urandom > "$tmp/random.fbx"; bad "$tmp/random.fbx" "$tmp/random.fbx"
for f in "$fixtures"/fbx/bad_*.fbx; do bad "$f" "$f"; done
: > "$tmp/empty.amc"; bad "$tmp/empty.amc" "$tmp/empty.amc" --asf "$fixtures/asf/two_bone.asf"
bad "$tmp/missing.bvh" "$tmp/missing.bvh"
bad "$tmp/take.xyz" "$tmp/take.xyz"

if [ -d "$data" ]; then
  good "$data/cmu86/86_01.amc"
  good "$data/cmu13/13_29.amc"
  good "$data/hdm05/HDM_dg_06-03_03_120.amc" --asf "$data/hdm05/HDM_dg.asf"
  good "$data/hdm05/HDM_dg_06-03_03_120.c3d"
  good "$data/perform-effort/throwing_1_0_1_1.bvh"
  # A truncated C3D reads the whole frames it still holds (135 of 202), and says so; cut inside
  # its first frame (data from byte 4608, 704 bytes a frame) it is refused.
  head -c 100000 "$data/hdm05/HDM_dg_06-03_03_120.c3d" > "$tmp/truncated.c3d"; good "$tmp/truncated.c3d"
  if grep -q "frames    135 at 120.000 fps" "$tmp/out" &&
     grep -q "note      the data section holds 135 whole frames, not the 202 claimed" "$tmp/out"; then
    passes=$((passes + 1))
  else
    fail "truncated C3D: $(cat "$tmp/out")"
  fi
  head -c 5000 "$data/hdm05/HDM_dg_06-03_03_120.c3d" > "$tmp/first_frame_cut.c3d"
  bad "$tmp/first_frame_cut.c3d" "$tmp/first_frame_cut.c3d"
  head -c 200000 "$data/cmu86/86_01.amc" > "$tmp/86_01.amc"; cp "$data/cmu86/86.asf" "$tmp/86.asf"
  "$bin" info "$tmp/86_01.amc" > /dev/null 2> "$tmp/err"; rc=$?
  # A truncated AMC ends mid-frame (an error) or on a frame boundary (fewer frames): never a crash.
  if [ "$rc" -le 1 ]; then passes=$((passes + 1)); else fail "truncated AMC exit $rc"; fi
elif [ "${LABANSEG_REQUIRE_DATA:-0}" = 1 ]; then
  fail "shared data required but missing: $data"
else
  echo "SKIPPED (no shared data at $data): info on the real takes"
fi

echo "$passes passed, $failures failed"
[ "$failures" -eq 0 ]
