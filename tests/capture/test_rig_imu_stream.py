#!/usr/bin/python3
"""`gyro-capture stream --channels` (the firmware's IMU stream, command M)
against the virtual rig (the real firmware in simavr).

1. Every channel at 5 ms on 115200 baud for a few seconds: an IMU stream
   file (docs/formats.md) with one column per channel and its unit, every
   slot, the model's gravity on +Z, its gyro biases and a die temperature.
2. Some channels (`temp,gx`): only those columns, in the fixed order.
3. Every channel at 1 kHz with --stream-baud 500000 for 3 simulated
   seconds: no lost slot, the file's baud is 500000, keep-alive requests
   went out, the rig saw the firmware switch to 500000 and back to 115200
   at the end (so a recording right after at 115200 works at once).
4. Bad --channels and --stream-baud: a command-line error (2) naming them.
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

            # 3. 1 kHz, every channel, at 500000 baud.
            p = subprocess.run(stream_cmd(a.capture, rig, tmp, "fast.csv", "--seconds", "3", "--channels",
                                          "gx,gy,gz,ax,ay,az,temp", "--stream-interval-us", "1000",
                                          "--stream-baud", "500000"),
                               stdin=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, timeout=120)
            check(p.returncode == 0, f"1 kHz at 500000 baud completes (rc {p.returncode}: {p.stderr[-600:]})")
            if p.returncode == 0:
                meta, header, rows, _ = read_log(os.path.join(tmp, "fast.csv"))
                check(header == ["seq", "t_s"] + ALL and meta.get("baud") == "500000"
                      and meta.get("interval_us") == "1000", f"every channel, baud 500000 in the file ({meta})")
                check(len(rows) == 3000 and [int(r["seq"]) for r in rows] == list(range(3000)),
                      f"3000 slots of 1 ms, in order ({len(rows)})")
                check(all(r[c] != "nan" for r in rows for c in ALL), "no slot lost at 1 kHz")
                check("3000 of 3000 slots" in p.stderr and " 0 lost" in p.stderr, "the summary line")
                check("the link is at 500000 baud" in p.stderr and "keep-alive" in p.stderr,
                      "the switch and the keep-alives are reported")
                check(p.stderr.rstrip().split("port at ")[-1].startswith("115200 baud"),
                      "the device acknowledged the switch back, the port followed")
            with open(rig.err.name) as f:
                rig_log = f.read()
            check("uart 500000 baud" in rig_log, "the firmware switched to 500000")
            check(rig_log.rstrip().split("gyro-rig: uart ")[-1].startswith("117647 baud"),
                  "and back to 115200 at the end")
            p = subprocess.run(stream_cmd(a.capture, rig, tmp, "after.csv", "--seconds", "0.5"),
                               stdin=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, timeout=60)
            check(p.returncode == 0, f"a recording at 115200 right after works (rc {p.returncode}: {p.stderr[-300:]})")
        finally:
            rig.stop()

        # 4. Bad options.
        for args, word in ((["--stream-baud", "250000"], "--stream-baud"),
                           (["--stream-baud", "500000", "--baud", "57600"], "--baud must be 115200")):
            p = subprocess.run([a.capture, "stream", "--port", "/nonexistent", "--out", os.path.join(tmp, "x.csv"),
                                *args], stdin=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, timeout=30)
            check(p.returncode == 2 and word in p.stderr,
                  f"{' '.join(args)} is refused naming '{word}' (rc {p.returncode}: {p.stderr.strip()})")
        for bad, word in (("gz,wz", "wz"), ("gz,gz", "twice"), ("", "empty")):
            p = subprocess.run([a.capture, "stream", "--port", "/nonexistent", "--out", os.path.join(tmp, "x.csv"),
                                "--channels", bad], stdin=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                               timeout=30)
            check(p.returncode == 2 and "--channels" in p.stderr and word in p.stderr,
                  f"--channels '{bad}' is refused naming '{word}' (rc {p.returncode}: {p.stderr.strip()})")
        h = subprocess.run([a.capture, "stream", "--help"], stdout=subprocess.PIPE, text=True, timeout=30)
        check(h.returncode == 0 and "--channels" in h.stdout and "gx,gy,gz,ax,ay,az,temp" in h.stdout,
              "stream --help explains --channels")
        check("--stream-baud" in h.stdout and "500000" in h.stdout, "stream --help explains --stream-baud")
    return finish("test_rig_imu_stream")


if __name__ == "__main__":
    sys.exit(main())
