#!/usr/bin/env python3
"""Process-level tests of `gyro-report temp` and `gyro-report recommend
--warmup` (docs/temperature.md) on IMU stream files written here (the
format of docs/formats.md, "The IMU stream"): a die cooling along a known
exponential, each gyro axis's rate = bias + k * T + seeded white noise with
a k of its own, a few lost slots (nan rows).

Cases: the coefficient per axis recovered (text and JSON) with R^2 and the
range; a die that barely moves gives no number but a warning; the wait of
recommend --warmup against tau ln(|A| / tol) computed here, alone and beside
the noise answer; the errors (no temp_c column, no gyro column, a rate
stream, a record too short for its bins) naming the file and what to do.

Usage: check_temperature.py --exe PATH/gyro-report CASE
"""
import json
import math
import os
import random
import sys

import reporttest as rt
from reporttest import check

HEAD = ("# gyro-drift imu stream v1\n# interval_us: {us}\n# channels: {ch}\n# sensitivity_lsb_per_dps: 131\n"
        "# sensitivity_lsb_per_g: 16384\n# temp_lsb_per_c: 340\n# temp_offset_c: 36.53\n")
COEFF = {"gx_dps": 0.03, "gy_dps": -0.012, "gz_dps": 0.0}  # deg/s per deg C
BIAS = {"gx_dps": 4.5, "gy_dps": 0.05, "gz_dps": 1.1}
TAU_S, T_FINAL, T_START = 8.0, 25.3, 45.0


def path(name):
    return os.path.join(rt.TMP, name)


def write_imu(name, seconds, interval_s=0.005, temp=lambda t: T_FINAL + (T_START - T_FINAL) * math.exp(-t / TAU_S),
              columns=("gx_dps", "gy_dps", "gz_dps", "temp_c"), noise=0.07, seed=5, lost=(100, 1001, 2500)):
    rng = random.Random(seed)
    ch = ",".join(c.split("_")[0] for c in columns)
    rows = int(round(seconds / interval_s))
    with open(path(name), "w") as f:
        f.write(HEAD.format(us=int(round(interval_s * 1e6)), ch=ch))
        f.write("seq,t_s," + ",".join(columns) + "\n")
        for i in range(rows):
            t = i * interval_s
            if i in lost:
                f.write(f"{i},{t:.6f}," + ",".join("nan" for _ in columns) + "\n")
                continue
            T = round(temp(t) * 340) / 340
            vals = []
            for c in columns:
                if c == "temp_c":
                    vals.append(f"{T:.6f}")
                else:
                    v = BIAS[c] + COEFF[c] * (T - 25.3) + rng.gauss(0.0, noise)
                    vals.append(f"{round(v * 131) / 131:.6f}")
            f.write(f"{i},{t:.6f}," + ",".join(vals) + "\n")
    return path(name)


def run(*args, expect=0):
    p = rt.run(*args)
    check(p.returncode == expect,
          f"gyro-report {' '.join(args)}: exit {p.returncode}, expected {expect}; stderr:\n{p.stderr}")
    return p


def case_coefficient_per_axis():
    f = write_imu("warm.csv", 60.0)
    p = run("temp", f, "--bin-s", "2")
    for axis in COEFF:
        check(axis in p.stdout, f"a row for {axis}:\n{p.stdout}")
    check("k_dps_per_c" in p.stdout and "r2" in p.stdout and "range_c" in p.stdout, f"the table's head:\n{p.stdout}")
    j = json.loads(run("temp", f, "--bin-s", "2", "--json", "-").stdout)
    check(j["bin_s"] == 2 and j["min_range_c"] == 1, f"the options in the JSON ({j['bin_s']}, {j['min_range_c']})")
    (entry,) = j["files"]
    check(entry["file"] == f and entry["rows"] == 12000 and entry["lost_rows"] == 3,
          f"rows and lost rows ({entry['rows']}, {entry['lost_rows']})")
    for a in entry["axes"]:
        k = COEFF[a["axis"]]
        check(a["resolved"] and a["warning"] is None, f"{a['axis']} resolved")
        check(abs(a["coefficient_dps_per_c"] - k) < 0.001,
              f"{a['axis']}: k {a['coefficient_dps_per_c']:.5f} is the file's {k} within 0.001")
        check(abs(a["coefficient_dps_per_c"] - k) < 4 * a["coefficient_se_dps_per_c"] + 1e-4,
              f"{a['axis']}: within 4 se ({a['coefficient_se_dps_per_c']:.2g})")
        if k != 0:
            check(a["r2"] > 0.95, f"{a['axis']}: R^2 {a['r2']:.4f} near 1 with a real dependence")
        else:
            check(a["r2"] < 0.5, f"{a['axis']}: R^2 {a['r2']:.4f} low without one")
        check(a["bins"] == 30 and a["bins_dropped"] == 0, f"{a['axis']}: 30 bins of 2 s ({a['bins']})")
        check(a["temp_max_c"] > 42 and abs(a["temp_min_c"] - 25.3 - 19.7 * math.exp(-59 / TAU_S)) < 0.1
              and abs(a["temp_range_c"] - (a["temp_max_c"] - a["temp_min_c"])) < 1e-9,
              f"{a['axis']}: the bins' range ({a['temp_min_c']}..{a['temp_max_c']})")
    # Two files: each its own table and JSON entry.
    g = write_imu("warm2.csv", 30.0, seed=6)
    j = json.loads(run("temp", f, g, "--bin-s", "2", "--json", "-").stdout)
    check([e["file"] for e in j["files"]] == [f, g], "one entry per file, in order")


