#!/usr/bin/env bash
# The layering check (check_layers.py) on a copy of the real tree: it passes as the tree is, and
# fails, naming the file, the line and the two layers, on each kind of wrong edge put in on purpose:
# an include up the graph, one across it, a forbidden library in the runtime, and a cycle in the
# declared graph (two folders that use each other).
# Usage: check_layers_test.sh SOURCE_DIR LAYERS_TXT
set -euo pipefail
source_dir=$1
layers=$2
check="$source_dir/tests/tools/check_layers.py"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for folder in runtime editor plugin samples; do cp -r "$source_dir/$folder" "$tmp/$folder"; done

fail() { echo "FAIL: $*" >&2; exit 1; }
# expect_rejected WHAT PATTERN [LAYERS]: the check exits 1 and prints a line matching PATTERN.
expect_rejected() {
  local what=$1 pattern=$2 graph=${3:-$layers} out status=0
  out=$("${PYTHON:-python3}" "$check" "$graph" "$tmp" 2>&1) || status=$?
  [ "$status" -eq 1 ] || fail "$what: exit $status, expected 1; output: $out"
  grep -Eq "$pattern" <<<"$out" || fail "$what: no line matching '$pattern' in: $out"
  echo "ok: $what -> $(grep -E "$pattern" <<<"$out" | head -n 1)"
}

"${PYTHON:-python3}" "$check" "$layers" "$tmp" || fail "the unchanged tree must pass"

take="$tmp/editor/src/authoring/io/take.cpp"
cp "$take" "$tmp/take.orig"
echo '#include "labanseg/authoring/document/editor_document.h"' >> "$take"
line=$(wc -l < "$take")
expect_rejected "io includes the editor document" \
  "^editor/src/authoring/io/take.cpp:$line: .* points up the graph: io is below document"
cp "$tmp/take.orig" "$take"

gltf="$tmp/editor/include/labanseg/authoring/export/gltf_writer.h"
cp "$gltf" "$tmp/gltf.orig"
sed -i '0,/#include "labanseg/s//#include "labanseg\/authoring\/evaluation\/evaluation.h"\n&/' "$gltf"
expect_rejected "export includes evaluation (siblings)" \
  "^editor/include/labanseg/authoring/export/gltf_writer.h:[0-9]+: .* crosses the graph: export does not use evaluation"
cp "$tmp/gltf.orig" "$gltf"

status_cpp="$tmp/runtime/src/support/status.cpp"
echo '#include <imgui.h>' >> "$status_cpp"
expect_rejected "the runtime includes ImGui" \
  "^runtime/src/support/status.cpp:[0-9]+: layer runtime must not include <imgui.h>"
cp "$source_dir/runtime/src/support/status.cpp" "$status_cpp"

# Two folders that use each other: io declared as using document.
sed 's/^io uses runtime$/io uses runtime document/' "$layers" > "$tmp/cyclic_layers.txt"
grep -q '^io uses runtime document$' "$tmp/cyclic_layers.txt" || fail "could not make the cyclic graph"
expect_rejected "io and document use each other" "the graph has a cycle: .*io.*document" \
  "$tmp/cyclic_layers.txt"

"${PYTHON:-python3}" "$check" "$layers" "$tmp" > /dev/null || fail "the restored tree must pass again"
echo "check_layers rejects each wrong edge and passes the tree"
