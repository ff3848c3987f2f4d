#!/usr/bin/python3
"""`gyro-capture stream --channels` (the firmware's IMU stream, command M)
against the virtual rig (the real firmware in simavr).

1. Every channel at 5 ms on 115200 baud for a few seconds: an IMU stream
   file (docs/formats.md) with one column per channel and its unit, every
   slot, the model's gravity on +Z, its gyro biases and a die temperature.
2. Some channels (`temp,gx`): only those columns, in the fixed order.
3. Bad --channels: a command-line error (2) naming the item.
"""
import os
import subprocess
import sys
import tempfile

from captest import Rig, check, finish, read_log, rig_args

ALL = ["gx_dps", "gy_dps", "gz_dps", "ax_g", "ay_g", "az_g", "temp_c"]


def stream_cmd(exe, rig, tmp, out, *args):
    return [exe, "stream", "--port", rig.link, "--out", os.path.join(tmp, out), "--lock-dir", tmp,
            "--progress-s", "0", *args]


def mean(rows, col):
    return sum(float(r[col]) for r in rows) / max(1, len(rows))


def main():
    a = rig_args()
    with tempfile.TemporaryDirectory() as tmp:
        rig = Rig(a.rig, tmp, "rig", "--speed", "0", "--seed", "5")
        try:
            # 1. Every channel.
            p = subprocess.run(stream_cmd(a.capture, rig, tmp, "imu.csv", "--seconds", "4", "--channels",
                                          "gx,gy,gz,ax,ay,az,temp"),
                               stdin=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, timeout=120)
            check(p.returncode == 0, f"a 4 s IMU recording completes (rc {p.returncode}: {p.stderr[-400:]})")
            path = os.path.join(tmp, "imu.csv")
            if os.path.exists(path):
                with open(path) as f:
                    first = f.readline()
                check(first == "# gyro-drift imu stream v1\n", f"the IMU stream's magic line ({first!r})")
                meta, header, rows, complete = read_log(path)
                check(complete and header == ["seq", "t_s"] + ALL, f"one column per channel ({header})")
                check(meta.get("channels") == "gx,gy,gz,ax,ay,az,temp" and meta.get("interval_us") == "5000"
                      and meta.get("sensitivity_lsb_per_dps") == "131"
                      and meta.get("sensitivity_lsb_per_g") == "16384" and meta.get("baud") == "115200",
                      f"channels, interval, scales, baud in the metadata ({meta})")
                check(len(rows) == 800 and [int(r["seq"]) for r in rows] == list(range(800)),
                      f"800 slots of 5 ms, every one, in order ({len(rows)})")
                check(all(r[c] != "nan" for r in rows for c in ALL), "no slot lost")
                # The model (docs/rig.md): gravity on +Z, gyro biases X +4.535,
                # Y +0.047, Z +1.122 deg/s, a die near the ambient 25.3 C.
                for col, want, tol in (("ax_g", 0, 0.01), ("ay_g", 0, 0.01), ("az_g", 1, 0.01),
                                       ("gx_dps", 4.535, 0.03), ("gy_dps", 0.047, 0.03),
                                       ("gz_dps", 1.122, 0.03), ("temp_c", 25.3, 3)):
                    m = mean(rows, col)
                    check(abs(m - want) < tol, f"{col}: the model's {want} within {tol} ({m:.4f})")
            else:
                check(False, "the IMU file is there")

            # 2. Some channels: their columns only, in the fixed order.
            p = subprocess.run(stream_cmd(a.capture, rig, tmp, "some.csv", "--seconds", "1", "--channels",
                                          "temp,gx", "--stream-interval-us", "2000"),
                               stdin=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, timeout=60)
            check(p.returncode == 0, f"temp,gx completes (rc {p.returncode}: {p.stderr[-300:]})")
            if p.returncode == 0:
                meta, header, rows, _ = read_log(os.path.join(tmp, "some.csv"))
                check(header == ["seq", "t_s", "gx_dps", "temp_c"] and meta.get("channels") == "gx,temp",
                      f"the chosen columns in the fixed order ({header}, {meta.get('channels')})")
                check(len(rows) == 500 and all(r["gx_dps"] != "nan" for r in rows), f"500 slots ({len(rows)})")
        finally:
            rig.stop()

        # 3. Bad channel lists.
        for bad, word in (("gz,wz", "wz"), ("gz,gz", "twice"), ("", "empty")):
            p = subprocess.run([a.capture, "stream", "--port", "/nonexistent", "--out", os.path.join(tmp, "x.csv"),
                                "--channels", bad], stdin=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                               timeout=30)
            check(p.returncode == 2 and "--channels" in p.stderr and word in p.stderr,
                  f"--channels '{bad}' is refused naming '{word}' (rc {p.returncode}: {p.stderr.strip()})")
        h = subprocess.run([a.capture, "stream", "--help"], stdout=subprocess.PIPE, text=True, timeout=30)
        check(h.returncode == 0 and "--channels" in h.stdout and "gx,gy,gz,ax,ay,az,temp" in h.stdout,
              "stream --help explains --channels")
    return finish("test_rig_imu_stream")


if __name__ == "__main__":
    sys.exit(main())
