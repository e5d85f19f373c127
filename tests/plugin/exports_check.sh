#!/usr/bin/env bash
# liblabanseg exports exactly the functions labanseg.h declares with LABANSEG_API: every one of
# them, and no other symbol (no C++ symbol of the runtime, authoring or standard library).
# Usage: bash exports_check.sh LIBLABANSEG.so labanseg.h
set -uo pipefail
lib="$1"
header="$2"
exported=$(nm -D --defined-only "$lib" | awk '{print $3}' | sed 's/@.*//' | sort -u)
declared=$(grep -oE 'LABANSEG_API [^(]*labanseg_[a-z0-9_]+\(' "$header" | sed -E 's/.*[ *](labanseg_[a-z0-9_]+)\($/\1/' | sort -u)
failures=0
others=$(comm -23 <(echo "$exported") <(echo "$declared"))
missing=$(comm -13 <(echo "$exported") <(echo "$declared"))
if [ -n "$others" ]; then echo "FAIL: exported but not in labanseg.h:"; echo "$others" | head -20; failures=1; fi
if [ -n "$missing" ]; then echo "FAIL: declared but not exported:"; echo "$missing"; failures=1; fi
echo "$(echo "$declared" | wc -l) functions declared, $(echo "$exported" | wc -l) symbols exported"
[ "$failures" -eq 0 ] && echo "exports: OK"
exit "$failures"
