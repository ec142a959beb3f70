#!/usr/bin/env bash
# Quick start, second command: install, build, run every test (CTest + GoogleTest).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
ctest --test-dir build --output-on-failure -j"$(nproc)"
