#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/) with clang in build-fuzz, seeds a corpus from the public
# MLN corpus files in tests/data/corpus and examples/, and runs each target for N seconds.
#   scripts/fuzz.sh [SECONDS] [TARGET ...]   (default 60 s, every target)
#   KSMC_FUZZ_BUILD_DIR=DIR scripts/fuzz.sh ... (default build-fuzz)
# Findings (crash-*, leak-*, timeout-*) land in BUILD/findings/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-60}
build=${KSMC_FUZZ_BUILD_DIR:-$root/build-fuzz}
shift || true

CXX=clang++ cmake -S "$root" -B "$build" -G Ninja -DKSMC_BUILD_FUZZ=ON -DKSMC_BUILD_TESTS=OFF \
  -DKSMC_BUILD_BENCH=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
all_targets=(mln_parser_fuzz db_parser_fuzz model_check_fuzz scene_json_fuzz lsp_server_fuzz fmt_fuzz
  object_db_fuzz)
targets=("${@:-${all_targets[@]}}")
ninja -C "$build" -j2 "${targets[@]}"

seed() {  # seed DIR EXT: copy small files with that extension into DIR (named by content hash)
  local dir=$1 ext=$2
  mkdir -p "$dir"
  find "$root/tests/data/corpus" "$root/examples" "$root/rules" -name "*.$ext" -size -32k 2>/dev/null |
    while read -r f; do cp "$f" "$dir/$(md5sum "$f" | cut -c1-16).$ext"; done
}
seed "$build/fuzz-corpus/mln" mln
seed "$build/fuzz-corpus/db" db
# model_check_fuzz reads a .mln, a NUL byte and a .db: each model alone, and with the first small
# evidence file of its folder.
mkdir -p "$build/fuzz-corpus/model"
find "$root/tests/data/corpus" "$root/examples" "$root/rules" "$root/tests" -name '*.mln' -size -32k 2>/dev/null |
  while read -r f; do
    name=$(md5sum "$f" | cut -c1-16)
    cp "$f" "$build/fuzz-corpus/model/$name"
    db=$(find "$(dirname "$f")" -maxdepth 1 -name '*.db' -size -32k | sort | head -1)
    if [ -n "$db" ]; then
      { cat "$f"; printf '\0'; cat "$db"; } >"$build/fuzz-corpus/model/$name-db"
    fi
  done
# scene_json_fuzz reads scene files: the examples, the test scenes and scenes imported from the BOP
# samples (fuzz/seeds/scene, see its README).
mkdir -p "$build/fuzz-corpus/scene"
find "$root/examples" "$root/tests" "$root/fuzz/seeds/scene" -name '*.scene.json' -size -64k 2>/dev/null |
  while read -r f; do cp "$f" "$build/fuzz-corpus/scene/$(md5sum "$f" | cut -c1-16).json"; done
# lsp_server_fuzz reads what a client writes: the golden exchanges of tests/lsp, framed.
mkdir -p "$build/fuzz-corpus/lsp"
for f in "$root"/tests/lsp/*/requests.jsonl; do
  python3 -c 'import json,sys
out=b""
for l in open(sys.argv[1], encoding="utf-8"):
    if l.strip() and not l.startswith("#") and not l.startswith("RAW ") and "$delete" not in l:
        b=l.strip().replace("${URI}","file:///tmp/x").replace("${DIR}","/tmp/x").encode()
        out+=b"Content-Length: %d\r\n\r\n" % len(b) + b
sys.stdout.buffer.write(out)' "$f" >"$build/fuzz-corpus/lsp/$(basename "$(dirname "$f")")"
done
# object_db_fuzz reads binary object databases: the tiny ones of fuzz/seeds/ksdb (see its README).
mkdir -p "$build/fuzz-corpus/ksdb"
cp "$root"/fuzz/seeds/ksdb/*.ksdb "$build/fuzz-corpus/ksdb/"
mkdir -p "$build/findings"

status=0
for target in "${targets[@]}"; do
  case $target in
    db_parser_fuzz) dir=db ;;
    model_check_fuzz) dir=model ;;
    scene_json_fuzz) dir=scene ;;
    lsp_server_fuzz) dir=lsp ;;
    object_db_fuzz) dir=ksdb ;;
    *) dir=mln ;;
  esac
  max_len=8192
  [ "$target" = object_db_fuzz ] && max_len=65536  # a database with one small object is 10-20 KB
  log=$build/findings/$target.log
  echo "== $target for ${seconds}s (log: $log)"
  if ! "$build/fuzz/$target" -max_total_time="$seconds" -max_len="$max_len" -timeout=10 \
    -artifact_prefix="$build/findings/" -print_final_stats=1 "$build/fuzz-corpus/$dir" >"$log" 2>&1; then
    status=1
    grep -E "ERROR|SUMMARY|Test unit written" "$log" || tail -20 "$log"
  fi
  grep -E "^stat::(number_of_executed_units|peak_rss_mb)|DONE" "$log" || true
done
exit $status
