#!/usr/bin/env bash
# Installs the dependencies (tools/setup.sh), configures and builds into build/.
# Usage: tools/build.sh [extra cmake arguments]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/tools/setup.sh"
werror=OFF
[ "${CI:-}" = "true" ] && werror=ON
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release -DSWARM_WERROR=$werror "$@" >/dev/null
# The build's own exit status decides (the filter's does not).
rc=0
cmake --build "$root/build" -j"$(nproc)" >"$root/build/build.log" 2>&1 || rc=$?
grep -vE '^\[ *[0-9]+%\]|^-- |Generating|Consolidate|Built target|Scanning|Linking|Building|^$' "$root/build/build.log" || true
exit "$rc"
