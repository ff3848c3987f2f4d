#!/usr/bin/python3
"""gyro-capture --daemon --socket: the live state as JSON lines on a Unix
socket for several clients, and `gyro-capture attach` (in tmux) that shows
the UI and leaves without disturbing the daemon. Then what a careless or
hostile neighbour can do to the socket: a --socket path that is a file, a
symlink or another daemon's live socket (refused, untouched), a dead socket
(replaced), the socket's mode and group, --max-clients and a low
RLIMIT_NOFILE (the capture goes on, accepting resumes), and clients that stop
reading (dropped; never delay SIGTERM or the end of a campaign).

    test_daemon.py --capture EXE [--part basic|stuck]

`stuck` (the clients that stop reading) is a separate ctest entry: it waits
for the kernel's socket buffers to fill, which takes a while."""
import argparse
import fcntl
import json
import os
import re
import resource
import select
import shutil
import signal
import socket
import stat
import struct
import subprocess
import sys
import tempfile
import termios
import time

from captest import check, finish, read_log, start_fake_device, wait_for_file_text, wait_for_path


def read_lines(sock, n, timeout=10):
    sock.settimeout(timeout)
    buf, out = b"", []
    while len(out) < n:
        try:
            data = sock.recv(65536)
        except socket.timeout:
            break
        if not data:
            break
        buf += data
        while b"\n" in buf:
            line, buf = buf.split(b"\n", 1)
            out.append(json.loads(line))
    return out


def clients_and_attach(exe):
    with tempfile.TemporaryDirectory() as tmp:
        link, ready = os.path.join(tmp, "tty"), os.path.join(tmp, "ready")
        dev = start_fake_device(link, ready)
        sock_path = os.path.join(tmp, "capture.sock")
        daemon = subprocess.Popen([exe, "--daemon", "--socket", sock_path, "--port", link, "--out",
                                   os.path.join(tmp, "runs"), "--lock-dir", tmp, "--samples", "10", "--rounds", "2",
                                   "--readings", "250", "--progress-s", "1"], stdin=subprocess.DEVNULL,
                                  stderr=subprocess.PIPE, text=True)
        wait_for_path(sock_path)
        try:
            # Two clients at once. (250 readings a run: 3.75 s, time enough
            # for attach to show the UI under ASan before the campaign ends.)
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
                    if re.search(r"readings \d+/250", screen):
                        break
                    time.sleep(0.2)
                check("attached to" in screen and re.search(r"readings \d+/250", screen) is not None,
                      "attach shows the daemon's UI")
                subprocess.run(tmux + ["send-keys", "-t", "t", "q"], check=True)
                # (A loaded machine under ASan can take seconds to get to the key.)
                rc = wait_for_file_text(rc_file, timeout_s=30)
                attach_err = ""
                if os.path.exists(f"{tmp}/attach.err"):
                    with open(f"{tmp}/attach.err") as f:
                        attach_err = f.read()[-600:]
                check(rc == "0", f"attach leaves with q (exit {rc}): {attach_err}")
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


def start_daemon(exe, tmp, name, sock_path, *extra, readings=400, rounds=1, preexec=None):
    """A fake device in tmp/name and a daemon capturing from it with --socket
    sock_path; returns (device, daemon)."""
    d = os.path.join(tmp, name)
    os.makedirs(d, exist_ok=True)
    link, ready = os.path.join(d, "tty"), os.path.join(d, "ready")
    dev = start_fake_device(link, ready)
    p = subprocess.Popen([exe, "--daemon", "--socket", sock_path, "--port", link, "--out", os.path.join(d, "runs"),
                          "--lock-dir", d, "--samples", "10", "--rounds", str(rounds), "--readings", str(readings),
                          "--progress-s", "0", *extra], stdin=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                         preexec_fn=preexec)
    return dev, p


