#!/usr/bin/env bash
# The README's first command: installs what is missing, builds, and runs the
# main job on its built-in default.
#
# Today the main job is gyro-report over the committed example campaign in
# examples/campaign/ (5 N x 5 rounds, the paper's protocol): the paper's
# Tables 3-7 recomputed from run logs, the summary over N and the JSON
# report. Once the virtual rig and gyro-capture land, this becomes rig ->
# capture -> report with no hardware.
#
# Usage: scripts/demo.sh [OUT_DIR]   (default: out/demo)
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-out/demo}"

scripts/install-deps.sh
cmake --preset dev >/dev/null
cmake --build --preset dev

mkdir -p "$out"
report=build/dev/apps/gyro-report/gyro-report
"$report" examples/campaign \
  --json "$out/report.json" --csv "$out/report.csv" --markdown "$out/report.md"
echo
echo "demo: tables above; JSON, CSV and Markdown reports in $out/"
