#!/usr/bin/env bash
# Builds the fuzz targets (clang-14, libFuzzer, ASan + UBSan; every library of
# the project instrumented) into build-fuzz/ and runs each one from its seeds.
#   tools/fuzz.sh --short        each target for 20000 runs (the test command's)
#   tools/fuzz.sh --runs N       each target for N runs (docs/fuzzing.md: 1000000)
#   tools/fuzz.sh --time S       each target for S seconds
# The corpus grows in build-fuzz/corpus/<target>/ (the repository's seeds,
# tests/fuzz/corpus/, are read, never written). A crash, a sanitizer report,
# a leak or a hang (> 10 s an input) fails the run; its input is kept in
# build-fuzz/crashes/<target>/ and the command to replay it is printed.
# Exit 0 only if every target ran clean.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
limit=(-runs=20000)
case "${1:---short}" in
  --short) ;;
  --runs) limit=(-runs="${2:?--runs N}") ;;
  --time) limit=(-max_total_time="${2:?--time S}") ;;
  *) echo "usage: tools/fuzz.sh [--short | --runs N | --time S]" >&2; exit 2 ;;
esac
"$root/tools/setup.sh"  # clang-14 and its runtime (libFuzzer, sanitizers) too
b="$root/build-fuzz"
CC=clang-14 CXX=clang++-14 cmake -S "$root" -B "$b" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSWARM_FUZZ=ON \
  -DSWARM_BUILD_TESTS=OFF >/dev/null
targets=(fuzz_scenario fuzz_runlog fuzz_csv fuzz_samples)
cmake --build "$b" -j"$(nproc)" --target "${targets[@]}" fuzz_seeds >"$b/build.log" 2>&1 || {
  tail -n 30 "$b/build.log"; exit 1; }
mkdir -p "$b/seeds/fuzz_samples"
"$b/tests/fuzz/fuzz_seeds" "$b/seeds/fuzz_samples"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
failed=0
for t in "${targets[@]}"; do
  corpus="$b/corpus/$t" crashes="$b/crashes/$t"
  mkdir -p "$corpus" "$crashes"
  seeds="$root/tests/fuzz/corpus/$t"
  [ "$t" = fuzz_samples ] && seeds="$b/seeds/fuzz_samples"
  # Every input of tests/fuzz/regressions/<target>/ (a crash once found) must pass first.
  regressions=("$root/tests/fuzz/regressions/$t"/*)
  [ -e "${regressions[0]}" ] || regressions=()
  if [ ${#regressions[@]} -gt 0 ] && ! "$b/tests/fuzz/$t" "${regressions[@]}" >"$b/$t.regressions.log" 2>&1; then
    echo "FAIL $t: a regression input crashes again (log: $b/$t.regressions.log)"
    failed=1
    continue
  fi
  if "$b/tests/fuzz/$t" "${limit[@]}" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
       -artifact_prefix="$crashes/" "$corpus" "$seeds" >"$b/$t.log" 2>&1; then
    echo "ok   $t: $(grep -E '^Done [0-9]+ runs' "$b/$t.log" | tail -n 1) ($(ls "$corpus" | wc -l) inputs in its corpus, ${#regressions[@]} regression inputs)"
  else
    echo "FAIL $t: $(grep -m1 -E 'ERROR|runtime error|deadly signal|timeout|out-of-memory' "$b/$t.log" || tail -n 1 "$b/$t.log")"
    echo "     input kept in $crashes/; replay: $b/tests/fuzz/$t $crashes/<file>; log: $b/$t.log"
    failed=1
  fi
done
exit $failed
