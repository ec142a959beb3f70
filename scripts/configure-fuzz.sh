#!/usr/bin/env bash
# Configures the instrumented clang build of scripts/fuzz.sh and scripts/sanitize.sh in
# folder $1 (Ninja, RelWithDebInfo, TL_FUZZ=ON: ASan + UBSan + libFuzzer's coverage on every
# library). One place, so that the two scripts configure it alike and share its objects.
# Ninja, because CMake's Makefiles build the targets named on one command one at a time.
set -euo pipefail
cd "$(dirname "$0")/.."
if [[ -f $1/CMakeCache.txt ]] && ! grep -q '^CMAKE_GENERATOR:INTERNAL=Ninja$' "$1/CMakeCache.txt"; then
  echo "configure-fuzz: $1 was configured with another generator; removing it"
  rm -rf "$1"
fi
CC=clang-14 CXX=clang++-14 cmake -S . -B "$1" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DTL_FUZZ=ON -DTL_BENCH=OFF >/dev/null
