#!/usr/bin/python3
"""Process-level tests of gyro-capture --replay on the committed fixtures.

Runs the real program, reads the logs it writes with the csv module (an
independent reader), compares the values with the fixtures' truth files and
checks --raw-out, --resume refusal, exit codes.
"""
import argparse
import csv
import filecmp
import os
import subprocess
import sys
import tempfile

from captest import check, finish, read_log, subsequence


def run(capture, *args):
    p = subprocess.run([capture, *args], capture_output=True, text=True, timeout=60)
    return p.returncode, p.stderr


def read_truth(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--capture", required=True)
    ap.add_argument("--make-stream", required=True)
    ap.add_argument("--fixtures", required=True)
    a = ap.parse_args()
    fx = a.fixtures
    with tempfile.TemporaryDirectory() as tmp:
        # 1. Clean paper-frame campaign, our firmware: 4 complete logs.
        out = os.path.join(tmp, "clean")
        raw = os.path.join(tmp, "clean.raw")
        rc, err = run(a.capture, "--replay", f"{fx}/clean_paper.bin", "--out", out, "--samples", "10,100",
                      "--rounds", "2", "--readings", "100", "--frame", "paper", "--raw-out", raw)
        check(rc == 0, f"clean replay exit 0, got {rc}: {err}")
        check(filecmp.cmp(raw, f"{fx}/clean_paper.bin", shallow=False), "--raw-out holds exactly the bytes received")
        truth = read_truth(f"{fx}/clean_paper.truth.csv")
        i = 0
        for n in (10, 100):
            for r in (1, 2):
                path = os.path.join(out, f"n{n}_r{r}.csv")
                check(os.path.exists(path), f"{path} exists")
                if not os.path.exists(path):
                    continue
                meta, header, rows, _ = read_log(path)
                check(meta.get("samples") == str(n) and meta.get("round") == str(r), f"{path}: samples/round")
                check(meta.get("interval_ms") == "15", f"{path}: interval_ms")
                check(meta.get("firmware") == "gyro-drift 1.2.3", f"{path}: firmware")
                check("started_at" in meta and meta["started_at"].endswith("Z"), f"{path}: started_at")
                check(header == ["seq", "t_s", "yaw_deg"], f"{path}: header {header}")
                check(len(rows) == 100, f"{path}: 100 rows, got {len(rows)}")
                for k, row in enumerate(rows):
                    check(int(row["seq"]) == k, f"{path}: seq {k}")
                    check(abs(float(row["t_s"]) - 0.015 * k) < 1e-9, f"{path}: t_s row {k}")
                    check(abs(float(row["yaw_deg"]) - float(truth[i]["yaw_deg"])) < 5.1e-7, f"{path}: yaw row {k}")
                    i += 1
        # 2. The same directory again without --resume: refused, nothing touched.
        rc, err = run(a.capture, "--replay", f"{fx}/clean_paper.bin", "--out", out, "--samples", "10,100",
                      "--rounds", "2", "--readings", "100", "--frame", "paper")
        check(rc == 1 and "exists already" in err, f"second campaign refused (rc {rc}): {err}")
        # ... and with --resume: nothing left to do.
        rc, err = run(a.capture, "--replay", f"{fx}/clean_paper.bin", "--out", out, "--samples", "10,100",
                      "--rounds", "2", "--readings", "100", "--frame", "paper", "--resume")
        check(rc == 0 and "already" in err, f"--resume of a finished campaign (rc {rc}): {err}")

        # 3. Extended frames with garbage and lost bytes: no wrong value, t_dev_s present.
        out = os.path.join(tmp, "noisy")
        rc, err = run(a.capture, "--replay", f"{fx}/extended_noisy.bin", "--out", out, "--samples", "10,100",
                      "--rounds", "1", "--readings", "200")
        check(rc == 3, f"noisy replay ends short (exit 3), got {rc}: {err}")
        check("resyncs" in err, "summary line with resyncs")
        truth = [float(t["yaw_deg"]) for t in read_truth(f"{fx}/extended_noisy.truth.csv")]
        got = []
        for n in (10, 100):
            path = os.path.join(out, f"n{n}_r1.csv")
            if not os.path.exists(path):
                path += ".partial"
            check(os.path.exists(path), f"{path} exists")
            meta, header, rows, _ = read_log(path)
            check(header == ["seq", "t_s", "yaw_deg", "t_dev_s"], f"{path}: header {header}")
            check(meta.get("frame") == "extended", f"{path}: frame extended")
            got += [float(r["yaw_deg"]) for r in rows]
        check(subsequence(got, truth), "noisy extended: every logged value was sent, in order")
        check(len(got) >= 0.9 * len(truth), f"noisy extended: {len(got)} of {len(truth)} recovered")

        # 4. The paper's firmware with another header byte and NaN while calibrating.
        out = os.path.join(tmp, "paperfw")
        rc, err = run(a.capture, "--replay", f"{fx}/paperfw_5b.bin", "--out", out, "--samples", "10", "--rounds",
                      "1", "--readings", "50", "--paper-firmware", "--header-byte", "0x5B")
        check(rc == 0, f"paper firmware replay exit 0, got {rc}: {err}")
        meta, header, rows, _ = read_log(os.path.join(out, "n10_r1.csv"))
        truth = [float(t["yaw_deg"]) for t in read_truth(f"{fx}/paperfw_5b.truth.csv")]
        vals = [float(r["yaw_deg"]) for r in rows]
        check(len(vals) == len(truth) and all(abs(x - y) < 5.1e-7 for x, y in zip(vals, truth)),
              "paper firmware values")
        check(meta.get("header_byte") == "0x5B", "header_byte metadata")
        # 4b. A recording of the paper's firmware replayed without --paper-firmware:
        # no reading (it never answers identify), and the replay says what to use.
        paper_bin = os.path.join(tmp, "paper_a5.bin")
        subprocess.run([a.make_stream, "--out", paper_bin, "--paper-firmware", "--samples", "10", "--readings", "40"],
                       check=True, capture_output=True, timeout=60)
        rc, err = run(a.capture, "--replay", paper_bin, "--out", os.path.join(tmp, "nofw"), "--samples", "10",
                      "--rounds", "1", "--readings", "40")
        check(rc == 3 and "0 readings" in err, f"paper stream without --paper-firmware: exit 3, 0 readings (rc {rc})")
        check("replay it with --paper-firmware" in err, f"paper stream: the hint names --paper-firmware: {err}")
        rc, err = run(a.capture, "--replay", paper_bin, "--out", os.path.join(tmp, "withfw"), "--samples", "10",
                      "--rounds", "1", "--readings", "40", "--paper-firmware")
        check(rc == 0 and "replay it with" not in err, f"the same with --paper-firmware: exit 0, no hint (rc {rc}): {err}")
        # 5. A stream that ends before the run: exit 3, the .partial keeps every line.
        out = os.path.join(tmp, "short")
        rc, err = run(a.capture, "--replay", f"{fx}/paperfw_5b.bin", "--out", out, "--samples", "10", "--rounds",
                      "1", "--readings", "80", "--paper-firmware", "--header-byte", "0x5B")
        check(rc == 3, f"short stream exit 3, got {rc}")
        check(not os.path.exists(os.path.join(out, "n10_r1.csv")), "no final log for a short run")
        meta, header, rows, _ = read_log(os.path.join(out, "n10_r1.csv.partial"))
        check(len(rows) == 50, f"partial keeps the 50 readings, got {len(rows)}")
        # 6. Bad command lines: exit 2 with a message naming the option.
        rc, err = run(a.capture, "--replay", f"{fx}/paperfw_5b.bin", "--request-byte", "0x1FF")
        check(rc == 2 and "--request-byte" in err, f"bad request byte (rc {rc}): {err}")
        rc, err = run(a.capture, "--replay", f"{fx}/clean_paper.bin", "--header-byte", "0x5B")
        check(rc == 2 and "--paper-firmware" in err, f"header byte without --paper-firmware (rc {rc}): {err}")
        # 6b. A file name with terminal controls is echoed escaped, never raw.
        rc, err = run(a.capture, "--replay", os.path.join(tmp, "no\x1b[2Jsuch.bin"), "--out", os.path.join(tmp, "x"))
        check(rc == 2 and "\x1b" not in err and "no\\x1b[2Jsuch.bin" in err, f"escaped file name (rc {rc}): {err!r}")
        # 7. The output directory is a file: a clear error, exit 1.
        blocker = os.path.join(tmp, "blocker")
        open(blocker, "w").close()
        rc, err = run(a.capture, "--replay", f"{fx}/clean_paper.bin", "--out", blocker, "--frame", "paper")
        check(rc == 1 and "blocker" in err, f"unwritable output (rc {rc}): {err}")
        # 7b. The same under a name with terminal controls: echoed escaped.
        blocker = os.path.join(tmp, "block\x1b[2Jer")
        open(blocker, "w").close()
        rc, err = run(a.capture, "--replay", f"{fx}/clean_paper.bin", "--out", blocker, "--frame", "paper")
        check(rc == 1 and "\x1b" not in err and "block\\x1b[2Jer" in err, f"escaped output path (rc {rc}): {err!r}")
        # 8. The disk full (for --raw-out, /dev/full): a clear error, exit 1.
        rc, err = run(a.capture, "--replay", f"{fx}/clean_paper.bin", "--out", os.path.join(tmp, "full"),
                      "--samples", "10,100", "--rounds", "2", "--readings", "100", "--frame", "paper",
                      "--raw-out", "/dev/full")
        check(rc == 1 and "No space left on device" in err, f"disk full: exit 1 and the reason (rc {rc}): {err[-200:]}")
        check(not any(f.endswith(".csv") for f in os.listdir(os.path.join(tmp, "full"))),
              "disk full: no log passes for complete")
    return finish("capture replay CLI")


if __name__ == "__main__":
    sys.exit(main())
