#!/usr/bin/env python3
"""Peers of gyro-bench-allan on the same data: allantools.oadev
(data_type='freq', octave and 20-per-decade taus), scipy.stats.linregress and
numpy.polyfit (degree 1) on 10^7 points. Each measurement runs in its own
process so that its peak memory (ru_maxrss) is its own.

  python3 bench/peers_allan.py BUILD/bench/gyro-bench-allan [--samples N] [--what PART]

--what adev-octave|adev-decade|fit|all runs one part only (default all).

Needs allantools (pip install allantools; brings numpy and scipy).
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile

PEER = r"""
import resource, sys, time
import numpy as np
what, path, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
y = np.fromfile(path, dtype='<f8')
tau0 = 0.005
def cpu():
    u = resource.getrusage(resource.RUSAGE_SELF)
    return u.ru_utime + u.ru_stime
c0 = cpu()
if what.startswith('adev'):
    import allantools
    if what == 'adev-octave':
        taus = 'octave'
    else:  # the same m as gyro's 20 per decade, up to (points - 1) / 2
        limit = n // 2
        ms = sorted({int(round(10 ** (k / 20))) for k in range(400) if round(10 ** (k / 20)) <= limit})
        taus = np.array(ms, dtype=float) * tau0
    c0 = cpu()
    t0 = time.perf_counter()
    out = allantools.oadev(y, rate=1 / tau0, data_type='freq', taus=taus)
    dt = time.perf_counter() - t0
    count = len(out[0])
elif what == 'linregress':
    import scipy.stats
    t = np.arange(n) * tau0
    c0 = cpu(); t0 = time.perf_counter(); scipy.stats.linregress(t, y); dt = time.perf_counter() - t0; count = 1
else:
    t = np.arange(n) * tau0
    c0 = cpu(); t0 = time.perf_counter(); np.polyfit(t, y, 1); dt = time.perf_counter() - t0; count = 1
rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
print(f"seconds={dt:.4f} cpu_seconds={cpu() - c0:.4f} taus={count} peak_rss_mib={rss:.1f}")
"""


def run(cmd):
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return out


def parse(line):
    return {k: float(v) for k, v in re.findall(r"(\w+)=([0-9.eE+-]+)", line)}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("bench")
    ap.add_argument("--samples", type=int, default=10_000_000)
    ap.add_argument("--what", choices=["adev-octave", "adev-decade", "fit", "all"], default="all")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        data = os.path.join(tmp, "rate.f64")
        run([a.bench, "--samples", str(a.samples), "--write", data])
        input_mib = a.samples * 8 / 2**20
        print(f"data: {a.samples} rate samples ({input_mib:.1f} MiB), tau0 = 5 ms; peers: {sys.executable}")
        print(f"{'measurement':<20}{'gyro s':>8}{'peer s':>8}{'wall x':>8}{'gyro cpu':>9}{'peer cpu':>9}{'cpu x':>8}"
              f"{'gyro MiB':>9}{'peer MiB':>9}{'gyro/in':>8}")
        rows = [("adev-octave", "adev_octave", "adev-octave", 1),
                ("adev-decade", "adev_20_per_decade", "adev-decade", 1),
                ("fit", "fit", "linregress", 2),
                ("fit", "fit", "polyfit", 2)]
        for what, key, peer, inputs in rows:
            if a.what not in ("all", what):
                continue
            g = [parse(l) for l in run([a.bench, "--data", data, "--what", what]).splitlines() if l.startswith(key)][0]
            p = parse(run([sys.executable, "-c", PEER, peer, data, str(a.samples)]))
            label = what if peer.startswith("adev") else f"fit vs {peer}"
            print(f"{label:<20}{g['seconds']:>8.3f}{p['seconds']:>8.3f}{p['seconds'] / g['seconds']:>7.1f}x"
                  f"{g['cpu_seconds']:>9.3f}{p['cpu_seconds']:>9.3f}{p['cpu_seconds'] / g['cpu_seconds']:>7.1f}x"
                  f"{g['peak_rss_mib']:>9.1f}{p['peak_rss_mib']:>9.1f}{g['peak_rss_mib'] / (inputs * input_mib):>8.2f}")
        print("wall x / cpu x: the peer's time over gyro's (wall clock; CPU time, steadier on a shared machine);"
              " gyro/in: gyro's peak resident memory over its input's size (the fit's input is t and y)")


if __name__ == "__main__":
    main()
