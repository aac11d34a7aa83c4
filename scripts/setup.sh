#!/usr/bin/env bash
# Installs the Debian packages casmf needs, only those that are missing, so a second run is fast.
set -euo pipefail
pkgs=(build-essential cmake git libeigen3-dev libsundials-dev libgtest-dev nlohmann-json3-dev
      libceres-dev python3-matplotlib python3-numpy python3-scipy clang-format gfortran
      pybind11-dev python3-dev python3-pytest)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all packages present"
  exit 0
fi
echo "setup: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
