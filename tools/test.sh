#!/usr/bin/env bash
# The README's test command: set-up, build, and every test (unit, DDS,
# integration; then the sanitizer build's tests and DDS run, tools/sanitize.sh;
# then a short fuzz run of every parser, tools/fuzz.sh --short).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/tools/build.sh"
cd "$root/build"
ctest --output-on-failure --timeout 600 "$@"
"$root/tools/sanitize.sh"
"$root/tools/fuzz.sh" --short
