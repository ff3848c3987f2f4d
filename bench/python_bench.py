#!/usr/bin/env python3
"""gyrodrift from Python against its Python peers on the same 10^7 samples:

  gyrodrift.allan (and overwrite=True)  vs  allantools.oadev (freq data, the same taus)
  gyrodrift.fit_run of a 10^7-row log   vs  pandas.read_csv + numpy.polyfit of |yaw|

Each measurement runs in its own process, which first loads its input (the
rate array from a .npy file; the log is a file), so that the peak memory it
reports is the call's own: the high-water mark of resident memory during
the call minus the resident memory just before it (/proc/self/status).

  PYTHONPATH=build/dev/python python3 bench/python_bench.py [--samples N] [--what PART]

--what allan|allan-overwrite|allantools|fit_run|pandas|all (default all);
a peer that is not importable is reported as skipped. Writes a Markdown
table on stdout (bench/python.md has the numbers and the machine).
"""
import argparse
import os
import subprocess
import sys
import tempfile

import numpy as np

CHILD = r"""
import sys, time
import numpy as np
what, path = sys.argv[1], sys.argv[2]

def status(key):
    with open('/proc/self/status') as f:
        for line in f:
            if line.startswith(key + ':'):
                return int(line.split()[1]) / 1024.0  # MiB
    return float('nan')

def reset_peak():
    # Linux >= 4.0: writing 5 to clear_refs resets VmHWM to the current RSS.
    try:
        with open('/proc/self/clear_refs', 'w') as f:
            f.write('5')
    except OSError:
        pass

tau0 = 0.005
if what.startswith('allan') or what == 'allantools':
    data = np.load(path)
else:
    data = None
import gyrodrift
if what == 'allantools':
    import allantools
if what == 'pandas':
    import pandas as pd
before = status('VmRSS')
reset_peak()
t0 = time.perf_counter()
if what == 'allan':
    out = gyrodrift.allan(data, tau0)
    count = len(out['curve']['tau_s'])
elif what == 'allan-overwrite':
    out = gyrodrift.allan(data, tau0, overwrite=True)
    count = len(out['curve']['tau_s'])
elif what == 'allantools':
    m = np.array(sys.argv[3].split(','), dtype=float)  # gyrodrift's taus (20 per decade)
    out = allantools.oadev(data, rate=1 / tau0, data_type='freq', taus=m * tau0)
    count = len(out[0])
elif what == 'fit_run':
    out = gyrodrift.fit_run(path)
    count = out['points']
elif what == 'pandas':
    df = pd.read_csv(path, comment='#')
    slope, intercept = np.polyfit(df['t_s'].to_numpy(), np.abs(df['yaw_deg'].to_numpy()), 1)
    count = len(df)
dt = time.perf_counter() - t0
peak = status('VmHWM')
print(f"{dt:.3f} {peak - before:.1f} {count}")
"""


def child(python, what, path, extra=()):
    p = subprocess.run([python, "-c", CHILD, what, path, *extra], capture_output=True, text=True)
    if p.returncode != 0:
        last = (p.stderr.strip().splitlines() or ["?"])[-1]
        return None, last
    secs, mib, count = p.stdout.split()
    return (float(secs), float(mib), int(count)), None


def write_log(path, n, tau0=0.015, chunk=1_000_000):
    rng = np.random.default_rng(1)
    with open(path, "w") as f:
        f.write("# gyro-drift log v1\n# samples: 100\n# round: 1\n# interval_ms: 15\nseq,t_s,yaw_deg\n")
        drift = 0.0
        for start in range(0, n, chunk):
            k = np.arange(start, min(n, start + chunk))
            t = k * tau0
            yaw = 0.003 * t + drift + np.cumsum(rng.normal(0, 1e-4, k.size))
            drift = yaw[-1] - 0.003 * t[-1]
            rows = np.column_stack([k, t, yaw])
            np.savetxt(f, rows, fmt=["%d", "%.6f", "%.6f"], delimiter=",")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--samples", type=int, default=10_000_000)
    ap.add_argument("--what", default="all",
                    choices=["all", "allan", "allan-overwrite", "allantools", "fit_run", "pandas"])
    args = ap.parse_args()
    import gyrodrift
    py = sys.executable
    parts = ["allan", "allan-overwrite", "allantools", "fit_run", "pandas"] if args.what == "all" else [args.what]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        npy = os.path.join(tmp, "rate.npy")
        rate = np.random.default_rng(7).normal(1.1, 0.07, args.samples)
        np.save(npy, rate)
        m = gyrodrift.allan(rate, 0.005)["curve"]["m"]
        del rate
        log = os.path.join(tmp, "run.csv")
        if any(p in parts for p in ("fit_run", "pandas")):
            write_log(log, args.samples)
        for what in parts:
            path = log if what in ("fit_run", "pandas") else npy
            extra = [",".join(str(int(x)) for x in m)] if what == "allantools" else []
            r, err = child(py, what, path, extra)
            rows.append((what, r, err))
    print(f"| what ({args.samples} samples) | seconds | peak extra memory (MiB) | taus / rows |")
    print("|---|---:|---:|---:|")
    for what, r, err in rows:
        if r is None:
            print(f"| {what} | skipped: {err} | | |")
        else:
            print(f"| {what} | {r[0]:.2f} | {r[1]:.0f} | {r[2]} |")


if __name__ == "__main__":
    main()
