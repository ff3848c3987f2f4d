#!/usr/bin/env python3
"""Writes a rate stream (docs/formats.md: `seq,t_s,rate_dps,raw_lsb`) of a
still gyro for the whole-program benchmarks of `gyro-report allan`
(bench/allan.md): white noise of sigma 40 LSB around a bias of 150 LSB at
131 LSB/(deg/s), one slot every 5 ms, the lost slots `nan` (every
--lost-every-th slot; 0: none), as gyro::RateLogWriter writes it.

    python3 bench/make_rate_stream.py OUT.csv [--rows 10000000] [--seed 1]
"""
import argparse
import random

ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
ap.add_argument("out")
ap.add_argument("--rows", type=int, default=10_000_000)
ap.add_argument("--seed", type=int, default=1)
ap.add_argument("--lost-every", type=int, default=100_000)
a = ap.parse_args()
rng = random.Random(a.seed)
interval_us, lsb = 5000, 131.0
with open(a.out, "w", buffering=1 << 20) as f:
    f.write("# gyro-drift rate stream v1\n# interval_us: 5000\n# sensitivity_lsb_per_dps: 131\n")
    f.write("seq,t_s,rate_dps,raw_lsb\n")
    chunk = []
    for k in range(a.rows):
        t = f"{k * interval_us // 1_000_000}.{k * interval_us % 1_000_000:06d}"
        if a.lost_every and k % a.lost_every == a.lost_every - 1:
            chunk.append(f"{k},{t},nan,nan\n")
        else:
            raw = max(-32768, min(32767, round(rng.gauss(150.0, 40.0))))
            chunk.append(f"{k},{t},{raw / lsb:.6f},{raw}\n")
        if len(chunk) == 65536:
            f.write("".join(chunk))
            chunk.clear()
    f.write("".join(chunk))
