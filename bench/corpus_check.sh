#!/usr/bin/env bash
# Counts the corpus models that `ksmc check` accepts (exit code 0), and lists the others with
# their first error line. Not a test: a measurement (docs/dialects.md, "Corpus").
# A file that another corpus model pulls in with `#include` and that does not check alone (it
# uses predicates the including theory declares) is an include fragment: it counts as clean
# when its includer checks clean, and is listed as "FRAGMENT ... checked with ...".
# Usage: bench/corpus_check.sh CORPUS_DIR [KSMC_BINARY] [extra ksmc check flags...]
set -uo pipefail
dir=${1:?usage: bench/corpus_check.sh CORPUS_DIR [KSMC_BINARY] [flags...]}
root=$(cd "$(dirname "$0")/.." && pwd)
ksmc=${2:-$root/build/cli/ksmc}
shift $(($# >= 2 ? 2 : 1))
total=0
ok=0
fragments=0
# includer_of FILE: a corpus model that #includes FILE (by its path relative to the includer).
includer_of() {
  local f=$1 inc rel
  while IFS= read -r -d '' inc; do
    while IFS= read -r rel; do
      if [ "$(cd "$(dirname "$inc")" && realpath -m "$rel")" = "$(realpath -m "$f")" ]; then
        echo "$inc"
        return 0
      fi
    done < <(sed -n 's/^[[:space:]]*#include[[:space:]]*"\([^"]*\)".*/\1/p' "$inc")
  done < <(grep -lZ '^[[:space:]]*#include' -r "$dir" --include='*.mln')
  return 1
}
while IFS= read -r -d '' f; do
  total=$((total + 1))
  if err=$(timeout 120 "$ksmc" check "$f" "$@" --no-warnings 2>&1 >/dev/null); then
    ok=$((ok + 1))
  else
    if inc=$(includer_of "$f") && timeout 120 "$ksmc" check "$inc" "$@" --no-warnings >/dev/null 2>&1; then
      ok=$((ok + 1))
      fragments=$((fragments + 1))
      echo "FRAGMENT ${f#"$dir"/}: checked with its includer ${inc#"$dir"/}"
      continue
    fi
    first=$(printf '%s\n' "$err" | grep -m1 -E 'error|timeout' || printf '%s\n' "$err" | head -1)
    echo "FAIL ${f#"$dir"/}: $first"
  fi
done < <(find "$dir" -name '*.mln' -print0 | sort -z)
echo "checked clean: $ok of $total ($fragments of them include fragments checked with their includer)"
