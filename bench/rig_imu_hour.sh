#!/usr/bin/env bash
# An hour of a still IMU on the virtual rig, as a user records and reads it:
# `gyro-capture stream` of every channel at 1 kHz (500000 baud), then
# `gyro-report allan --kalibr` (per-axis noise terms and Kalibr's imu.yaml),
# `gyro-report temp` (the bias against the die temperature) and
# `gyro-report recommend --warmup` (the wait after power-on). The rig's
# sensor warms up (35 -> 30 C, time constant 300 s) with a temperature
# coefficient, so the record has something for temp and recommend to find.
# Prints each program's summary and /usr/bin/time's wall, CPU and memory;
# the files stay in OUT_DIR. Write-up: bench/rig.md, "An hour of the IMU".
#
# Usage: bench/rig_imu_hour.sh [BUILD_DIR [MINUTES [OUT_DIR]]]
#   (defaults: build/dev, 60, a new directory under /tmp)
# Environment: RIG_MODEL="rig options" replaces the model options below;
# RECORD=0 skips the recording and reads OUT_DIR/imu.csv again.
set -euo pipefail
build=${1:-build/dev}
minutes=${2:-60}
out=${3:-$(mktemp -d /tmp/gyro-imu-hour.XXXXXX)}
mkdir -p "$out"
model=${RIG_MODEL:-"--seed 7 --temp-start 35 --temp-ambient 30 --temp-tau 300 --temp-coeff 0.004"}
rig="$build/apps/gyro-rig/gyro-rig"
capture="$build/apps/gyro-capture/gyro-capture"
report="$build/apps/gyro-report/gyro-report"
timed() { /usr/bin/time -f "  time: %e s wall, %U+%S s CPU, %M KB max RSS" "$@"; }

if [ "${RECORD:-1}" != 0 ]; then
  link="$out/rig"
  # shellcheck disable=SC2086  # the model options are words
  "$rig" --link "$link" --speed 0 $model >"$out/rig.log" 2>&1 &
  rig_pid=$!
  trap 'kill $rig_pid 2>/dev/null || true' EXIT
  for _ in $(seq 200); do [ -L "$link" ] && break; sleep 0.05; done

  echo "== record: $minutes min, gx,gy,gz,ax,ay,az,temp at 1 kHz (rig: $model)"
  timed "$capture" stream --port "$link" --out "$out/imu.csv" --lock-dir "$out" --progress-s 60 \
    --seconds $((minutes * 60)) --channels gx,gy,gz,ax,ay,az,temp --stream-interval-us 1000 \
    --stream-baud 500000 </dev/null
  kill $rig_pid 2>/dev/null || true
fi
ls -l "$out/imu.csv"

echo "== allan --kalibr (whole text in $out/allan.txt)"
timed "$report" allan "$out/imu.csv" --json "$out/allan.json" --kalibr "$out/imu.yaml" \
  --plot "$out/allan.svg" >"$out/allan.txt"
# Each axis's fit line and terms, the means, the die temperature.
grep -E '^(fit: over|IEEE 952|  angle random walk N|  velocity random walk N|  bias instability B|  rate random walk K|  acceleration random walk K|UNRELIABLE|die temperature)' \
  "$out/allan.txt"
cat "$out/imu.yaml"
echo "== temp"
timed "$report" temp "$out/imu.csv"
echo "== recommend --warmup"
timed "$report" recommend --warmup "$out/imu.csv"
echo "files in $out"
