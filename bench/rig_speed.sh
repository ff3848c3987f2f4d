#!/usr/bin/env bash
# How fast the virtual rig simulates, flat out: 60 simulated seconds of the
# firmware in simavr with the MPU6050 model, no client. Prints the rig's own
# stats line (sim_s, wall_s, speed) and /usr/bin/time's CPU and memory.
# Usage: bench/rig_speed.sh [BUILD_DIR]   (default build/dev)
set -euo pipefail
build=${1:-build/dev}
link=$(mktemp -u /tmp/gyro-rig-bench.XXXXXX)
/usr/bin/time -v "$build/apps/gyro-rig/gyro-rig" --link "$link" --speed 0 --duration 60 2>&1 |
  grep -E 'gyro-rig: stats|User time|System time|Elapsed|Maximum resident'
