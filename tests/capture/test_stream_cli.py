#!/usr/bin/python3
"""`gyro-capture stream` against the virtual rig (the real firmware in simavr,
unpaced: about 4x real time).

1. 30 s of the raw rate stream at 5 ms: a complete file with every slot, the
   metadata, no lost slot, and `gyro-report allan` on it finds the rig's
   angle random walk (0.005 deg/s/sqrt(Hz), DLPF 98 Hz, as read every 5 ms:
   times 1.141) within 15 %.
2. SIGTERM in the middle: exit 3, the .partial keeps every row received, no
   final file; a second recording into the same --out is refused (nothing is
   overwritten).
2b. FILE made by another process during the recording: exit 1, that file
   kept as it was, the slots in the .partial; a dangling symlink at FILE is
   refused up front and never followed.
3. The sensor stops answering (the rig's i2c-off): exit 1 naming the sensor
   fault, the .partial kept.
4. Bad options: an interval out of range is a command-line error (2).
"""
import json
import math
import os
import signal
import subprocess
import sys
import tempfile

from captest import Rig, check, finish, read_log, rig_args


def stream_cmd(exe, rig, tmp, out, *args):
    return [exe, "stream", "--port", rig.link, "--out", os.path.join(tmp, out), "--lock-dir", tmp,
            "--progress-s", "0.5", *args]


def start_and_wait_for_progress(cmd):
    """Starts the recording and returns it once it has printed a progress line."""
    p = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    seen = []
    for line in p.stderr:
        seen.append(line)
        if "stream: " in line:
            break
    return p, seen


