#!/usr/bin/python3
"""`gyro-capture stream` at 1, 2 and 5 ms on the virtual rig, then
`gyro-report allan` with its default options (docs/allan.md, "The sensor's
filter").

The rig's sensor (docs/rig.md): white rate noise 0.005 deg/s/sqrt(Hz) behind
the firmware's DLPF_CFG 2 (98 Hz), a Gauss-Markov bias of sd 0.004 deg/s.
For each interval, 30 simulated seconds:
- the file's header states the filter ('# dlpf_cfg: 2',
  '# dlpf_bandwidth_hz: 98') and allan takes it from there;
- the fit takes every tau, the white term with the filter's shape below
  9.47/98 s (it says how many taus lie there), and its terms are not marked
  unreliable;
- the angle random walk is the model's white level as the stream samples it
  (0.005 sqrt(x coth x), x = 2 B tau0: 1.006, 1.025 and 1.141 times 0.005),
  within 5 % at each interval;
- the bias instability is not the filtered floor: not resolved, or within a
  factor of 2 of the model's 0.004 deg/s.
"""
import json
import math
import os
import subprocess
import sys
import tempfile

from captest import Rig, check, finish, read_log, rig_args

N = 0.005
B_MODEL = 0.004


def white_level(bandwidth_hz, tau0_s):
    x = 2 * bandwidth_hz * tau0_s
    return N * math.sqrt(x / math.tanh(x))


def main():
    a = rig_args()
    if not a.report:
        print("test_rig_stream_allan: --report is required")
        return 1
    with tempfile.TemporaryDirectory() as tmp:
        rig = Rig(a.rig, tmp, "rig", "--speed", "0", "--seed", "5")
        try:
            for interval_us, tol in ((1000, 0.05), (2000, 0.05), (5000, 0.05)):
                out = os.path.join(tmp, f"s{interval_us}.csv")
                p = subprocess.run([a.capture, "stream", "--port", rig.link, "--out", out, "--lock-dir", tmp,
                                    "--seconds", "30", "--stream-interval-us", str(interval_us)],
                                   stdin=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, timeout=400)
                what = f"{interval_us} us"
                check(p.returncode == 0, f"{what}: the recording completes (rc {p.returncode}: {p.stderr[-400:]})")
                if p.returncode != 0:
                    continue
                meta, _, _, _ = read_log(out)
                check(meta.get("dlpf_cfg") == "2" and meta.get("dlpf_bandwidth_hz") == "98",
                      f"{what}: the header states the filter ({meta})")
                r = subprocess.run([a.report, "allan", out, "--json", "-"], stdout=subprocess.PIPE,
                                   stderr=subprocess.PIPE, text=True, timeout=120)
                check(r.returncode == 0, f"{what}: allan reads it (rc {r.returncode}: {r.stderr[-300:]})")
                if r.returncode != 0:
                    continue
                doc = json.loads(r.stdout)
                fit, terms = doc["fit"], doc["noise_terms"]
                check(fit["filter"] is not None and fit["filter"]["from"] == "the file header, dlpf_cfg 2",
                      f"{what}: the filter from the header ({fit['filter']})")
                check(fit["reliable"] is True and "unreliable" not in r.stderr,
                      f"{what}: marked unreliable ({fit['unreliable_reason']})")
                below = sum(1 for t in doc["curve"]["tau_s"] if t < 9.47 / 98)
                check(fit["taus_below_filter_bend"] == below and fit["filter"]["below_bend"] == "filtered_white_shape"
                      and fit["tau_min_s"] == doc["curve"]["tau_s"][0]
                      and fit["points_used"] == len(doc["curve"]["tau_s"]),
                      f"{what}: {fit['taus_below_filter_bend']} taus below the bend ({below}), fitted "
                      f"{fit['filter']['below_bend']}, the fit from {fit['tau_min_s']} s over {fit['points_used']}")
                n, want = terms["angle_random_walk_dps_per_sqrt_hz"], white_level(98, interval_us / 1e6)
                check(abs(n / want - 1) < tol, f"{what}: ARW {n:.5f} within {tol:.0%} of the model's {want:.5f}")
                b = terms["bias_instability_dps"]
                check(not fit["resolved"]["bias_instability"] or B_MODEL / 2 <= b <= 2 * B_MODEL,
                      f"{what}: bias instability {b:.5f} within a factor of 2 of the model's {B_MODEL}")
        finally:
            rig.stop()
    return finish("test_rig_stream_allan")


if __name__ == "__main__":
    sys.exit(main())
