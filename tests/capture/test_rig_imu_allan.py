#!/usr/bin/python3
"""The whole IMU on the virtual rig (the real firmware in simavr): every
channel at 1 kHz (--stream-baud 500000) for 20 simulated seconds, then
`gyro-report allan --kalibr` on the file.

- no slot lost;
- each gyro axis's angle random walk and each accelerometer axis's noise
  density (velocity random walk) within 10 % of the rig's model settings
  (--noise-density, --accel-noise-density), fitted above the DLPF's time
  (--fit-tau-min 0.02 s; the model has white noise, a slow bias and a random
  walk: --fit arw,rrw);
- the imu.yaml parsed back: each density equal to the worst axis's term in
  the JSON converted by hand (pi/180, g0 = 9.80665 m/s^2), update_rate 1000,
  the rostopic asked for, every random walk > 0 (where 20 s does not
  resolve one: the curve's upper bound, said in the comment).

The random walks themselves need hours: check_imu_accel.py's random_walk
case tests them on a synthetic record of the same sensor model.
"""
import json
import math
import os
import subprocess
import sys
import tempfile

from captest import Rig, check, finish, read_log, rig_args

GYRO_N = 0.005  # deg/s/sqrt(Hz), the rig's --noise-density
ACCEL_N = 2e-3  # g/sqrt(Hz), the rig's --accel-noise-density (not the default 400e-6)
G0 = 9.80665
SECONDS = 20


def yaml_values(path):
    values = {}
    with open(path) as f:
        text = f.read()
    for line in text.splitlines():
        body = line.split("#", 1)[0].strip()
        if body:
            key, value = (s.strip() for s in body.split(": ", 1))
            try:
                values[key] = float(value)
            except ValueError:
                values[key] = value
    return values, text


def main():
    a = rig_args()
    if not a.report:
        print("SKIP test_rig_imu_allan: no gyro-report (--report)")
        return 0
    with tempfile.TemporaryDirectory() as tmp:
        rig = Rig(a.rig, tmp, "rig", "--speed", "0", "--seed", "5", "--noise-density", str(GYRO_N),
                  "--accel-noise-density", str(ACCEL_N))
        out = os.path.join(tmp, "imu.csv")
        try:
            p = subprocess.run([a.capture, "stream", "--port", rig.link, "--out", out, "--lock-dir", tmp,
                                "--progress-s", "0", "--seconds", str(SECONDS), "--channels",
                                "gx,gy,gz,ax,ay,az,temp", "--stream-interval-us", "1000", "--stream-baud",
                                "500000"], stdin=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                               timeout=200)
        finally:
            rig.stop()
        check(p.returncode == 0, f"{SECONDS} s at 1 kHz completes (rc {p.returncode}: {p.stderr[-600:]})")
        if p.returncode != 0:
            return finish("test_rig_imu_allan")
        _, header, rows, _ = read_log(out)
        check(len(rows) == SECONDS * 1000 and all(r["ax_g"] != "nan" for r in rows),
              f"{SECONDS * 1000} slots, none lost ({len(rows)})")

        yaml_path = os.path.join(tmp, "imu.yaml")
        r = subprocess.run([a.report, "allan", out, "--fit", "arw,rrw", "--fit-tau-min", "0.02", "--json", "-",
                            "-q", "--kalibr", yaml_path, "--kalibr-rostopic", "/rig/imu"],
                           stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=120)
        check(r.returncode == 0, f"allan --kalibr (rc {r.returncode}: {r.stderr[-600:]})")
        if r.returncode != 0:
            return finish("test_rig_imu_allan")
        doc = json.loads(r.stdout)
        cols = doc["columns"]
        for axis in ("gx_dps", "gy_dps", "gz_dps"):
            n = cols[axis]["noise_terms"]["angle_random_walk_dps_per_sqrt_hz"]
            check(abs(n / GYRO_N - 1) <= 0.10, f"{axis}: angle random walk {n:.5g} within 10 % of {GYRO_N}")
        for axis in ("ax_g", "ay_g", "az_g"):
            n = cols[axis]["noise_terms"]["velocity_random_walk_g_per_sqrt_hz"]
            check(abs(n / ACCEL_N - 1) <= 0.10, f"{axis}: noise density {n:.5g} g/sqrt(Hz) within 10 % of {ACCEL_N}")
            ug = cols[axis]["noise_terms"]["velocity_random_walk_ug_per_sqrt_hz"]
            check(abs(ug - n * 1e6) <= 1e-9 * ug, f"{axis}: {ug} ug/sqrt(Hz) is {n} g/sqrt(Hz) * 1e6")
        values, text = yaml_values(yaml_path)
        worst_g = max(cols[x]["noise_terms"]["angle_random_walk_dps_per_sqrt_hz"] for x in ("gx_dps", "gy_dps", "gz_dps"))
        worst_a = max(cols[x]["noise_terms"]["velocity_random_walk_g_per_sqrt_hz"] for x in ("ax_g", "ay_g", "az_g"))
        for key, want in (("gyroscope_noise_density", worst_g * math.pi / 180.0),
                          ("accelerometer_noise_density", worst_a * G0)):
            got = values.get(key)
            check(got is not None and abs(got - want) <= 1e-9 * want, f"imu.yaml {key} {got}, by hand {want}")
        check(abs(values.get("update_rate", 0) - 1000.0) < 1e-6, f"update_rate {values.get('update_rate')}")
        check(values.get("rostopic") == "/rig/imu", f"rostopic {values.get('rostopic')}")
        for key in ("gyroscope_random_walk", "accelerometer_random_walk"):
            check(values.get(key, 0) > 0, f"imu.yaml {key} = {values.get(key)}: never a silent 0")
        for key, axes in (("gyroscope_random_walk", ("gx_dps", "gy_dps", "gz_dps")),
                          ("accelerometer_random_walk", ("ax_g", "ay_g", "az_g"))):
            line = next(li for li in text.splitlines() if li.startswith(f"#   {key}: "))
            for x in axes:
                if not cols[x]["fit"]["resolved"]["rate_random_walk"]:
                    said = line.split("not resolved by the fit on ", 1)
                    check(len(said) == 2 and x in said[1], f"{key}: {x}'s upper bound is not said: {line!r}")
    return finish("test_rig_imu_allan")


if __name__ == "__main__":
    sys.exit(main())
