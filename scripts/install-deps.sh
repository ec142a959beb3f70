#!/usr/bin/env bash
# Installs tetherland's build and test dependencies from Debian packages. Idempotent:
# packages already present are not reinstalled, and apt is only asked when one is missing.
set -euo pipefail
pkgs=(cmake g++ make libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
      libgtest-dev libbenchmark-dev)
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