def end_daemon(dev, p, sig=None, timeout=20):
    """Signals the daemon (sig), waits for it (killed after timeout) and the
    device; returns (exit code or None if it had to be killed, stderr)."""
    if sig is not None and p.poll() is None:
        p.send_signal(sig)
    try:
        _, err = p.communicate(timeout=timeout)
        rc = p.returncode
    except subprocess.TimeoutExpired:
        p.kill()
        _, err = p.communicate()
        rc = None
    dev.terminate()
    dev.wait(timeout=10)
    return rc, err


def connect(path):
    s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    s.connect(path)
    return s


def lines_from(path, n):
    """The first n lines a new client of path gets ([] if it cannot connect)."""
    try:
        c = connect(path)
    except OSError as e:
        print(f"connect {path}: {e}")
        return []
    try:
        return read_lines(c, n)
    finally:
        c.close()


def read_to_eof(sock, timeout):
    """Everything the peer sends until it closes, or until timeout."""
    sock.settimeout(0.2)
    data, end = b"", time.monotonic() + timeout
    while time.monotonic() < end:
        try:
            chunk = sock.recv(1 << 20)
        except socket.timeout:
            continue
        except OSError:
            break
        if not chunk:
            break
        data += chunk
    return data


def whole_lines(data):
    """(True, objects) when every line that ends with a line end is one JSON
    object (a line cut by the daemon's exit is left out); (False, []) else."""
    try:
        return True, [json.loads(x) for x in data.split(b"\n")[:-1]]
    except ValueError:
        return False, []


def queued(sock):
    """Bytes waiting in our receive queue (FIONREAD)."""
    return struct.unpack("i", fcntl.ioctl(sock.fileno(), termios.FIONREAD, b"\0\0\0\0"))[0]


def wait_full(socks, timeout=60):
    """Waits until none of socks' receive queues has grown for 1 s: the
    daemon's sends to them no longer go through. True if that happened."""
    last, since, end = None, time.monotonic(), time.monotonic() + timeout
    while time.monotonic() < end:
        now = [queued(s) for s in socks]
        if now != last:
            last, since = now, time.monotonic()
        elif all(q > 0 for q in now) and time.monotonic() - since >= 1.0:
            return True
        time.sleep(0.1)
    return False


def hung_up(sock, timeout):
    """True when the peer closed sock within timeout (without reading it)."""
    poller = select.poll()
    poller.register(sock, select.POLLHUP | select.POLLRDHUP)
    return any(ev & (select.POLLHUP | select.POLLRDHUP) for _, ev in poller.poll(int(timeout * 1000)))


def logs_complete(out):
    """True when every file in out is a complete log with rows."""
    names = sorted(os.listdir(out)) if os.path.isdir(out) else []
    ok = bool(names)
    for n in names:
        _, header, rows, complete = read_log(os.path.join(out, n))
        ok = ok and complete and header is not None and len(rows) > 0
    return ok, names


def text_of(path):
    """The text of the regular file at path, None if there is none."""
    if not os.path.isfile(path):
        return None
    with open(path) as f:
        return f.read()


