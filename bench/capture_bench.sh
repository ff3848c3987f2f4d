#!/usr/bin/env bash
# gyro-capture against the virtual rig. Not run by ctest.
#
#   bench/capture_bench.sh [--rt] BUILD_DIR [READINGS]
#     The rig paced to the wall clock (--speed 1): the poll schedule's error
#     at 15 ms (p50/p99 of |actual - planned| request times, from
#     gyro-capture's summary line), shorter intervals with paper frames, and
#     the CPU the capture uses (user + system time over wall time, from
#     /proc/PID/stat ticks). --rt runs the rig and the capture under
#     chrt -f 10 (SCHED_FIFO; needs root or CAP_SYS_NICE): other processes
#     no longer delay them, the kernel's pty work still runs as an ordinary
#     thread.
#
#   bench/capture_bench.sh --unpaced [--rt] BUILD_DIR [READINGS] [INTERVALS_MS...]
#     The highest poll rate without a lost reply: the rig unpaced
#     (--speed 0: the simulation as fast as it can, so the firmware answers
#     as soon as simavr gets there), the capture with paper frames at
#     decreasing intervals (reply window = interval), a fresh rig for each.
#     Per interval: replies/s achieved (wall clock, from the log's rows and
#     t_s), the same per simulated second (what the firmware and its UART
#     see: the rig's speed factor divides it out), timeouts, stale replies,
#     skipped slots; then the highest rate with none lost next to the link's
#     limit (115200 baud, 3-byte replies, 10 bits a byte: 3840/s; simavr's
#     UART counts 11 bits: 3490/s). --rt runs the capture (not the rig: an
#     unpaced rig never sleeps, and SCHED_FIFO would have the kernel throttle
#     it) under chrt -f 10.
#
# BUILD_DIR holds apps/gyro-capture/gyro-capture and apps/gyro-rig/gyro-rig.
set -euo pipefail
unpaced=0
rt=()
while [ $# -gt 0 ]; do
  case "$1" in
    --unpaced) unpaced=1; shift ;;
    --rt) rt=(chrt -f 10); shift ;;
    *) break ;;
  esac
done
usage="usage: bench/capture_bench.sh [--unpaced [--rt]] BUILD_DIR [READINGS] [INTERVALS_MS...]"
build="${1:?$usage}"
cap="$build/apps/gyro-capture/gyro-capture"
rig="$build/apps/gyro-rig/gyro-rig"
tmp="$(mktemp -d)"
rigpid=""
trap '[ -n "$rigpid" ] && kill "$rigpid" 2>/dev/null; rm -rf "$tmp"' EXIT

rigrt=()
start_rig() {  # start_rig ARGS...: a rig behind $tmp/tty (under ${rigrt[@]})
  rm -f "$tmp/tty"
  "${rigrt[@]}" "$rig" --link "$tmp/tty" "$@" >"$tmp/rig.log" 2>&1 &
  rigpid=$!
  for _ in $(seq 100); do [ -L "$tmp/tty" ] && break; sleep 0.05; done
}

stop_rig() {  # stop_rig: SIGTERM, wait; the rig's stats line stays in $tmp/rig.log
  kill "$rigpid" 2>/dev/null || true
  wait "$rigpid" 2>/dev/null || true
  rigpid=""
}

if [ "$unpaced" = 1 ]; then
  readings="${2:-4000}"
  shift $(( $# >= 2 ? 2 : 1 ))
  intervals=("$@")
  [ ${#intervals[@]} -gt 0 ] || intervals=(5 2 1 0.5 0.4 0.3 0.25 0.2 0.15 0.1)
  echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg), $(nproc) cores; rig --speed 0; paper frames," \
       "reply window = interval, $readings readings each${rt:+, capture under ${rt[*]}}"
  printf '%-9s %-8s %-10s %-12s %-9s %-9s %-6s %-8s %s\n' interval planned/s "replies/s" "per sim s" timeouts stale \
         skipped "rig x" "lost-free"
  best=""
  best_rate=0
  warmup="${CAPTURE_BENCH_WARMUP_S:-2}"
  for iv in "${intervals[@]}"; do
    start_rig --speed 0
    sleep "$warmup"
    out="$tmp/run_$iv"
    "${rt[@]}" "$cap" --port "$tmp/tty" --out "$out" --lock-dir "$tmp" --no-tui --progress-s 0 \
      --samples 10 --rounds 1 --readings "$readings" --interval-ms "$iv" --reply-timeout-ms "$iv" \
      --frame paper --max-timeouts 1000000 2>"$tmp/cap.err" || true
    stop_rig
    summary=$(grep "runs complete" "$tmp/cap.err" | tail -1)
    count() { echo "$summary" | grep -o "[0-9]* $1" | head -1 | cut -d' ' -f1; }
    timeouts=$(count timeouts); stale=$(count "stale replies"); skipped=$(count "skipped slots")
    speed=$(grep -o 'speed=[0-9.]*' "$tmp/rig.log" | tail -1 | cut -d= -f2)
    log="$out/n10_r1.csv"
    [ -f "$log" ] || log="$out/n10_r1.csv.partial"
    # replies/s: rows over the span of their request times.
    rate=$(awk -F, '!/^#/ && $1 ~ /^[0-9]+$/ {n++; t=$2} END {if (n > 1 && t > 0) printf "%.0f", (n-1)/t; else print 0}' "$log")
    sim_rate=$(echo "$rate / $speed" | bc -l | xargs printf '%.0f')
    planned=$(echo "1000 / $iv" | bc -l | xargs printf '%.0f')
    ok=no
    if [ "$timeouts" = 0 ] && [ "$stale" = 0 ] && [ "$skipped" = 0 ]; then
      ok=yes
      if [ -z "$best" ] || [ "$rate" -gt "$best_rate" ]; then
        best_rate=$rate
        best="$iv ms: $rate replies/s ($sim_rate per simulated second)"
      fi
    fi
    printf '%-9s %-8s %-10s %-12s %-9s %-9s %-6s %-8s %s\n' "$iv ms" "$planned" "$rate" "$sim_rate" "$timeouts" \
           "$stale" "$skipped" "$speed" "$ok"
  done
  echo "highest rate without a lost reply (no timeout, stale reply or skipped slot): ${best:-none}"
  echo "the link's limit: 3840 paper replies/s at 115200 baud (3490/s with simavr's 11 bits a byte)"
  echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
  exit 0
fi

readings="${2:-2000}"
rigrt=("${rt[@]}")  # a paced rig sleeps: it can run under SCHED_FIFO too
start_rig
hz=$(getconf CLK_TCK)
run() {  # run NAME ARGS...: one capture, prints its summary and CPU use
  local name="$1"; shift
  "${rt[@]}" "$cap" --port "$tmp/tty" --out "$tmp/$name" --lock-dir "$tmp" --no-tui --progress-s 0 \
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

echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg), $(nproc) cores${rt:+; rig and capture under ${rt[*]}}"
run interval_15ms_ext --interval-ms 15
run interval_15ms_paper --interval-ms 15 --frame paper
for iv in 5 2 1 0.5; do
  run "interval_${iv}ms_paper" --interval-ms "$iv" --reply-timeout-ms "$iv" --frame paper
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
