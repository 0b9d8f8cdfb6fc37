#!/usr/bin/env bash
# Builds everything with clang-14, AddressSanitizer and UndefinedBehaviorSanitizer
# into build-asan/, runs the unit and DDS tests there, then one DDS run of the
# paper scenario (separate processes, loopback only), which must be clean in
# every process's log and equal, bit for bit, to the sanitized `swarm sim`.
# Part of the README's test command. Findings inside Debian's Fast DDS (not
# instrumented, not ours) are switched off or suppressed, as docs/fuzzing.md
# ("Sanitizers") lists; anything else fails.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/tools/setup.sh"
b="$root/build-asan"
CC=clang-14 CXX=clang++-14 cmake -S "$root" -B "$b" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSWARM_SANITIZE=ON >/dev/null
cmake --build "$b" -j"$(nproc)" >"$b/build.log" 2>&1 || { tail -n 30 "$b/build.log"; exit 1; }
# new_delete_type_mismatch: Fast DDS 2.9 deletes its StatisticsWriterImpl through
# a base of another size (RTPSWriter::~RTPSWriter); leaks: Fast DDS's own.
export ASAN_OPTIONS=detect_leaks=1:new_delete_type_mismatch=0:abort_on_error=1
export LSAN_OPTIONS="suppressions=$root/tests/sanitize/lsan.supp"
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
(cd "$b" && ctest -LE integration -E '^SecurityTest[.]' --output-on-failure --timeout 900 -j"$(nproc)")
# The DDS-Security tests with the slow unwinder: Fast DDS's PKI-DH leaks the
# X509 it reads of a participant it refuses, and the fast unwinder stops in
# libcrypto (no frame pointers), so without it the leak's stack never reaches
# libfastrtps.so and its suppression (9 tests, 48 s on 2 cores).
(cd "$b" && ASAN_OPTIONS="$ASAN_OPTIONS:fast_unwind_on_malloc=0" \
  ctest -L dds -R '^SecurityTest[.]' --output-on-failure --timeout 900 -j"$(nproc)")
tmp=$(mktemp -d /tmp/swarm-asan.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
"$b/cli/swarm" sim "$root/scenarios/paper.pbtxt" --out "$tmp/sim" >/dev/null
rc=0
"$b/cli/swarm" run "$root/scenarios/paper.pbtxt" --out "$tmp/dds" >"$tmp/run.log" 2>&1 || rc=$?
found=$(grep -lE "ERROR: AddressSanitizer|ERROR: LeakSanitizer|runtime error:" "$tmp/run.log" "$tmp/dds/logs/"* 2>/dev/null || true)
if [ $rc -ne 0 ] || [ -n "$found" ] || ! cmp -s "$tmp/sim/timeseries.csv" "$tmp/dds/timeseries.csv"; then
  echo "sanitize: the sanitized DDS run of the paper scenario failed: exit $rc; reports in: ${found:-none}"
  tail -n 5 "$tmp/run.log"
  for f in $found; do grep -m3 -A6 -E "ERROR: |runtime error:" "$f"; done
  exit 1
fi
echo "sanitize: unit and DDS tests clean under ASan + UBSan; the sanitized DDS run of the paper scenario is clean and equals swarm sim bit for bit"
