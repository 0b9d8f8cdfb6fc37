#!/usr/bin/env bash
# Makes the Python environment of the test-side tools (PyPI: the MCAP reader
# that checks `swarm export --mcap`) in DIR (default build/pyvenv), once, and
# prints its python. Versions pinned; a failed install fails (no silent skip).
# Usage: tools/py-venv.sh [DIR]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
dir=${1:-$root/build/pyvenv}
want="mcap==1.6.0 mcap-protobuf-support==0.6.0"
if [ ! -x "$dir/bin/python" ] || [ "$(cat "$dir/.pinned" 2>/dev/null)" != "$want" ]; then
  rm -rf "$dir"
  python3 -m venv "$dir" >&2
  # shellcheck disable=SC2086
  "$dir/bin/pip" install --quiet --disable-pip-version-check $want >&2
  echo "$want" > "$dir/.pinned"
fi
echo "$dir/bin/python"
