#!/usr/bin/python3
"""gyro-capture --daemon --socket: the live state as JSON lines on a Unix
socket for any number of clients, and `gyro-capture attach` (in tmux) that
shows the UI and leaves without disturbing the daemon."""
import json
import os
import re
import shutil
import socket
import subprocess
import sys
import tempfile
import time

from captest import capture_arg, check, finish, start_fake_device, wait_for_file_text, wait_for_path


def read_lines(sock, n, timeout=10):
    sock.settimeout(timeout)
    buf, out = b"", []
    while len(out) < n:
        data = sock.recv(65536)
        if not data:
            break
        buf += data
        while b"\n" in buf:
            line, buf = buf.split(b"\n", 1)
            out.append(json.loads(line))
    return out


def main():
    exe = capture_arg()
    with tempfile.TemporaryDirectory() as tmp:
        link, ready = os.path.join(tmp, "tty"), os.path.join(tmp, "ready")
        dev = start_fake_device(link, ready)
        sock_path = os.path.join(tmp, "capture.sock")
        daemon = subprocess.Popen([exe, "--daemon", "--socket", sock_path, "--port", link, "--out",
                                   os.path.join(tmp, "runs"), "--lock-dir", tmp, "--samples", "10", "--rounds", "2",
                                   "--readings", "400", "--progress-s", "1"], stdin=subprocess.DEVNULL,
                                  stderr=subprocess.PIPE, text=True)
        wait_for_path(sock_path)
        try:
            # Two clients at once.
            a = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
            a.connect(sock_path)
            b = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
            b.connect(sock_path)
            la = read_lines(a, 8)
            lb = read_lines(b, 4)
            check(len(la) >= 8 and len(lb) >= 4, "two clients get JSON lines")
            polling = [x for x in la if x["phase"] == "polling"]
            check(len(polling) > 0 and all(x["samples"] == 10 and x["runs_total"] == 2 for x in polling),
                  "state: N and the run count")
            check(len(polling) >= 2 and polling[-1]["run_readings"] > polling[0]["run_readings"],
                  "state: the readings count moves")
            check(all(isinstance(x["points"], list) and "slope_dps" in x for x in la), "state: plot points and slope")
            a.close()  # one client leaves; the daemon must not care

            # attach in a real terminal, then leave with q.
            if shutil.which("tmux"):
                tsock = f"gyrodaemon{os.getpid()}"
                tmux = ["tmux", "-L", tsock, "-f", "/dev/null"]
                rc_file = os.path.join(tmp, "attach.rc")
                subprocess.run(tmux + ["new-session", "-d", "-s", "t", "-x", "100", "-y", "40",
                                       f"{exe} attach {sock_path} 2>{tmp}/attach.err; echo $? > {rc_file}; sleep 30"],
                               check=True)
                screen = ""
                end = time.time() + 10
                while time.time() < end:
                    screen = subprocess.run(tmux + ["capture-pane", "-p", "-t", "t"], capture_output=True,
                                            text=True).stdout
                    if re.search(r"readings \d+/400", screen):
                        break
                    time.sleep(0.2)
                check("attached to" in screen and re.search(r"readings \d+/400", screen) is not None,
                      "attach shows the daemon's UI")
                subprocess.run(tmux + ["send-keys", "-t", "t", "q"], check=True)
                rc = wait_for_file_text(rc_file)
                check(rc == "0", f"attach leaves with q (exit {rc})")
                subprocess.run(tmux + ["kill-server"], capture_output=True)
            check(daemon.poll() is None, "the daemon goes on after the clients leave")
            # The daemon finishes: b sees the final state, then the end of the stream.
            rest = read_lines(b, 10 ** 6, timeout=60)
            check(len(rest) > 0 and rest[-1]["runs_done"] == 2, "the last line says the campaign is done")
            _, err = daemon.communicate(timeout=60)
            check(daemon.returncode == 0, f"daemon exit 0 (rc {daemon.returncode}): {err[-300:]}")
            check("publishing the live state" in err and "\x1b" not in err, "journal-friendly plain lines on stderr")
            check(not os.path.exists(sock_path), "socket removed at exit")
            b.close()
        finally:
            if daemon.poll() is None:
                daemon.kill()
            dev.terminate()
            dev.wait(timeout=10)
    return finish("capture daemon")


if __name__ == "__main__":
    sys.exit(main())
