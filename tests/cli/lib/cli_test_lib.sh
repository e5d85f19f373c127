# Shared by the CLI test scripts in tests/cli (sourced, not a test itself: the CTest glob reads
# tests/cli/*.sh only). Each script is run as `bash SCRIPT LABANSEG_BIN DATA_DIR`.
#
# After sourcing: $bin, $data, $root (the repository), $tmp (removed on exit), the counters
# passes/failures with ok/fail, expect_error, and finish (prints the counts, sets the status).

bin="$1"
data="${2:-}"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
passes=0
failures=0
ok() { passes=$((passes + 1)); }
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# expect_error TEXT ARGS...: `labanseg ARGS` exits non-zero and its stderr is one line containing
# TEXT — plus, for usage errors, one "usage:" line after it.
expect_error() {
  local want="$1"; shift
  "$bin" "$@" > "$tmp/out" 2> "$tmp/err"
  local rc=$?
  local lines
  lines=$(wc -l < "$tmp/err")
  if [ "$rc" -eq 0 ]; then fail "exit 0 for: $*"; return; fi
  if ! grep -q -- "$want" "$tmp/err"; then fail "error for '$*' lacks '$want': $(cat "$tmp/err")"; return; fi
  if [ "$lines" -gt 2 ] || { [ "$lines" -eq 2 ] && ! sed -n 2p "$tmp/err" | grep -q '^usage:'; }; then
    fail "error for '$*' is not one line: $(cat "$tmp/err")"; return
  fi
  ok
}

# Prints the counts; the script's exit status is 0 only without failures.
finish() {
  echo "$passes passed, $failures failed"
  [ "$failures" -eq 0 ]
}