def main():
    a = rig_args()
    with tempfile.TemporaryDirectory() as tmp:
        rig = Rig(a.rig, tmp, "rig", "--speed", "0", "--seed", "5")
        try:
            # 1. A complete recording.
            p = subprocess.run(stream_cmd(a.capture, rig, tmp, "still.csv", "--seconds", "30"),
                               stdin=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, timeout=120)
            check(p.returncode == 0, f"a 30 s recording completes (rc {p.returncode}: {p.stderr[-400:]})")
            path = os.path.join(tmp, "still.csv")
            check(os.path.exists(path) and not os.path.exists(path + ".partial"), "renamed from .partial")
            meta, header, rows, _ = read_log(path)
            check(header == ["seq", "t_s", "rate_dps", "raw_lsb"], f"the columns ({header})")
            check(meta.get("interval_us") == "5000" and meta.get("sensitivity_lsb_per_dps") == "131",
                  f"interval and sensitivity in the metadata ({meta})")
            check(meta.get("firmware") == "0.1.0" and meta.get("fs_sel") == "0" and "started_at" in meta,
                  "firmware, fs_sel, started_at in the metadata")
            check(len(rows) == 6000, f"6000 slots of 5 ms ({len(rows)})")
            check([int(r["seq"]) for r in rows] == list(range(len(rows))), "every slot, in order")
            check(all(r["rate_dps"] != "nan" for r in rows), "no slot lost")
            mean = sum(float(r["rate_dps"]) for r in rows) / max(1, len(rows))
            check(abs(mean - 1.122) < 0.03, f"the rig's bias in the raw rate ({mean:.4f} deg/s)")
            check("6000 of 6000 slots" in p.stderr and "0 lost" in p.stderr, "the summary line")
            if a.report:
                r = subprocess.run([a.report, "allan", path, "--json", "-"], stdout=subprocess.PIPE,
                                   stderr=subprocess.PIPE, text=True, timeout=120)
                check(r.returncode == 0, f"gyro-report allan reads it (rc {r.returncode}: {r.stderr[-300:]})")
                if r.returncode == 0:
                    terms = json.loads(r.stdout).get("noise_terms", {})
                    n = terms.get("angle_random_walk_dps_per_sqrt_hz")
                    # Read every 5 ms, the 98 Hz filter's noise aliases: the white
                    # level is 0.005 sqrt(x coth x), x = 2 B tau0 (docs/allan.md,
                    # "The sensor's filter"), which allan fits with the filter's shape.
                    x = 2 * 98 * 0.005
                    want = 0.005 * math.sqrt(x / math.tanh(x))
                    check(n is not None and abs(n - want) < 0.15 * want,
                          f"the rig's angle random walk as read every 5 ms, {want:.5f} deg/s/sqrt(Hz) within "
                          f"15 % ({n})")

            # 2. SIGTERM in the middle.
            p, _ = start_and_wait_for_progress(stream_cmd(a.capture, rig, tmp, "cut.csv", "--seconds", "600"))
            p.send_signal(signal.SIGTERM)
            _, err = p.communicate(timeout=30)
            cut = os.path.join(tmp, "cut.csv")
            check(p.returncode == 3, f"SIGTERM: exit 3 ({p.returncode})")
            check(os.path.exists(cut + ".partial") and not os.path.exists(cut), "the .partial is kept, no final file")
            if os.path.exists(cut + ".partial"):
                _, _, rows, _ = read_log(cut + ".partial")
                check(len(rows) > 0 and [int(r["seq"]) for r in rows] == list(range(len(rows))),
                      f"the .partial holds the slots received, in order ({len(rows)})")
            again = subprocess.run(stream_cmd(a.capture, rig, tmp, "cut.csv", "--seconds", "1"),
                                   stdin=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, timeout=30)
            check(again.returncode == 1 and "exists already" in again.stderr,
                  f"a .partial is never overwritten (rc {again.returncode}: {again.stderr.strip()})")

            # 2b. Another process makes FILE while we record: never replaced.
            raced = os.path.join(tmp, "raced.csv")
            p, _ = start_and_wait_for_progress(stream_cmd(a.capture, rig, tmp, "raced.csv", "--seconds", "20"))
            with open(raced, "w") as f:
                f.write("precious\n")
            _, err = p.communicate(timeout=60)
            with open(raced) as f:
                kept = f.read()
            check(p.returncode == 1 and "exists already" in err,
                  f"FILE made during the recording: exit 1 naming it (rc {p.returncode}: {err.strip()[-300:]})")
            check(kept == "precious\n", "the other process's FILE is kept as it was")
            if os.path.exists(raced + ".partial"):
                _, _, rows, complete = read_log(raced + ".partial")
                check(complete and len(rows) == 4000, f"the recording stays in the .partial ({len(rows)} slots)")
            else:
                check(False, "the recording stays in the .partial")
            link = os.path.join(tmp, "link.csv")
            os.symlink(os.path.join(tmp, "elsewhere.csv"), link)
            p = subprocess.run(stream_cmd(a.capture, rig, tmp, "link.csv", "--seconds", "1"),
                               stdin=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, timeout=30)
            check(p.returncode == 1 and "exists already" in p.stderr and os.path.islink(link)
                  and not os.path.exists(os.path.join(tmp, "elsewhere.csv")),
                  f"a dangling symlink at FILE is refused, not followed (rc {p.returncode}: {p.stderr.strip()})")

            # 3. The sensor stops answering.
            p, _ = start_and_wait_for_progress(stream_cmd(a.capture, rig, tmp, "fault.csv", "--seconds", "600"))
            rig.fault("i2c-off")
            _, err = p.communicate(timeout=30)
            rig.fault("i2c-on")
            check(p.returncode == 1, f"a sensor fault fails the recording (rc {p.returncode})")
            check("sensor fault" in err, f"the message names the sensor fault ({err.strip()[-300:]})")
            check(os.path.exists(os.path.join(tmp, "fault.csv.partial")), "its .partial is kept")
        finally:
            rig.stop()

        # 4. Bad options.
        bad = subprocess.run([a.capture, "stream", "--port", "/nonexistent", "--out", os.path.join(tmp, "x.csv"),
                              "--stream-interval-us", "999"], stdin=subprocess.DEVNULL, stderr=subprocess.PIPE,
                             text=True, timeout=30)
        check(bad.returncode == 2 and "--stream-interval-us" in bad.stderr,
              f"an interval out of range is refused (rc {bad.returncode}: {bad.stderr.strip()})")
        # 5. A port path with terminal controls, for a campaign and a stream:
        # the message shows it escaped, never raw.
        for cmd in ([a.capture, "--daemon", "--out", os.path.join(tmp, "esc")],
                    [a.capture, "stream", "--out", os.path.join(tmp, "esc.csv")]):
            r = subprocess.run(cmd + ["--port", "/nonexistent/\x1b[2Jtty"], stdin=subprocess.DEVNULL,
                               stderr=subprocess.PIPE, text=True, timeout=30)
            check(r.returncode != 0 and "\x1b" not in r.stderr and "/nonexistent/\\x1b[2Jtty" in r.stderr,
                  f"{cmd[1]}: a port path shown escaped (rc {r.returncode}): {r.stderr!r}")
        help_ = subprocess.run([a.capture, "stream", "--help"], stdout=subprocess.PIPE, text=True, timeout=30)
        check(help_.returncode == 0 and "--seconds" in help_.stdout and "gyro-report allan" in help_.stdout,
              "stream --help explains the subcommand")
    return finish("test_stream_cli")


if __name__ == "__main__":
    sys.exit(main())
