#!/usr/bin/env bash
# Installs ksmc from a build folder into a temporary root and runs the installed commands:
# `ksmc --version`, `ksmc check` of an installed example model and `ksmc scene analyze` of an
# installed example scene with its pictures (which runs the installed ksmc-scene from libexec and
# its picture module), and that ksmc-scene without the module fails a picture request cleanly. When cpack and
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
    -r "$share/rules/tabletop.mln" --graph "$tmp/g.svg" --overlay "$tmp/o.png" | tail -3)
  [ -s "$tmp/g.svg" ] || { echo "no scene graph written"; return 1; }
  [ -s "$tmp/o.png" ] || { echo "no overlay written"; return 1; }
  rm -f "$tmp/g.svg" "$tmp/o.png"
  # Without its picture module beside it, ksmc-scene still analyzes, and a picture request fails
  # with the module's path, exit 2, and writes nothing.
  mkdir -p "$tmp/lonely"
  cp "$prefix/libexec/ksmc/ksmc-scene" "$tmp/lonely/"
  "$tmp/lonely/ksmc-scene" scene analyze "$share/examples/scenes/fig1.scene.json" \
    -r "$share/rules/tabletop.mln" >/dev/null
  local rc=0
  "$tmp/lonely/ksmc-scene" scene analyze "$share/examples/scenes/fig1.scene.json" \
    -r "$share/rules/tabletop.mln" --graph "$tmp/g.svg" --report "$tmp/r.json" >/dev/null \
    2>"$tmp/lonely.err" || rc=$?
  [ "$rc" = 2 ] || { echo "missing module: exit $rc, not 2"; return 1; }
  grep -q "cannot load the picture module $tmp/lonely/ksmc-scene-draw.so" "$tmp/lonely.err" ||
    { echo "missing module: unexpected message:"; cat "$tmp/lonely.err"; return 1; }
  [ ! -e "$tmp/g.svg" ] && [ ! -e "$tmp/r.json" ] ||
    { echo "missing module: an output file was written"; return 1; }
  rm -rf "$tmp/lonely"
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
  for lib in libopencv-core libfcl libgvc libglpk40 libstdc++6 libc6; do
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
