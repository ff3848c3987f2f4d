#!/usr/bin/env bash
# The README's first command: installs what is missing, builds, and runs the
# main job on its built-in default, with no hardware:
#
#   1. gyro-rig: the real firmware (the AVR image the build made) in simavr,
#      with a simulated MPU6050, behind a pseudo-terminal;
#   2. gyro-capture: the paper's campaign on that link (N = 10, 50, 100, 500,
#      1000), shortened by default to 3 rounds x 400 readings at 15 ms so it
#      finishes in about two minutes; --full runs the paper's whole protocol
#      (5 rounds x 4000 readings, about 25 minutes);
#   3. gyro-capture stream: 60 s of the firmware's raw rate stream from the
#      still sensor (the rig unpaced: about 15 s), and gyro-report allan on
#      it: the Allan deviation, its figure and the fitted noise terms;
#   4. gyro-report: the paper's Tables 3-7 from the logs, the summary over N
#      beside the rig's noise model's prediction, the figures (Fig. 3-9) and one
#      self-contained HTML report.
#
# Usage: scripts/demo.sh [--full] [--seed N] [OUT_DIR]   (default OUT_DIR: out/demo)
set -euo pipefail
cd "$(dirname "$0")/.."

rounds=3 readings=400 seed=1 out=out/demo
while [ $# -gt 0 ]; do
  case "$1" in
    --full) rounds=5 readings=4000 ;;
    --seed) seed="$2"; shift ;;
    -h|--help) sed -n '2,18p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "demo: unknown option $1 (see --help)" >&2; exit 2 ;;
    *) out="$1" ;;
  esac
  shift
done

scripts/install-deps.sh
cmake --preset dev >/dev/null
cmake --build --preset dev

bin=build/dev/apps
rm -rf "$out/runs"
mkdir -p "$out"
work=$(mktemp -d)
rig_pid=""
cleanup() {
  if [ -n "$rig_pid" ] && kill -0 "$rig_pid" 2>/dev/null; then
    kill -TERM "$rig_pid" 2>/dev/null || true
    wait "$rig_pid" 2>/dev/null || true
  fi
  rm -rf "$work"
}
trap cleanup EXIT

echo
echo "demo: starting the virtual rig (firmware in simavr, simulated MPU6050, seed $seed)"
"$bin/gyro-rig/gyro-rig" --link "$work/gyro0" --seed "$seed" >"$out/rig.log" 2>&1 &
rig_pid=$!
for _ in $(seq 100); do
  grep -q '^gyro-rig: ready' "$out/rig.log" 2>/dev/null && break
  kill -0 "$rig_pid" 2>/dev/null || { cat "$out/rig.log" >&2; echo "demo: gyro-rig did not start" >&2; exit 1; }
  sleep 0.1
done
grep -q '^gyro-rig: ready' "$out/rig.log" || { cat "$out/rig.log" >&2; echo "demo: gyro-rig not ready" >&2; exit 1; }

echo "demo: capturing N = 10,50,100,500,1000 x $rounds rounds x $readings readings at 15 ms"
"$bin/gyro-capture/gyro-capture" --port "$work/gyro0" --out "$out/runs" \
  --samples 10,50,100,500,1000 --rounds "$rounds" --readings "$readings" \
  --lock-dir "$work" --no-tui

kill -TERM "$rig_pid" && wait "$rig_pid" || true
rig_pid=""
grep '^gyro-rig: stats' "$out/rig.log" || true

echo
echo "demo: 60 s of the raw rate stream from the still sensor (rig unpaced), then its Allan deviation"
"$bin/gyro-rig/gyro-rig" --link "$work/gyro1" --seed "$seed" --speed 0 >"$out/rig-stream.log" 2>&1 &
rig_pid=$!
for _ in $(seq 100); do
  grep -q '^gyro-rig: ready' "$out/rig-stream.log" 2>/dev/null && break
  sleep 0.1
done
rm -f "$out/still.csv" "$out/still.csv.partial"
"$bin/gyro-capture/gyro-capture" stream --port "$work/gyro1" --seconds 60 --out "$out/still.csv" \
  --lock-dir "$work" --progress-s 5
kill -TERM "$rig_pid" && wait "$rig_pid" || true
rig_pid=""
"$bin/gyro-report/gyro-report" allan "$out/still.csv" --json "$out/allan.json" --plot "$out/allan.svg" |
  sed -n '/noise terms fitted/,$p'

echo
"$bin/gyro-report/gyro-report" "$out/runs" \
  --json "$out/report.json" --csv "$out/report.csv" --markdown "$out/report.md" \
  --plots "$out/figures" --html "$out/report.html" --predict --rig-model
echo
echo "demo: logs in $out/runs/, figures in $out/figures/, Allan deviation in $out/allan.svg and $out/allan.json"
echo "demo: report: $(realpath "$out/report.html")"
