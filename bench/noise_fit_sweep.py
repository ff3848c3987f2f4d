#!/usr/bin/python3
"""The bias instability, rate random walk and Gauss-Markov bias that
`gyro-report allan` fits to the rig's sensor model, by default and with the
IEEE 952 terms alone (docs/allan.md, section 3). Write-up:
bench/noise_fit.md.

For each run: tests/report's make_recording writes the default model
(white 0.005 deg/s/sqrt(Hz), a Gauss-Markov bias of sd 0.004 deg/s over
30 s, K 5e-5) behind a DLPF setting, with a '# dlpf_cfg' line; allan --json
reads it as a user would; the Python module then refits allan's curve with
the IEEE terms alone and with every term (the default). Prints one line per
run ('-' where not resolved) and the ranges per group.

Usage: bench/noise_fit_sweep.py [BUILD_DIR] [--long]
  BUILD_DIR  default build/dev (needs report_make_recording, gyro-report
             and the Python module)
  --long     also 30 min and 1 h records (about 30 runs more)
"""
import concurrent.futures as cf
import json
import os
import subprocess
import sys
import tempfile

args = [a for a in sys.argv[1:] if not a.startswith("--")]
build = os.path.abspath(args[0] if args else "build/dev")
sys.path.insert(0, os.path.join(build, "python"))
import gyrodrift  # noqa: E402

MAKE = os.path.join(build, "tests/report/report_make_recording")
REPORT = os.path.join(build, "apps/gyro-report/gyro-report")
TMP = tempfile.mkdtemp(prefix="noise-fit-sweep.")


def curve(cfg, tau0, seconds, seed):
    """allan --json of one model recording."""
    p = os.path.join(TMP, f"r_{cfg}_{tau0}_{seconds}_{seed}.csv")
    subprocess.run([MAKE, "--out", p, "--shape", "regular", "--columns", "gz", "--rate", str(1 / tau0),
                    "--seconds", str(seconds), "--dlpf", str(cfg), "--seed", str(seed)], check=True,
                   capture_output=True)
    with open(p) as f:
        body = f.read()
    with open(p, "w") as f:
        f.write(f"# dlpf_cfg: {cfg}\n" + body)
    r = subprocess.run([REPORT, "allan", p, "--time-column", "t", "--rate-column", "gz", "--json", "-", "-q"],
                       check=True, capture_output=True, text=True)
    os.unlink(p)
    return json.loads(r.stdout)


IEEE = ["quantization", "angle_random_walk", "bias_instability", "rate_random_walk", "rate_ramp"]


def terms(doc, gauss_markov):
    """B, K, and the Gauss-Markov sd and T (None where not resolved) of the
    default fit, or of the IEEE terms alone."""
    flt = doc["fit"]["filter"]
    t = gyrodrift.noise_terms(doc["curve"], bandwidth_hz=flt["bandwidth_hz"] if flt else 0.0,
                              tau0_s=doc["tau0_s"], fit=IEEE + ["gauss_markov"] if gauss_markov else IEEE)
    r, v = t["fit"]["resolved"], t["noise_terms"]
    gm = r["gauss_markov"]
    return (v["bias_instability_dps"] if r["bias_instability"] else None,
            v["rate_random_walk_dps_per_sqrt_s"] if r["rate_random_walk"] else None,
            v["gauss_markov_sd_dps"] if gm else None, v["gauss_markov_tau_s"] if gm else None)


def recorded(job):
    return job, curve(*job)


jobs = [(c, 0.001, s, seed) for c in range(8) for s in (30, 120, 600) for seed in (3, 7, 11)]
jobs += [(2, t0, s, seed) for t0 in (0.002, 0.005) for s in (30, 120, 600) for seed in (3, 7, 11)]
if "--long" in sys.argv:
    jobs += [(c, 0.001, s, seed) for c in (1, 2, 3, 4, 6) for s in (1800, 3600) for seed in (21, 22)]
    jobs += [(c, 0.001, 3600, 5) for c in (0, 2, 5, 7)]
    jobs += [(2, 0.005, 3600, 23), (2, 0.002, 3600, 24), (7, 0.001, 1800, 25), (0, 0.001, 1800, 26)]


def show(x, f="{:.5f}"):
    return "   -   " if x is None else f.format(x)


groups = {}
print("DLPF_CFG tau0_s seconds seed | IEEE terms: B, K | default: B, K, Gauss-Markov sd, T")
# The recordings and allan on two threads; the refits on this one (the
# module's calls hold the interpreter's lock).
with cf.ThreadPoolExecutor(2) as ex:
    for (cfg, tau0, s, seed), doc in ex.map(recorded, jobs):
        ieee, full = terms(doc, False), terms(doc, True)
        print(f"{cfg} {tau0:5} {s:>4} {seed:>2} | {show(ieee[0])} {show(ieee[1])} | {show(full[0])} "
              f"{show(full[1])} {show(full[2])} {show(full[3], '{:.1f}')}", flush=True)
        g = groups.setdefault((cfg, s), {"b_ieee": [], "k_ieee": [], "b": [], "k": [], "sd": [], "t": [],
                                         "runs": 0})
        g["runs"] += 1
        for key, x in zip(("b_ieee", "k_ieee", "b", "k", "sd", "t"), ieee[:2] + full):
            if x is not None:
                g[key].append(x)
print("\nDLPF_CFG seconds runs | IEEE terms: B resolved (range), K (range) | default: B, K, sd, T")
for (cfg, s), g in sorted(groups.items(), key=lambda kv: (kv[0][1], kv[0][0])):
    def rng(v, f="{:.5f}"):
        return f"{len(v)} ({f.format(min(v))}-{f.format(max(v))})" if v else "0"
    print(f"{cfg} {s:>4} {g['runs']} | {rng(g['b_ieee'])} {rng(g['k_ieee'], '{:.1e}')} | {rng(g['b'])} "
          f"{rng(g['k'], '{:.1e}')} {rng(g['sd'])} {rng(g['t'], '{:.0f}')}")
os.rmdir(TMP)
