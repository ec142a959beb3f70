#!/usr/bin/env bash
# Quick start, first command: install, build, run a scenario (the paper's case by default).
# Usage: scripts/run.sh [SCENARIO] [tetherland run options...]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh
build/tetherland run "${@:-paper}"
