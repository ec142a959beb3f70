#!/usr/bin/env bash
# Installs tetherland's build and test dependencies from Debian packages. Idempotent:
# packages already present are not reinstalled, and apt is only asked when one is missing.
# The figures: PLplot's C++ API with its cairo drivers (png, svg, pdf) and a font. The
# report: Node.js and npm (build time: npm ci, esbuild) and Chromium (browser tests).
# Fuzzing and sanitizers (scripts/fuzz.sh, sanitize.sh): clang 14 and its compiler-rt
# (libFuzzer, ASan, UBSan), built with Ninja.
# Campaigns (tetherland sweep): SQLite, and Open MPI (mpirun) for --mpi.
# The sea (issue 12): GSL (spectral integration).
set -euo pipefail
pkgs=(cmake g++ make ninja-build pkg-config libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
      libsqlite3-dev libopenmpi-dev openmpi-bin libgsl-dev
      libgtest-dev libbenchmark-dev libplplot-dev plplot-driver-cairo fonts-dejavu-core
      libpng-dev chromium clang-14 libclang-rt-14-dev)
# Node.js and npm only when missing: a Node.js from another source brings its own npm,
# and Debian's npm package would conflict with it.
command -v node >/dev/null || pkgs+=(nodejs)
command -v npm >/dev/null || pkgs+=(npm)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "install-deps: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
