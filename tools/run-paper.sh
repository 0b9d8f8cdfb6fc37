#!/usr/bin/env bash
# The README's main command: set-up, build, and the paper scenario (Section 4)
# as separate processes over DDS (leader, plant, the agent processes, monitor), loopback only.
# Usage: tools/run-paper.sh [OUT_DIR]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/tools/build.sh"
out=${1:-$root/runs/paper-$(date +%Y%m%d-%H%M%S)}
"$root/build/cli/swarm" run "$root/scenarios/paper.pbtxt" --out "$out"
echo "--- $out/report.md (figures beside it), metrics:"
sed -n '/^## Metrics/,$p' "$out/report.md"