def socket_paths(exe):
    """--socket never deletes what is not a socket, never takes a live one
    over, replaces a dead one, and at exit removes only its own."""
    with tempfile.TemporaryDirectory() as tmp:
        notes = os.path.join(tmp, "notes.txt")
        with open(notes, "w") as f:
            f.write("keep me\n")
        dev, p = start_daemon(exe, tmp, "file", notes)
        rc, err = end_daemon(dev, p, timeout=10)
        kept = text_of(notes)
        check(rc == 1 and kept == "keep me\n", f"--socket on a regular file: refused (rc {rc}), the file untouched")
        check("not a socket" in err and notes in err, f"... and the message says so: {err.strip()[-200:]}")

        target = os.path.join(tmp, "target.txt")
        with open(target, "w") as f:
            f.write("keep me too\n")
        link = os.path.join(tmp, "link.sock")
        os.symlink(target, link)
        dev, p = start_daemon(exe, tmp, "symlink", link)
        rc, err = end_daemon(dev, p, timeout=10)
        kept = text_of(target)
        check(rc == 1 and os.path.islink(link) and kept == "keep me too\n",
              f"--socket on a symlink: refused (rc {rc}), the link and its target untouched")

        # A dead socket (bound, nobody listens: what a SIGKILLed daemon leaves) is replaced.
        path = os.path.join(tmp, "state.sock")
        dead = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        dead.bind(path)
        dead.close()
        dev, p = start_daemon(exe, tmp, "first", path, readings=4000)
        time.sleep(0.5)
        check(len(lines_from(path, 2)) == 2, "a dead socket is replaced and served")

        # A live one (this daemon's) is not taken over by a second daemon.
        dev2, p2 = start_daemon(exe, tmp, "second", path)
        rc2, err2 = end_daemon(dev2, p2, timeout=10)
        check(rc2 == 1, f"a second daemon on a live socket is refused (rc {rc2})")
        check(path in err2 and str(p.pid) in err2, f"... naming the socket and its holder's pid: {err2.strip()[-300:]}")
        check(len(lines_from(path, 2)) == 2 and p.poll() is None, "the first daemon still serves its socket")

        # Someone replaces the path while the daemon runs: its exit leaves the new file alone.
        if os.path.lexists(path):
            os.unlink(path)
        with open(path, "w") as f:
            f.write("not yours\n")
        rc, err = end_daemon(dev, p, sig=signal.SIGTERM)
        kept = text_of(path)
        check(rc == 3 and kept == "not yours\n", f"at exit only the daemon's own socket is removed (rc {rc})")


def connect_as(path, uid, gid):
    """Whether a process of uid:gid (no other groups) can connect to path and
    read from it: "ok", or the error (a forked child, so no exec is needed)."""
    r, w = os.pipe()
    pid = os.fork()
    if pid == 0:
        os.close(r)
        try:
            os.setgroups([])
            os.setgid(gid)
            os.setuid(uid)
            s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
            s.connect(path)
            os.write(w, b"ok" if s.recv(1) else b"closed")
        except OSError as e:
            os.write(w, str(e).encode())
        os._exit(0)
    os.close(w)
    out = os.read(r, 200).decode()
    os.close(r)
    os.waitpid(pid, 0)
    return out


def socket_mode(exe):
    """The socket is created with --socket-mode (0660 by default) whatever
    the umask, so the service's group can attach."""
    with tempfile.TemporaryDirectory() as tmp:
        os.chmod(tmp, 0o755)
        path = os.path.join(tmp, "state.sock")
        dev, p = start_daemon(exe, tmp, "m", path, readings=4000, preexec=lambda: os.umask(0o022))
        wait_for_path(path)
        time.sleep(0.3)
        st = os.lstat(path)
        check(stat.S_ISSOCK(st.st_mode) and stat.S_IMODE(st.st_mode) == 0o660,
              f"the socket's mode is 0660 by default under umask 022 (got {oct(stat.S_IMODE(st.st_mode))})")
        if os.geteuid() == 0:
            member = connect_as(path, 65534, st.st_gid)
            check(member == "ok", f"a user in the socket's group can attach ({member})")
            outsider = connect_as(path, 65534, 65534 if st.st_gid != 65534 else 65533)
            check("Permission denied" in outsider, f"a user outside the group cannot ({outsider})")
        else:
            print("skip: the group check needs root (setuid to a test user)")
        end_daemon(dev, p, sig=signal.SIGTERM)

        path2 = os.path.join(tmp, "private.sock")
        dev, p = start_daemon(exe, tmp, "m2", path2, "--socket-mode", "0600", readings=4000,
                              preexec=lambda: os.umask(0))
        mode = None
        if wait_for_path(path2):
            time.sleep(0.3)
            mode = oct(stat.S_IMODE(os.lstat(path2).st_mode))
        check(mode == "0o600", f"--socket-mode 0600 (got {mode})")
        end_daemon(dev, p, sig=signal.SIGTERM)

        for bad in ("999", "0o660", "1777", "rw"):
            r = subprocess.run([exe, "--daemon", "--socket", path2, "--socket-mode", bad, "--port", "/nonexistent"],
                               capture_output=True, text=True, stdin=subprocess.DEVNULL)
            check(r.returncode == 2 and "--socket-mode" in r.stderr, f"--socket-mode {bad}: a command-line error "
                  f"(rc {r.returncode}): {r.stderr.strip()[-160:]}")


