#!/usr/bin/env bash
# Installs, only when missing, every Debian package ksmc needs to build, test, benchmark and fuzz.
# Run as root or with sudo available. Safe to run again: it installs nothing that is present.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libboost-dev           # Spirit X3 (grammars)
  libeigen3-dev          # geometry, linear algebra
  libopencv-dev          # camera model, drawing, images
  libfcl-dev             # box-box collision and distance
  libcli11-dev           # command line
  nlohmann-json3-dev     # JSON (scene files, reports)
  libfmt-dev             # formatting
  liblbfgspp-dev         # L-BFGS for weight learning
  graphviz libgraphviz-dev   # scene-graph pictures
  libgtest-dev libgmock-dev googletest  # tests
  libbenchmark-dev       # benchmarks
  clang clang-format clang-tidy libclang-rt-dev  # fuzzers, formatting, lint
  python3                # golden-test runner
  ccache                 # compiler cache (build.sh uses it when present)
  libglpk-dev            # exact MAP (integer programming)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

echo "setup: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
