#!/usr/bin/env bash
# Installs, only when missing, the Debian packages ksmc needs.
#   scripts/setup.sh          build and run ksmc (what scripts/run_example.sh needs)
#   scripts/setup.sh --test   also test, benchmark, fuzz, lint and package it (scripts/test.sh)
# Run as root or with sudo available. Safe to run again: it installs nothing that is present.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libboost-dev           # Spirit X3 (grammars)
  libeigen3-dev          # geometry, linear algebra
  # drawing the overlay and plots: only the two modules used (libopencv-dev would bring in VTK,
  # GDAL, Qt, ...; cmake/KsmcOpenCV.cmake finds these without its OpenCVConfig.cmake)
  libopencv-core-dev libopencv-imgproc-dev
  # `scene model/render/detect` (scene/imaging): SIFT, matching, triangulation; 16-bit PNG
  libopencv-features2d-dev libopencv-flann-dev libopencv-calib3d-dev libpng-dev
  libstb-dev             # PNG/JPEG reading, PNG writing (instead of OpenCV's imgcodecs)
  libfcl-dev             # box-box collision and distance
  libcli11-dev           # command line
  nlohmann-json3-dev     # JSON (scene files, reports)
  libfmt-dev             # formatting
  liblbfgspp-dev         # L-BFGS for weight learning
  graphviz libgraphviz-dev   # scene-graph pictures
  ccache                 # compiler cache (build.sh uses it when present)
  libglpk-dev            # exact MAP (integer programming)
)
if [ "${1:-}" = "--test" ]; then
  packages+=(
    libgtest-dev libgmock-dev googletest  # tests
    libbenchmark-dev       # benchmarks
    clang clang-format clang-tidy libclang-rt-dev  # fuzzers, formatting, lint
    python3                # golden-test runner
    help2man               # man pages from --help
    dpkg-dev file          # the .deb package (cpack, dpkg-shlibdeps) and its test
    strace                 # tests/self_contained_test.sh
    neovim                 # a real LSP client for the ksmc lsp test (tests/lsp/nvim_test.lua)
  )
fi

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