def case_small_range_warns_instead_of_a_number():
    f = write_imu("flat.csv", 60.0, temp=lambda t: 30.0 + 0.4 * t / 60.0)
    p = run("temp", f, "--bin-s", "2")
    check("not resolved" in p.stderr and "--min-range-c" in p.stderr and f in p.stderr,
          f"a warning on stderr naming the file and the option:\n{p.stderr}")
    rows = [l for l in p.stdout.splitlines() if l.strip().startswith("gx_dps")]
    check(rows and rows[0].split()[1] == "-" and rows[0].split()[2] == "-", f"no k in the table:\n{p.stdout}")
    j = json.loads(run("temp", f, "--bin-s", "2", "--json", "-").stdout)
    for a in j["files"][0]["axes"]:
        check(not a["resolved"] and a["coefficient_dps_per_c"] is None and a["r2"] is None
              and "not resolved" in a["warning"], f"{a['axis']}: null k and a warning in the JSON")
        check(abs(a["temp_range_c"] - 0.4) < 0.05, f"the range is still given ({a['temp_range_c']})")
    # A smaller minimum fits it.
    j = json.loads(run("temp", f, "--bin-s", "2", "--min-range-c", "0.2", "--json", "-").stdout)
    check(all(a["resolved"] for a in j["files"][0]["axes"]), "--min-range-c 0.2 resolves it")


def case_recommend_warmup_wait():
    f = write_imu("warm.csv", 60.0)
    want = TAU_S * math.log((T_START - T_FINAL) / 0.5)
    j = json.loads(run("recommend", "--warmup", f, "--json", "-").stdout)
    w = j["warm_up"]
    check(list(j) == ["warm_up"], f"--warmup alone: only the warm-up ({list(j)})")
    check(abs(w["wait_s"] - want) < 0.3, f"wait {w['wait_s']:.3f} s is tau ln(|A|/tol) = {want:.3f} s within 0.3")
    check(abs(w["tau_s"] - TAU_S) < 0.1 and abs(w["final_temp_c"] - T_FINAL) < 0.02
          and abs(w["amplitude_c"] - (T_START - T_FINAL)) < 0.2, f"the curve ({w})")
    check(w["within_record"] and w["settling_seen"] and not w["settled_from_start"] and w["tolerance_c"] == 0.5,
          f"flags and tolerance ({w})")
    p = run("recommend", "--warmup", f)
    check("wait after power-on before calibrating:" in p.stdout and "within 0.5 C" in p.stdout,
          f"the text line:\n{p.stdout}")
    # A tighter tolerance: tau ln(5) longer.
    w2 = json.loads(run("recommend", "--warmup", f, "--warmup-tolerance-c", "0.1", "--json", "-").stdout)["warm_up"]
    check(abs(w2["wait_s"] - w["wait_s"] - TAU_S * math.log(5)) < 0.3, f"0.1 C waits tau ln 5 longer ({w2['wait_s']})")
    # A bias tolerance: 0.015 deg/s over gx's k of 0.03 (the largest |k|) is 0.5 C.
    wb = json.loads(run("recommend", "--warmup", f, "--warmup-bias-tolerance-dps", "0.015", "--json", "-").stdout)
    wb = wb["warm_up"]
    check(wb["bias_axis"] == "gx_dps" and abs(wb["bias_coefficient_dps_per_c"] - 0.03) < 0.001
          and abs(wb["tolerance_c"] - 0.5) < 0.02 and abs(wb["wait_s"] - w["wait_s"]) < 0.3,
          f"--warmup-bias-tolerance-dps 0.015: gx's k, 0.5 C, the same wait ({wb})")
    check(w["bias_tolerance_dps"] is None and w["bias_axis"] is None, "null bias keys without it")
    p = run("recommend", "--warmup", f, "--warmup-bias-tolerance-dps", "0.01", "--warmup-tolerance-c", "1", expect=2)
    check("excludes" in p.stderr, f"both tolerances at once are a usage error:\n{p.stderr}")
    # Beside the noise answer.
    j = json.loads(run("recommend", "--max-wait-s", "1", "--mc-runs", "0", "--warmup", f, "--json", "-").stdout)
    check("recommendation" in j and "warm_up" in j and abs(j["warm_up"]["wait_s"] - w["wait_s"]) < 1e-12,
          f"both answers ({list(j)})")
    # A record cut at 15 s of an 8 s warm-up: extrapolated, said so.
    g = write_imu("cut.csv", 15.0)
    p = run("recommend", "--warmup", g)
    check("extrapolated" in p.stdout and "record at least" in p.stdout, f"extrapolated past the end:\n{p.stdout}")
    # A die that does not move: no wait.
    h = write_imu("flat.csv", 20.0, temp=lambda t: 30.0)
    w = json.loads(run("recommend", "--warmup", h, "--json", "-").stdout)["warm_up"]
    check(w["wait_s"] == 0 and w["settled_from_start"], f"settled from the start: 0 s ({w['wait_s']})")
    p = run("recommend", "--warmup", h, "--warmup-bias-tolerance-dps", "0.01", expect=1)
    check(h in p.stderr and "no axis has a resolved temperature coefficient" in p.stderr,
          f"a bias tolerance without a coefficient says so:\n{p.stderr}")
    p = run("recommend", "--max-wait-s", "1", "--warmup-tolerance-c", "0.2", expect=2)
    check("--warmup" in p.stderr, f"a --warmup- option without --warmup is a usage error:\n{p.stderr}")
    # No option at all is a usage error naming --warmup.
    p = run("recommend", expect=2)
    check("--warmup" in p.stderr, f"the usage error names --warmup:\n{p.stderr}")


