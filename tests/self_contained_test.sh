#!/usr/bin/env bash
# Proves the tests read nothing outside the repository: re-runs every CLI golden case
# (tests/cli/<case>/) inside a private mount namespace in which ../shared (the reading matter
# beside the project) is hidden under an empty tmpfs. Also fails when a test, script or example
# names ../shared or KSMC_SHARED_DIR (the benchmarks may: their large inputs are not in the
# repository, bench/RESULTS.md).
#   tests/self_contained_test.sh KSMC
# Needs root for `unshare -m` (CI runs as root); otherwise it is skipped (exit 77, ctest SKIP).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
ksmc=$(realpath "${1:?usage: tests/self_contained_test.sh KSMC}")

cd "$root"
# A quoted path into ../shared, the old KSMC_SHARED_DIR define or the golden runner's old $SHARED.
pattern='KSMC_SHARED_DIR|[$]SHARED\b|["'"'"'][^"'"'"']*(\.\./shared|/work/shared)'
if git grep -n -I -E "$pattern" -- tests scripts examples ':!tests/self_contained_test.sh' \
  ':!*.md' >/tmp/ksmc-shared-refs.$$ 2>/dev/null; then
  echo "files outside the repository named by tests, scripts or examples:"
  cat /tmp/ksmc-shared-refs.$$
  rm -f /tmp/ksmc-shared-refs.$$
  exit 1
fi
rm -f /tmp/ksmc-shared-refs.$$

if [ "$(id -u)" -ne 0 ]; then
  echo "SKIPPED: hiding ../shared needs root (unshare -m; CI runs as root)"
  exit 77
fi
if ! unshare -m true 2>/dev/null; then
  echo "SKIPPED: unshare -m is not permitted here"
  exit 77
fi
shared=$(realpath -m "$root/../shared")
export root ksmc shared
unshare -m bash -euo pipefail -c '
  mount --make-rprivate /
  if [ -d "$shared" ]; then
    mount -t tmpfs -o size=64k,mode=0555 ksmc-hidden "$shared"
    [ -z "$(ls -A "$shared")" ] || { echo "could not hide $shared"; exit 1; }
    echo "hidden: $shared"
  fi
  cd "$root/tests/cli"
  failed=0
  total=0
  for c in */; do
    c=${c%/}
    [ -f "$c/cmd" ] || continue
    total=$((total + 1))
    if ! out=$(python3 run_case.py "$c" "$ksmc" 2>&1); then
      echo "FAILED with ../shared hidden: $c"
      echo "$out" | head -30
      failed=$((failed + 1))
    fi
  done
  echo "$((total - failed)) of $total CLI cases pass with ../shared hidden"
  [ "$failed" -eq 0 ]
'
