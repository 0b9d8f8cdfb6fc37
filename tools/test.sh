#!/usr/bin/env bash
# The README's test command: set-up, build, and every test (unit, integration).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/tools/build.sh"
cd "$root/build"
ctest --output-on-failure --timeout 600 "$@"
