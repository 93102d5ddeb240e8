#!/usr/bin/env bash
# Whole-command grounding timings (reading, building and grounding; the statistics output).
# Usage: bench/ground.sh path/to/ksmc [CORPUS_DIR]  (the MLN corpus, default ../shared/corpus; its
# large files are not in the repository). Prints one line per case: wall time, peak memory, and
# the network's atom and clause counts.
set -euo pipefail
ksmc=${1:?usage: bench/ground.sh path/to/ksmc}
corpus=${2:-"$(cd "$(dirname "$0")/../.." && pwd)/shared/corpus"}
run() {
  local name=$1
  shift
  local out
  out=$( { /usr/bin/time -f "TIME %e %M" "$ksmc" ground "$@" -w; } 2>&1 )
  local t m atoms clauses
  read -r t m < <(grep '^TIME' <<<"$out" | cut -d' ' -f2-)
  atoms=$(grep -o '^atoms: [0-9]*' <<<"$out" | cut -d' ' -f2)
  clauses=$(grep -o 'clauses: [0-9]*' <<<"$out" | head -1 | cut -d' ' -f2)
  printf '%-22s %6.2f s %7.1f MB  atoms %8s  clauses %8s\n' "$name" "$t" "$(bc -l <<<"$m/1024")" \
    "$atoms" "$clauses"
}
run tuffy_class "$corpus/tuffy/class/prog.mln" -e "$corpus/tuffy/class/evidence.db" \
  --query-file "$corpus/tuffy/class/query.db"
run test_university_big "$corpus/lomrf/Unit_Tests/TestUniversityBIG.mln" \
  -e "$corpus/lomrf/Unit_Tests/TestUniversityEvidence_BIG.db" -q AdvisedBy --no-unconstrained-query
run rc1000_prog "$corpus/tuffy/rc1000/prog.mln" -e "$corpus/tuffy/rc1000/evidence.db" \
  --query-file "$corpus/tuffy/rc1000/query.db"
run rc1000_prog2 "$corpus/tuffy/rc1000/rc1000_prog2.mln" -e "$corpus/tuffy/rc1000/evidence.db" \
  --query-file "$corpus/tuffy/rc1000/query.db"
run alchemy_testmln1 "$corpus/alchemy/exdata/testmln1.mln" -q R1,S1
run alchemy_testmln6 "$corpus/alchemy/exdata/testmln6.mln" -q R1,S1
run smokers_2000 "$corpus/synthetic-smokers/smoking-bench.mln" \
  -e "$corpus/synthetic-smokers/smk2000.db" -q Smokes,Cancer
run smokers_150_friends "$corpus/synthetic-smokers/smoking-bench.mln" \
  -e "$corpus/synthetic-smokers/smk150.db" -q Smokes,Cancer,Friends
run smokers_trans_60 "$corpus/synthetic-smokers/smoking-bench-trans.mln" \
  -e "$corpus/synthetic-smokers/smk60.db" -q Smokes,Cancer,Friends