def first_lines(socks, timeout):
    """The first line each of socks receives (None: nothing within timeout)."""
    bufs = {s.fileno(): b"" for s in socks}
    end = time.monotonic() + timeout
    pending = {s.fileno(): s for s in socks}
    while pending and time.monotonic() < end:
        ready, _, _ = select.select(list(pending.values()), [], [], max(0.0, end - time.monotonic()))
        for s in ready:
            try:
                chunk = s.recv(65536)
            except OSError:
                chunk = b""
            bufs[s.fileno()] += chunk
            if b"\n" in bufs[s.fileno()] or not chunk:
                del pending[s.fileno()]
    out = []
    for s in socks:
        b = bufs[s.fileno()]
        out.append(json.loads(b.split(b"\n", 1)[0]) if b"\n" in b else None)
    return out


def max_clients(exe):
    """--max-clients: the next client is told so in one JSON line and closed;
    with a low RLIMIT_NOFILE the capture goes on and accepting resumes."""
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "state.sock")
        dev, p = start_daemon(exe, tmp, "mc", path, "--max-clients", "2", readings=4000)
        if not wait_for_path(path):
            rc, err = end_daemon(dev, p, timeout=5)
            check(False, f"a daemon with --max-clients 2 listens (rc {rc}): {err.strip()[-200:]}")
        else:
            a, b = connect(path), connect(path)
            check(len(read_lines(a, 1)) == 1 and len(read_lines(b, 1)) == 1,
                  "two clients of --max-clients 2 served")
            att = subprocess.Popen([exe, "attach", path], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                                   text=True, stdin=subprocess.DEVNULL)
            try:
                _, att_err = att.communicate(timeout=20)
            except subprocess.TimeoutExpired:
                att.kill()
                _, att_err = att.communicate()
            check(att.returncode == 1 and "too many clients" in att_err,
                  f"attach to a full daemon says why and exits 1 (rc {att.returncode}): {att_err.strip()[-200:]}")
            c = connect(path)
            got = read_to_eof(c, timeout=10)
            ok, lines = whole_lines(got)
            check(ok and len(lines) == 1 and "error" in lines[0] and "--max-clients" in lines[0]["error"],
                  f"the third is told so in one JSON line and closed: {got[:200]!r}")
            a.close()
            time.sleep(0.5)
            d = connect(path)
            lines = read_lines(d, 2)
            check(len(lines) == 2 and all("phase" in x for x in lines),
                  "a freed place is taken by the next client")
            d.close()
            b.close()
            rc, err = end_daemon(dev, p, sig=signal.SIGTERM)
            check(rc == 3 and "--max-clients" in err, f"refusals are logged (rc {rc})")

        # Accept errors: the daemon's descriptor limit lowered under it (prlimit) makes
        # accept() fail with EMFILE; accepting resumes once the limit is back.
        path = os.path.join(tmp, "emfile.sock")
        dev, p = start_daemon(exe, tmp, "em", path, readings=4000)
        wait_for_path(path)
        check(len(lines_from(path, 1)) == 1, "EMFILE: a client before")
        time.sleep(0.3)
        soft, hard = resource.prlimit(p.pid, resource.RLIMIT_NOFILE)
        fds = {int(x) for x in os.listdir(f"/proc/{p.pid}/fd")}
        lowest_free = min(set(range(len(fds) + 1)) - fds)
        resource.prlimit(p.pid, resource.RLIMIT_NOFILE, (lowest_free, hard))  # no descriptor left below it
        waiting = connect(path)
        waiting.settimeout(1.5)
        try:
            early = waiting.recv(1)
        except socket.timeout:
            early = b""
        resource.prlimit(p.pid, resource.RLIMIT_NOFILE, (soft, hard))
        lines = read_lines(waiting, 1, timeout=6)
        check(early == b"" and len(lines) == 1 and "phase" in lines[0],
              "EMFILE: accept() is retried after a back-off and the waiting client is served")
        waiting.close()
        check(len(lines_from(path, 1)) == 1 and p.poll() is None, "EMFILE: the next client too, the capture goes on")
        rc, err = end_daemon(dev, p, sig=signal.SIGTERM)
        check(rc == 3 and err.count("accept failed") == 1, f"EMFILE: said once (rc {rc}): {err.strip()[-300:]}")

        # 40 descriptors and 40 clients: the capture opens its next run's file
        # anyway. (The flood stays connected until run 2 is complete, so run
        # 2's files are opened under it however short the runs: 100 readings.)
        limit = 40
        path = os.path.join(tmp, "nofile.sock")
        dev, p = start_daemon(exe, tmp, "nf", path, readings=100, rounds=3,
                              preexec=lambda: resource.setrlimit(resource.RLIMIT_NOFILE, (limit, limit)))
        wait_for_path(path)
        flood = [connect(path) for _ in range(40)]
        firsts = first_lines(flood, timeout=8)
        served = sum(1 for x in firsts if x is not None and "phase" in x)
        refused = sum(1 for x in firsts if x is not None and "error" in x)
        check(served >= 1 and served + refused == 40,
              f"RLIMIT_NOFILE {limit}, 40 clients: each is served or told why not ({served} served, {refused} refused)")
        runs = os.path.join(tmp, "nf", "runs")
        for _ in range(200):
            if os.path.exists(os.path.join(runs, "n10_r2.csv")):
                break
            time.sleep(0.1)
        for s in flood:
            s.close()
        time.sleep(0.5)
        lines = lines_from(path, 1)
        check(len(lines) == 1 and "phase" in lines[0], "accepting resumes once the clients are gone")
        rc, err = end_daemon(dev, p, timeout=60)
        rows = [len(read_log(os.path.join(runs, f"n10_r{r}.csv"))[2]) if os.path.exists(
            os.path.join(runs, f"n10_r{r}.csv")) else 0 for r in (1, 2, 3)]
        check(rc == 0 and rows == [100, 100, 100], f"the capture completes with every row (rc {rc}, rows {rows}): "
              f"{err.strip()[-300:]}")


