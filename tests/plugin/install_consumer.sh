#!/usr/bin/env bash
# Installs the build to a temporary prefix, copies tests/plugin/consumer outside the source tree,
# configures it with find_package(labanseg) against that prefix only, builds it and runs its two
# programs (C on labanseg::plugin, C++ on labanseg::runtime) on the default model.
# Usage: bash install_consumer.sh CMAKE BUILD_DIR CONSUMER_SRC SCRATCH MODEL [EXTRA_FLAGS]
set -euo pipefail
cmake="$1"; build="$2"; consumer="$3"; scratch="$4"; model="$5"; flags="${6:-}"
rm -rf "$scratch"
mkdir -p "$scratch"
prefix="$scratch/prefix"
# Prints a step's log when it fails.
step() { local log="$1"; shift; "$@" > "$log" 2>&1 || { cat "$log"; echo "FAIL: $*"; exit 1; }; }
step "$scratch/install.log" "$cmake" --install "$build" --prefix "$prefix"
echo "installed: $(cd "$prefix" && find . \( -type f -o -type l \) | sort | tr '\n' ' ')"
cp -r "$consumer" "$scratch/src"
step "$scratch/configure.log" "$cmake" -S "$scratch/src" -B "$scratch/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF \
  -DCMAKE_C_FLAGS="$flags" -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$flags"
step "$scratch/build.log" "$cmake" --build "$scratch/build"
"$scratch/build/consumer_c" "$model"
"$scratch/build/consumer_cpp" "$model"
echo "install consumer: OK"
