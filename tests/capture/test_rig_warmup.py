#!/usr/bin/python3
"""A warm-up on the virtual rig, recorded as an IMU stream and analysed by
gyro-report (docs/temperature.md).

The rig's die starts at 45 C and cools towards the ambient 25.3 C with a
3 s time constant (--temp-start, --temp-tau: a minutes-long warm-up sped
up so the record stays short), and the gyro's bias moves by 0.03 deg/s per
deg C on every axis (--temp-coeff). gyro-capture records gx,gy,gz,temp for
15 simulated seconds (the rig runs unpaced, so the record starts a moment
after power-on, how long depends on the machine: the checks take the
record's own first temperature); then:

1. `gyro-report temp` recovers the rig's coefficient on each axis within
   10 %, over a range of several deg C, with an R^2 near 1.
2. `gyro-report recommend --warmup` waits tau ln(|T0 - ambient| / tol)
   after the record's first row (T0 its first temperature, tau and the
   ambient the rig's): the die is then within the tolerance for good; a
   bias tolerance of 0.015 deg/s is that 0.5 C at the rig's coefficient.
"""
import json
import math
import os
import subprocess
import sys
import tempfile

from captest import Rig, check, finish, read_log, rig_args

COEFF = 0.03  # deg/s per deg C, the rig's --temp-coeff
T_START, T_AMBIENT, TAU_S = 45.0, 25.3, 3.0
SECONDS = 15


def main():
    a = rig_args()
    if not a.report:
        print("SKIP: gyro-report is not built")
        return 0
    with tempfile.TemporaryDirectory() as tmp:
        rig = Rig(a.rig, tmp, "rig", "--speed", "0", "--seed", "11", "--temp-start", str(T_START), "--temp-ambient",
                  str(T_AMBIENT), "--temp-tau", str(TAU_S), "--temp-coeff", str(COEFF))
        out = os.path.join(tmp, "warmup.csv")
        try:
            p = subprocess.run([a.capture, "stream", "--port", rig.link, "--out", out, "--lock-dir", tmp,
                                "--progress-s", "0", "--seconds", str(SECONDS), "--channels", "gx,gy,gz,temp",
                                "--stream-interval-us", "10000"],
                               stdin=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, timeout=240)
        finally:
            rig.stop()
        check(p.returncode == 0, f"a {SECONDS} s warm-up record completes (rc {p.returncode}: {p.stderr[-400:]})")
        if p.returncode != 0:
            return finish("test_rig_warmup")
        _, header, rows, complete = read_log(out)
        check(complete and header == ["seq", "t_s", "gx_dps", "gy_dps", "gz_dps", "temp_c"],
              f"the IMU stream's columns ({header})")
        t0 = float(rows[0]["temp_c"])
        check(T_AMBIENT + 5 < t0 <= T_START, f"the record starts while the die is still warm ({t0:.2f} C)")

        # 1. The coefficient.
        r = subprocess.run([a.report, "temp", out, "--bin-s", "0.5", "--json", "-"], capture_output=True, text=True,
                           timeout=60)
        check(r.returncode == 0, f"gyro-report temp (rc {r.returncode}: {r.stderr})")
        if r.returncode == 0:
            (entry,) = json.loads(r.stdout)["files"]
            check([x["axis"] for x in entry["axes"]] == ["gx_dps", "gy_dps", "gz_dps"], "three axes")
            for x in entry["axes"]:
                k = x["coefficient_dps_per_c"]
                check(x["resolved"] and abs(k - COEFF) < 0.1 * COEFF,
                      f"{x['axis']}: k {k} is the rig's {COEFF} within 10 %")
                check(x["temp_range_c"] > 4.5 and x["r2"] > 0.95,
                      f"{x['axis']}: range {x['temp_range_c']:.2f} C, R^2 {x['r2']:.4f}")

        # 2. The wait after power-on.
        r = subprocess.run([a.report, "recommend", "--warmup", out, "--warmup-bin-s", "0.25", "--json", "-"],
                           capture_output=True, text=True, timeout=60)
        check(r.returncode == 0, f"gyro-report recommend --warmup (rc {r.returncode}: {r.stderr})")
        if r.returncode == 0:
            w = json.loads(r.stdout)["warm_up"]
            want = TAU_S * math.log((t0 - T_AMBIENT) / 0.5)
            check(abs(w["wait_s"] - want) < 0.3, f"wait {w['wait_s']:.3f} s is tau ln(|T0 - ambient| / 0.5) = "
                                                 f"{want:.3f} s within 0.3 s")
            check(abs(w["tau_s"] - TAU_S) < 0.1 and abs(w["final_temp_c"] - T_AMBIENT) < 0.05 and w["within_record"],
                  f"the rig's curve: tau {w['tau_s']:.3f} s, final {w['final_temp_c']:.3f} C, within the record")
            # From that wait on, every recorded temperature is within the tolerance.
            # A bias tolerance of 0.015 deg/s over the rig's 0.03 deg/s per deg C is 0.5 C: the same wait.
            r = subprocess.run([a.report, "recommend", "--warmup", out, "--warmup-bin-s", "0.25",
                                "--warmup-bias-tolerance-dps", "0.015", "--json", "-"],
                               capture_output=True, text=True, timeout=60)
            wb = json.loads(r.stdout)["warm_up"] if r.returncode == 0 else {}
            check(r.returncode == 0 and abs(wb["tolerance_c"] - 0.5) < 0.05 and abs(wb["wait_s"] - want) < 0.4,
                  f"--warmup-bias-tolerance-dps 0.015: 0.5 C and the same wait (rc {r.returncode}: {wb or r.stderr})")
            late = [float(x["temp_c"]) for x in rows if x["temp_c"] != "nan" and float(x["t_s"]) >= w["wait_s"]]
            # (at the wait itself it is 0.5 C off: one TEMP_OUT LSB, 1/340 C, of slack)
            worst = max((abs(v - w["final_temp_c"]) for v in late), default=99.0)
            check(worst <= 0.5 + 1 / 340 + 1e-6,
                  f"after the wait the die stays within 0.5 C ({len(late)} rows, at most {worst:.4f} C off)")
    return finish("test_rig_warmup")


if __name__ == "__main__":
    sys.exit(main())