def stuck_clients(exe):
    """Clients that stop reading are dropped past a cap and never delay the
    daemon's exit (SIGTERM or the end of the campaign) by more than ~1 s."""
    with tempfile.TemporaryDirectory() as tmp:
        path_a, path_b = os.path.join(tmp, "a.sock"), os.path.join(tmp, "b.sock")
        dev_a, pa = start_daemon(exe, tmp, "a", path_a, readings=4000)
        dev_b, pb = start_daemon(exe, tmp, "b", path_b, "--reconnect-s", "0", readings=4000)
        wait_for_path(path_a)
        wait_for_path(path_b)
        never = connect(path_a)    # never reads
        stalled = connect(path_a)  # stops reading, reads again at the daemon's exit
        dropped = connect(path_b)  # never reads: the daemon drops it
        try:
            check(wait_full([never, stalled]), "the two stopped clients' socket buffers are full")
            # Another client of b that stops reading: connected now, its
            # buffer fills while a's exit and the drop below are checked; it
            # is dropped only ~5 s after it is full, long after b's end.
            late = connect(path_b)
            t0 = time.monotonic()
            pa.send_signal(signal.SIGTERM)
            got = read_to_eof(stalled, timeout=10)
            try:
                pa.wait(timeout=max(0.1, 10 - (time.monotonic() - t0)))
            except subprocess.TimeoutExpired:
                pass
            took = time.monotonic() - t0
            running = pa.poll() is None
            rc, err = end_daemon(dev_a, pa, timeout=1)
            check(not running and took < 4.0,
                  f"SIGTERM with a client that never reads: the daemon exits at once (took {took:.1f} s, "
                  f"{'still running' if running else 'exited'})")
            check(rc == 3, f"... exit 3 (rc {rc}): {err.strip()[-200:]}")
            ok, files = logs_complete(os.path.join(tmp, "a", "runs"))
            check(ok, f"... the files are complete: {files}")
            ok, lines = whole_lines(got)
            check(ok and len(lines) > 0 and lines[-1]["phase"] == "finished",
                  "the client that reads again gets whole lines, the last the final state")
            ok, _ = whole_lines(read_to_eof(never, timeout=5))
            check(ok, "the one that never read: whole lines only")

            check(hung_up(dropped, timeout=40), "a client that never reads is dropped once its queue is full")
            check(wait_full([late]), "another stopped client's buffer is full")
            t0 = time.monotonic()
            dev_b.terminate()  # the port vanishes (--reconnect-s 0): the campaign ends
            try:
                pb.wait(timeout=10)
            except subprocess.TimeoutExpired:
                pass
            took = time.monotonic() - t0
            running = pb.poll() is None
            rc, err = end_daemon(dev_b, pb, timeout=1)
            check(not running and took < 4.0,
                  f"the campaign's end is not delayed by a client that stopped reading (took {took:.1f} s)")
            check(rc == 1 and "the port is gone" in err, f"... exit 1, the port is gone (rc {rc})")
            check("stopped reading" in err, f"the drop is logged: {err.strip()[-300:]}")
            ok, files = logs_complete(os.path.join(tmp, "b", "runs"))
            check(ok, f"... the files are complete: {files}")
        finally:
            for p, dev in ((pa, dev_a), (pb, dev_b)):
                if p.poll() is None:
                    p.kill()
                    p.wait()
                if dev.poll() is None:
                    dev.terminate()
                    dev.wait(timeout=10)


