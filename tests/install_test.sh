#!/usr/bin/env bash
# Installs ksmc from a build folder into a temporary root and runs the installed commands:
# `ksmc --version`, `ksmc check` of an installed example model and `ksmc scene analyze` of an
# installed example scene (which runs the installed ksmc-scene from libexec). When cpack and
# dpkg-shlibdeps are there, it also builds the .deb, checks its Depends and does the same from
# the unpacked package (dpkg -x).
#   tests/install_test.sh BUILD_DIR
set -euo pipefail
build=$(realpath "${1:?usage: tests/install_test.sh BUILD_DIR}")
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

run_installed() {  # run_installed PREFIX_DIR: the checks on one installed tree
  local prefix=$1
  local ksmc=$prefix/bin/ksmc share=$prefix/share/ksmc
  [ -x "$prefix/libexec/ksmc/ksmc-scene" ] || { echo "no libexec/ksmc/ksmc-scene under $prefix"; return 1; }
  "$ksmc" --version
  (cd "$tmp" && "$ksmc" check "$share/examples/mln/smokers.mln" -e "$share/examples/mln/smokers.db")
  (cd "$tmp" && "$ksmc" scene analyze "$share/examples/scenes/fig1.scene.json" \
    -r "$share/rules/tabletop.mln" --graph "$tmp/g.svg" | tail -3)
  [ -s "$tmp/g.svg" ] || { echo "no scene graph written"; return 1; }
  for page in ksmc ksmc-check ksmc-infer ksmc-scene; do
    if [ -d "$prefix/share/man/man1" ]; then
      [ -s "$prefix/share/man/man1/$page.1" ] || { echo "missing man page $page.1"; return 1; }
    fi
  done
  [ -s "$prefix/share/bash-completion/completions/ksmc" ] || { echo "no bash completion"; return 1; }
}

echo "== cmake --install (DESTDIR)"
DESTDIR=$tmp/root cmake --install "$build" >/dev/null
prefix=$(grep '^CMAKE_INSTALL_PREFIX:' "$build/CMakeCache.txt" | cut -d= -f2)
run_installed "$tmp/root$prefix"

if command -v cpack >/dev/null && command -v dpkg-shlibdeps >/dev/null && command -v dpkg-deb >/dev/null; then
  echo "== cpack -G DEB"
  (cd "$tmp" && cpack --config "$build/CPackConfig.cmake" -B "$tmp/pkg" >"$tmp/cpack.log" 2>&1) ||
    { cat "$tmp/cpack.log"; exit 1; }
  deb=$(ls "$tmp"/pkg/*.deb)
  depends=$(dpkg-deb -f "$deb" Depends)
  echo "$(basename "$deb"): Depends: $depends"
  for lib in libopencv-core libfcl libgvc libstdc++6 libc6; do
    grep -q "$lib" <<<"$depends" || { echo "Depends lacks $lib"; exit 1; }
  done
  if grep -q "libopencv-imgcodecs\|libopencv-highgui" <<<"$depends"; then
    echo "Depends names OpenCV modules ksmc does not use"; exit 1
  fi
  dpkg -x "$deb" "$tmp/deb"
  run_installed "$tmp/deb/usr"
else
  echo "cpack, dpkg-shlibdeps or dpkg-deb missing: the .deb is not built (scripts/setup.sh --test installs them)"
fi
echo "install test: ok"
