#!/usr/bin/env bash
# Rewrites the generated table of docs/keys.md (between its markers) from the loader's
# declarations: build/tetherland keys --markdown. Run after adding or changing a key.
set -euo pipefail
cd "$(dirname "$0")/.."
table=$(build/tetherland keys --markdown)
awk -v table="$table" '
  /<!-- keys:begin -->/ { print; print table; skip = 1; next }
  /<!-- keys:end -->/   { skip = 0 }
  !skip { print }' docs/keys.md > docs/keys.md.new
mv docs/keys.md.new docs/keys.md
