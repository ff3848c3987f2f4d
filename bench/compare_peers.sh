#!/usr/bin/env bash
# Times gyro-bench-log and the Python CSV readers it is compared with
# (numpy.loadtxt, pandas.read_csv, pyarrow.csv; each only if importable by
# the interpreter given) on one and the same generated log, then deletes it.
# Usage: bench/compare_peers.sh BENCH_BINARY [PYTHON] [ROWS]
#   e.g. bench/compare_peers.sh build/dev/bench/gyro-bench-log /tmp/venv/bin/python
# Debian 12's python3 has none of the three by default; a venv with
# `pip install numpy pandas pyarrow` does.
set -euo pipefail
bench=${1:?usage: $0 BENCH_BINARY [PYTHON] [ROWS]}
python=${2:-python3}
rows=${3:-10000000}

dir=$(mktemp -d "${TMPDIR:-/tmp}/gyro-compare.XXXXXX")
trap 'rm -rf "$dir"' EXIT

# Generate with the benchmark itself (--keep leaves the file in its own
# temporary directory; move it into ours so the trap removes it).
out=$("$bench" --rows "$rows" --repeat 1 --keep --tmpdir "$dir")
log=$(printf '%s\n' "$out" | sed -n 's/^kept //p')
"$bench" --file "$log" --repeat 3

"$python" - "$log" <<'PY'
import sys, time
path = sys.argv[1]
skip = 0
with open(path) as f:
    for line in f:
        if not line.startswith('#'):
            break
        skip += 1

def best(fn, n=2):
    times = []
    for _ in range(n):
        t = time.perf_counter(); rows = fn(); times.append(time.perf_counter() - t)
    return min(times), rows

try:
    import numpy as np
    s, r = best(lambda: len(np.loadtxt(path, delimiter=',', skiprows=skip + 1)), 1)
    print(f"numpy.loadtxt           {s:7.3f} s  rows {r}  (numpy {np.__version__})")
except ImportError:
    print("numpy: not importable, skipped")
try:
    import pandas as pd
    s, r = best(lambda: len(pd.read_csv(path, comment='#')))
    print(f"pandas.read_csv(comment='#') {s:7.3f} s  rows {r}  (pandas {pd.__version__})")
except ImportError:
    print("pandas: not importable, skipped")
try:
    import pyarrow.csv as pc, pyarrow as pa
    s, r = best(lambda: pc.read_csv(path, read_options=pc.ReadOptions(skip_rows=skip)).num_rows)
    print(f"pyarrow.csv.read_csv    {s:7.3f} s  rows {r}  (pyarrow {pa.__version__})")
except ImportError:
    print("pyarrow: not importable, skipped")
PY
