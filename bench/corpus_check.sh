#!/usr/bin/env bash
# Counts the corpus models that `ksmc check` accepts (exit code 0), and lists the others with
# their first error line. Not a test: a measurement (docs/dialects.md, "Alchemy" section).
# Usage: bench/corpus_check.sh CORPUS_DIR [KSMC_BINARY] [extra ksmc check flags...]
set -uo pipefail
dir=${1:?usage: bench/corpus_check.sh CORPUS_DIR [KSMC_BINARY] [flags...]}
root=$(cd "$(dirname "$0")/.." && pwd)
ksmc=${2:-$root/build/cli/ksmc}
shift $(($# >= 2 ? 2 : 1))
total=0
ok=0
while IFS= read -r -d '' f; do
  total=$((total + 1))
  if err=$(timeout 120 "$ksmc" check "$f" "$@" --no-warnings 2>&1 >/dev/null); then
    ok=$((ok + 1))
  else
    first=$(printf '%s\n' "$err" | grep -m1 -E 'error|timeout' || printf '%s\n' "$err" | head -1)
    echo "FAIL ${f#"$dir"/}: $first"
  fi
done < <(find "$dir" -name '*.mln' -print0 | sort -z)
echo "checked clean: $ok of $total"