def attach_escapes_what_the_socket_says(exe):
    """Whatever listens on the socket may be a neighbour's program: attach
    prints its refusal and the socket's path with control characters escaped,
    never raw to the terminal."""
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "live\x1b[2J.sock")
        srv = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        srv.bind(path)
        srv.listen(1)
        proc = subprocess.Popen([exe, "attach", path], stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True)
        srv.settimeout(10)
        conn, _ = srv.accept()
        conn.sendall(b'{"error": "go away \\u001b[2J\\u001b]0;owned\\u0007"}\n')
        conn.close()
        srv.close()
        out, err = proc.communicate(timeout=30)
        check(proc.returncode == 1, f"attach to a refusing socket: exit 1 (rc {proc.returncode}): {err!r}")
        check("\x1b" not in err and "\x07" not in err and "\x1b" not in out,
              f"attach: no raw control characters from the socket: {err!r}")
        check("the daemon refused: go away \\x1b[2J" in err and "live\\x1b[2J.sock" in err,
              f"attach: the refusal and the path shown escaped: {err!r}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--capture", required=True)
    ap.add_argument("--part", choices=["basic", "stuck"], default="basic")
    a = ap.parse_args()
    if a.part == "basic":
        clients_and_attach(a.capture)
        socket_paths(a.capture)
        socket_mode(a.capture)
        max_clients(a.capture)
        attach_escapes_what_the_socket_says(a.capture)
    else:
        stuck_clients(a.capture)
    return finish(f"capture daemon ({a.part})")


if __name__ == "__main__":
    sys.exit(main())
