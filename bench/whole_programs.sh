#!/usr/bin/env bash
# The whole programs as users run them, next to their Python peers, on the
# same files, each command a fresh process under /usr/bin/time -v (wall,
# user + system CPU, peak RSS), repeated; prints every run and the minimum
# of each. Usage:
#   bench/whole_programs.sh GYRO_REPORT PYTHON RUN_LOG RATE_STREAM [REPEATS]
# e.g.
#   build/dev/bench/gyro-bench-log --rows 10000000 --repeat 1 --keep --tmpdir /tmp/b
#   python3 bench/make_rate_stream.py /tmp/b/rate.csv
#   bench/whole_programs.sh build/dev/apps/gyro-report/gyro-report /tmp/venv/bin/python \
#       /tmp/b/gyro-bench-log.*/bench.csv /tmp/b/rate.csv 5
# With GYRO_REPORT_BEFORE=another/gyro-report set, that build is measured in
# the same runs too (before-run, before-allan), for a before/after.
# PYTHON needs numpy, pyarrow and allantools (a venv:
# pip install numpy pyarrow allantools). See bench/allan.md.
set -euo pipefail
gyro=${1:?usage: $0 GYRO_REPORT PYTHON RUN_LOG RATE_STREAM [REPEATS]}
python=${2:?python}
run_log=${3:?run log}
rate=${4:?rate stream}
repeats=${5:-3}
out=$(mktemp -d "${TMPDIR:-/tmp}/gyro-whole.XXXXXX")
trap 'rm -rf "$out"' EXIT

# The peers: pyarrow.csv reads the file (its '#' lines skipped), numpy
# fits the line / allantools computes the curve, as the programs do.
cat > "$out/peer_run.py" <<'PY'
import sys, pyarrow.csv as pc, numpy as np
path = sys.argv[1]
skip = 0
with open(path) as f:
    for line in f:
        if not line.startswith('#'):
            break
        skip += 1
t = pc.read_csv(path, read_options=pc.ReadOptions(skip_rows=skip))
slope, intercept = np.polyfit(t.column('t_s').to_numpy(), t.column('yaw_deg').to_numpy(), 1)
print(slope, intercept)
PY
cat > "$out/peer_allan.py" <<'PY'
import sys, pyarrow.csv as pc, numpy as np, allantools
path = sys.argv[1]
skip = 0
with open(path) as f:
    for line in f:
        if not line.startswith('#'):
            break
        skip += 1
t = pc.read_csv(path, read_options=pc.ReadOptions(skip_rows=skip))
y = t.column('rate_dps').to_numpy(zero_copy_only=False)
taus, adev, err, n = allantools.oadev(y, rate=200.0, data_type='freq', taus='octave')
print(len(taus), adev[0])
PY

measure() {  # NAME COMMAND...
  local name=$1
  shift
  /usr/bin/time -v "$@" > /dev/null 2> "$out/time.txt" || { cat "$out/time.txt"; exit 1; }
  awk -v n="$name" -F': ' '
    /Elapsed \(wall clock\)/ { split($2, a, ":"); wall = (length(a) == 3) ? a[1] * 3600 + a[2] * 60 + a[3] : a[1] * 60 + a[2] }
    /User time/ { user = $2 } /System time/ { sys = $2 } /Maximum resident/ { rss = $2 / 1024 }
    END { printf "%-12s wall %7.3f s  cpu %7.3f s  peak %7.1f MiB\n", n, wall, user + sys, rss }' "$out/time.txt"
}

echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
cat "$run_log" "$rate" > /dev/null  # warm the page cache
for ((i = 0; i < repeats; ++i)); do
  measure gyro-run "$gyro" "$run_log" --json "$out/run.json"
  measure peer-run "$python" "$out/peer_run.py" "$run_log"
  measure gyro-allan "$gyro" allan "$rate" --taus octave -q
  measure peer-allan "$python" "$out/peer_allan.py" "$rate"
  if [[ -n "${GYRO_REPORT_BEFORE:-}" ]]; then
    measure before-run "$GYRO_REPORT_BEFORE" "$run_log" --json "$out/run.json"
    measure before-allan "$GYRO_REPORT_BEFORE" allan "$rate" --taus octave -q
  fi
done | tee "$out/runs.txt"
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "minimum of $repeats:"
awk '{ if (!($1 in w) || $3 < w[$1]) w[$1] = $3; if (!($1 in c) || $6 < c[$1]) c[$1] = $6; if (!($1 in m) || $9 < m[$1]) m[$1] = $9 }
     END { for (k in w) printf "%-12s wall %7.3f s  cpu %7.3f s  peak %7.1f MiB\n", k, w[k], c[k], m[k] }' "$out/runs.txt" | sort
bytes=$(stat -c %s "$run_log")
awk -v b="$bytes" '{ if (!($1 in w) || $3 < w[$1]) w[$1] = $3 }
     END { printf "run log %.0f MB: gyro %.2f GB/s (wall), peer %.2f GB/s; gyro-report is %.1fx the peer on the run log, %.1fx on the rate stream (wall)\n",
           b / 1e6, b / w["gyro-run"] / 1e9, b / w["peer-run"] / 1e9, w["peer-run"] / w["gyro-run"], w["peer-allan"] / w["gyro-allan"] }' "$out/runs.txt"
