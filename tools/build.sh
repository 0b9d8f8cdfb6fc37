#!/usr/bin/env bash
# Installs the dependencies (tools/setup.sh), configures and builds into build/.
# Usage: tools/build.sh [extra cmake arguments]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/tools/setup.sh"
werror=OFF
[ "${CI:-}" = "true" ] && werror=ON
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release -DSWARM_WERROR=$werror "$@" >/dev/null
cmake --build "$root/build" -j"$(nproc)" 2>&1 | grep -vE '^\[ *[0-9]+%\]|^-- |Generating|Consolidate|Built target|Scanning|Linking|Building|^$' || true
test "${PIPESTATUS[0]}" -eq 0