def case_errors():
    notemp = write_imu("notemp.csv", 5.0, columns=("gx_dps", "gy_dps", "gz_dps"))
    for args in (("temp", notemp), ("recommend", "--warmup", notemp)):
        p = run(*args, expect=1)
        check(notemp in p.stderr and "no temp_c column" in p.stderr and "--channels gx,gy,gz,temp" in p.stderr,
              f"{args[0]}: a file without temp_c names it and the --channels to record:\n{p.stderr}")
    nogyro = write_imu("nogyro.csv", 5.0, columns=("temp_c",))
    p = run("temp", nogyro, expect=1)
    check(nogyro in p.stderr and "no gyro column" in p.stderr, f"no gyro column:\n{p.stderr}")
    rate = path("rate.csv")
    with open(rate, "w") as f:
        f.write("# gyro-drift rate stream v1\n# interval_us: 5000\nseq,t_s,rate_dps,raw_lsb\n0,0.0,1.0,131\n")
    p = run("temp", rate, expect=1)
    check(rate in p.stderr and "a rate stream" in p.stderr and "--channels" in p.stderr, f"a rate stream:\n{p.stderr}")
    short = write_imu("short.csv", 15.0)
    p = run("temp", short, expect=1)  # 10 s bins over 15 s: one full bin
    check(short in p.stderr and "usable bin" in p.stderr and "record longer" in p.stderr,
          f"too short for its bins:\n{p.stderr}")
    tiny = write_imu("tiny.csv", 2.0)
    p = run("recommend", "--warmup", tiny, expect=1)
    check(tiny in p.stderr and "usable bins of 1 s" in p.stderr and "record longer" in p.stderr,
          f"too short for the warm-up:\n{p.stderr}")
    p = run("temp", path("missing.csv"), expect=1)
    check("missing.csv" in p.stderr, f"a missing file is named:\n{p.stderr}")
    p = run("temp", short, "--bin-s", "0", expect=2)
    check("--bin-s" in p.stderr, f"--bin-s 0 is a usage error:\n{p.stderr}")
    h = run("temp", "--help")
    check("--bin-s" in h.stdout and "--min-range-c" in h.stdout and "--json" in h.stdout, "temp --help")
    h = run("recommend", "--help")
    check("--warmup" in h.stdout and "--warmup-tolerance-c" in h.stdout and "--warmup-bin-s" in h.stdout,
          "recommend --help")
    h = run("--help")
    check("temp" in h.stdout and "die temperature" in h.stdout, "the main --help lists temp")


if __name__ == "__main__":
    sys.exit(rt.main(__doc__, globals(), tmp_prefix="gyro_temp_"))
