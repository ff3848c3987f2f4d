#!/usr/bin/python3
"""gyro-capture's terminal UI in a real terminal: tmux runs it against the
fake device; capture-pane reads the screen; send-keys presses p and q.

Checks: the current N and round, the progress, the yaw and slope, replies
per second appear and move; a finished run shows in the table with its
slope; p pauses (PAUSED on screen, no new readings); q stops cleanly (exit
3, the current run stays .partial)."""
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

from captest import capture_arg, check, finish, start_fake_device, wait_for_file_text


def main():
    exe = capture_arg()
    if not shutil.which("tmux"):
        print("tmux not installed: cannot test the terminal UI")
        return 1
    with tempfile.TemporaryDirectory() as tmp:
        sock = f"gyrocap{os.getpid()}"
        tmux = ["tmux", "-L", sock, "-f", "/dev/null"]
        link = os.path.join(tmp, "tty")
        ready = os.path.join(tmp, "ready")
        dev = start_fake_device(link, ready)
        rcfile = os.path.join(tmp, "rc")
        cmd = (f"{exe} --port {link} --out {tmp}/runs --lock-dir {tmp} --samples 10 --rounds 2 --readings 250; "
               f"echo $? > {rcfile}; sleep 30")
        subprocess.run(tmux + ["new-session", "-d", "-s", "t", "-x", "100", "-y", "40", cmd], check=True)

        def screen():
            return subprocess.run(tmux + ["capture-pane", "-p", "-t", "t"], capture_output=True, text=True).stdout

        def wait_for(pattern, timeout=20):
            end = time.time() + timeout
            while time.time() < end:
                s = screen()
                if re.search(pattern, s):
                    return s
                time.sleep(0.2)
            return screen()

        try:
            s = wait_for(r"readings [1-9]\d\d/250")
            check("N=10" in s and "round 1" in s, "current N and round on screen")
            check(re.search(r"readings [1-9]\d*/250 \[#*-*\]", s) is not None, "run progress bar")
            check("campaign" in s and "left" in s, "campaign progress with time left")
            check(re.search(r"slope -?\d+\.\d+ deg/s", s) is not None, "running drift slope")
            check(re.search(r"replies/s [1-9]\d", s) is not None, "replies per second")
            check("timeouts" in s and "resyncs" in s, "timeouts and resyncs")
            check("|" in s and "*" in s, "the yaw plot")
            # The first run ends: it shows in the table with its slope.
            s = wait_for(r"\n\s+10\s+1\s+250\s+-?\d+\.\d+", timeout=30)
            check(re.search(r"\n\s+10\s+1\s+250\s+-?\d+\.\d+", s) is not None, "finished run in the table with its slope")
            s = wait_for(r"round 2\s+readings [1-9]")
            # p: pause.
            subprocess.run(tmux + ["send-keys", "-t", "t", "p"], check=True)
            s1 = wait_for("PAUSED", timeout=5)
            check("PAUSED" in s1, "p pauses")
            m1 = re.search(r"readings (\d+)/250", s1)
            time.sleep(1.0)
            m2 = re.search(r"readings (\d+)/250", screen())
            check(m1 is not None and m2 is not None and m1.group(1) == m2.group(1), "no readings while paused")
            subprocess.run(tmux + ["send-keys", "-t", "t", "p"], check=True)
            time.sleep(0.5)
            # q: a clean stop.
            subprocess.run(tmux + ["send-keys", "-t", "t", "q"], check=True)
            rc = wait_for_file_text(rcfile)
            check(rc == "3", f"q: exit 3 (stopped before the end), got {rc}")
            check(os.path.exists(os.path.join(tmp, "runs", "n10_r1.csv")), "q: the finished run kept")
            check(os.path.exists(os.path.join(tmp, "runs", "n10_r2.csv.partial")), "q: the current run stays .partial")
        finally:
            subprocess.run(tmux + ["kill-server"], capture_output=True)
            dev.terminate()
            dev.wait(timeout=10)
    return finish("capture TUI")


if __name__ == "__main__":
    sys.exit(main())
