#!/usr/bin/env bash
# gyro-capture against the virtual rig: the poll schedule's error at 15 ms
# (p50/p99 of |actual - planned| request times, from gyro-capture's summary
# line), the highest poll rate without lost replies (shorter intervals,
# paper frames), and the CPU the capture uses during a paper-protocol run
# (user + system time over wall time, from /proc/PID/stat ticks).
# Not run by ctest. Usage: bench/capture_bench.sh BUILD_DIR [READINGS]
# (BUILD_DIR holds apps/gyro-capture/gyro-capture and apps/gyro-rig/gyro-rig).
set -euo pipefail
build="${1:?usage: bench/capture_bench.sh BUILD_DIR [READINGS]}"
readings="${2:-2000}"
cap="$build/apps/gyro-capture/gyro-capture"
rig="$build/apps/gyro-rig/gyro-rig"
tmp="$(mktemp -d)"
trap 'kill "$rigpid" 2>/dev/null || true; rm -rf "$tmp"' EXIT

"$rig" --link "$tmp/tty" >"$tmp/rig.log" 2>&1 &
rigpid=$!
for _ in $(seq 100); do [ -L "$tmp/tty" ] && break; sleep 0.05; done

hz=$(getconf CLK_TCK)
run() {  # run NAME ARGS...: one capture, prints its summary and CPU use
  local name="$1"; shift
  "$cap" --port "$tmp/tty" --out "$tmp/$name" --lock-dir "$tmp" --no-tui --progress-s 0 \
         --samples 10 --rounds 1 --readings "$readings" "$@" 2>"$tmp/$name.err" &
  local pid=$! t0 t1 ticks=0
  t0=$(date +%s.%N)
  while kill -0 "$pid" 2>/dev/null; do
    ticks=$(awk '{print $14 + $15}' "/proc/$pid/stat" 2>/dev/null || echo "$ticks")
    sleep 0.2
  done
  wait "$pid" || true
  t1=$(date +%s.%N)
  local summary sched
  summary=$(grep "runs complete" "$tmp/$name.err" | tail -1 | sed 's/^gyro-capture: //')
  sched=$(grep "schedule error" "$tmp/$name.err" | tail -1 | sed 's/^gyro-capture: schedule error |actual - planned| //')
  printf '%-22s %s\n%-22s %s\n%-22s cpu %.2f %% of one core over %.1f s\n' "$name" "$summary" "" "$sched" "" \
    "$(echo "$ticks / $hz / ($t1 - $t0) * 100" | bc -l)" "$(echo "$t1 - $t0" | bc -l)"
}

echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg), $(nproc) cores"
run interval_15ms_ext --interval-ms 15
run interval_15ms_paper --interval-ms 15 --frame paper
for iv in 5 2 1 0.5; do
  run "interval_${iv}ms_paper" --interval-ms "$iv" --reply-timeout-ms "$iv" --frame paper
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
