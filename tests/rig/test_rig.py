"""Process-level tests of gyro-rig: the real firmware ELF in simavr, talked
to over the pty by pyserial. Run: GYRO_RIG=... GYRO_FIRMWARE_ELF=...
/usr/bin/python3 -m unittest tests/rig/test_rig.py (ctest does it)."""

import math
import os
import signal
import statistics
import subprocess
import sys
import time
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rigtest  # noqa: E402
from rigtest import Rig, calibrate_command  # noqa: E402

LSB_PER_DPS = 131.0
WHITE_SD_DPS = 0.005 * math.sqrt(2 * 98)  # the model's per-sample sd at the firmware's DLPF_CFG = 2


class RigTestCase(unittest.TestCase):
    def start(self, *args, **kw):
        rig = Rig(*args, **kw)
        self.addCleanup(rig.cleanup)
        return rig

    def assert_clean_stats(self, rig, sent=None, received=None):
        self.assertIsNotNone(rig.stats, "no stats line:\n" + "\n".join(rig.lines))
        self.assertEqual(rig.stats["dropped"], 0)
        if sent is not None:
            self.assertEqual(rig.stats["pc_to_dev"] + rig.stats["pending_to_dev"], sent)
        if received is not None:
            self.assertEqual(rig.stats["dev_to_pc"], received)


class PaperExchange(RigTestCase):
    def test_paper_requests_every_15_ms_get_three_byte_replies(self):
        rig = self.start()  # --speed 1: paced like the real thing
        port = rig.open()
        port.wait_calibrated()
        yaws = []
        for _ in range(200):
            port.write(b"R")
            raw = port.read_exact(3)
            self.assertEqual(len(raw), 3)
            self.assertEqual(raw[0], 0xA5)
            yaws.append(rigtest.parse(raw)["yaw_deg"])
            time.sleep(0.015)
        port.close()
        rig.stop()
        self.assertTrue(all(math.isfinite(y) for y in yaws))
        # Still sensor, 3 s: the yaw stays small (bias error of N = 10 is
        # ~0.02 deg/s; 1 deg would take a 10-sigma estimate).
        self.assertLess(max(abs(y) for y in yaws), 1.0)
        self.assertGreater(len(set(yaws)), 1, "the yaw never moved")
        self.assert_clean_stats(rig, sent=port.sent, received=port.received)
        self.assertGreater(rig.stats["sim_s"], 2.5)
        # Paced: simulated time follows the wall clock. Never ahead of it;
        # behind it only as far as the time the rig waited for a CPU (a
        # loaded machine) explains, never by its own pacing.
        sim, wall = rig.stats["sim_s"], rig.stats["wall_s"]
        self.assertLess(sim / wall, 1.2, "ahead of the wall clock")
        self.assertLess(wall - sim, 0.2 * wall + rig.run_queue_wait_s,
                        f"{sim:.2f} simulated s in {wall:.2f} s, {rig.run_queue_wait_s:.2f} s waiting for a CPU")


class Identify(RigTestCase):
    def test_identity_frame_describes_firmware_and_sensor(self):
        rig = self.start("--speed", "0")
        port = rig.open()
        f = port.request(b"I")
        port.close()
        rig.stop()
        self.assertEqual(f["kind"], "identity")
        self.assertEqual(f["who_am_i"], 0x68)
        self.assertEqual(f["fs_sel"], 0)
        self.assertEqual(f["dlpf_cfg"], 2)
        self.assertEqual(f["samples"], 10)
        self.assertEqual(f["interval_us"], 5000)
        self.assertFalse(f["flags"] & rigtest.FLAG_SENSOR_FAULT)
        self.assert_clean_stats(rig)


class ExtendedFrame(RigTestCase):
    def test_sequence_and_device_time_advance(self):
        rig = self.start("--speed", "0")
        port = rig.open()
        port.wait_calibrated()
        frames = [port.request(b"X") for _ in range(50)]
        port.close()
        rig.stop()
        for a, b in zip(frames, frames[1:]):
            self.assertEqual((a["seq"] + 1) % 65536, b["seq"])
            self.assertGreaterEqual(b["t_us"], a["t_us"])
        self.assertGreater(frames[-1]["t_us"], frames[0]["t_us"])
        self.assertTrue(all(f["flags"] & (rigtest.FLAG_CALIBRATING | rigtest.FLAG_SENSOR_FAULT) == 0 for f in frames))
        # Device time is simulated time: it cannot exceed what the rig ran.
        self.assertLessEqual(frames[-1]["t_us"] / 1e6, rig.stats["sim_s"] + 1e-3)
        self.assert_clean_stats(rig)


class Recalibration(RigTestCase):
    def test_bias_estimates_match_the_model_for_several_n(self):
        rig = self.start("--speed", "0")
        port = rig.open()
        port.wait_calibrated()
        results = []
        for n in (10, 100, 1000):
            ack = port.request(calibrate_command(n, 5000))
            self.assertEqual(ack, {"kind": "ack", "command": 0x43, "status": rigtest.STATUS_OK})
            cal = port.read_frame(timeout=30)
            self.assertEqual(cal["kind"], "calibration")
            self.assertEqual(cal["status"], rigtest.STATUS_OK)
            self.assertEqual(cal["samples"], n)
            self.assertEqual(cal["interval_us"], 5000)
            t_end = port.request(b"X")["t_us"] / 1e6
            results.append((n, cal, t_end))
        ident = port.request(b"I")
        self.assertEqual(ident["samples"], 1000)
        port.close()
        rig.stop()
        self.assert_clean_stats(rig, sent=port.sent, received=port.received)

        truth = rig.truth_rows()
        for n, cal, t_end in results:
            bias_dps = cal["bias_sum"] / n / LSB_PER_DPS
            # The model's own bias (no white noise) over the calibration window.
            window = [r[5] for r in truth if t_end - n * 0.005 - 0.01 <= r[0] <= t_end]
            self.assertTrue(window, "no truth rows for N=%d" % n)
            model = statistics.fmean(window)
            # Statistical error of a mean of N samples 5 ms apart, plus the
            # quantisation (1/131 deg/s, uniform) and a small allowance for
            # the instability moving during the window.
            sigma = math.sqrt(WHITE_SD_DPS ** 2 / n + (1 / LSB_PER_DPS) ** 2 / 12 / n + 0.0003 ** 2)
            self.assertLess(abs(bias_dps - model), 4.5 * sigma,
                            "N=%d: firmware %.5f deg/s, model %.5f, sigma %.5f" % (n, bias_dps, model, sigma))
            # The firmware's spread is the sample sd of its N samples (milli-LSB).
            if n >= 100:
                spread_dps = cal["spread_mlsb"] / 1000 / LSB_PER_DPS
                self.assertLess(abs(spread_dps - WHITE_SD_DPS) / WHITE_SD_DPS, 0.25)


class StillMinute(RigTestCase):
    def test_yaw_drift_over_a_still_minute_follows_the_model(self):
        rig = self.start("--speed", "0", "--duration", "70", seed=7)
        port = rig.open()
        first = port.wait_calibrated()
        cal_bias = None
        frames = []
        # The rig ends itself after 70 simulated s (--duration), which ends
        # the loop; the wall deadline only guards a hang, so it leaves a
        # loaded machine (the rig at half speed) the time it needs, inside
        # ctest's 300 s.
        deadline = time.monotonic() + 250
        while time.monotonic() < deadline:
            try:
                f = port.request(b"X", timeout=1.0)
            except AssertionError:
                break  # the rig ended (--duration)
            frames.append(f)
            if f["t_us"] > first["t_us"] + 60e6:
                break
            time.sleep(0.002)
        ident = port.request(b"I") if rig.proc.poll() is None else None
        port.close()
        rig.stop()
        self.assertIsNotNone(ident)
        self.assertGreater(frames[-1]["t_us"] - frames[0]["t_us"], 59e6)
        truth = rig.truth_rows()
        # The firmware's bias: the mean of its N = 10 boot samples. Recover
        # it from the drift itself: yaw(t1) - yaw(t0) = sum((raw - bias) dt).
        t0, t1 = frames[0]["t_us"] / 1e6, frames[-1]["t_us"] / 1e6
        rows = [r for r in truth if t0 < r[0] <= t1]
        dt = 1e-3  # the sample clock (1 kHz at DLPF_CFG = 2)
        raw_sum_deg = sum(r[2] for r in rows) / LSB_PER_DPS * dt
        yaw_change = frames[-1]["yaw_deg"] - frames[0]["yaw_deg"]
        implied_bias_dps = (raw_sum_deg - yaw_change) / (t1 - t0)
        # The implied bias is the one the firmware estimated from 10 samples:
        # close to the model's bias at boot within 10-sample statistics.
        boot_bias = statistics.fmean(r[5] for r in truth[:100])
        sigma10 = WHITE_SD_DPS / math.sqrt(10)
        self.assertLess(abs(implied_bias_dps - boot_bias), 4.5 * sigma10 + 0.001)
        # And the yaw at every frame is what the samples integrate to with
        # that bias (sample-and-hold timing: a few millidegrees).
        worst = 0.0
        j = 0
        acc = 0.0
        for f in frames[1:]:
            t = f["t_us"] / 1e6
            while j < len(rows) and rows[j][0] <= t:
                acc += (rows[j][2] / LSB_PER_DPS - implied_bias_dps) * dt
                j += 1
            worst = max(worst, abs(frames[0]["yaw_deg"] + acc - f["yaw_deg"]))
        self.assertLess(worst, 0.02, "integrated truth and device yaw differ by %.4f deg" % worst)
        # Drift over the minute: consistent with the bias error (the white
        # noise's random walk over 60 s is 0.039 deg).
        model_mean_bias = statistics.fmean(r[5] for r in rows)
        expected_change = (model_mean_bias - implied_bias_dps) * (t1 - t0)
        self.assertLess(abs(yaw_change - expected_change), 4 * 0.005 * math.sqrt(t1 - t0) + 0.01)
        self.assert_clean_stats(rig)


class Bridge(RigTestCase):
    def test_bursts_of_requests_lose_no_byte(self):
        rig = self.start("--speed", "0")
        port = rig.open()
        port.wait_calibrated()
        for _ in range(100):
            port.write(b"R" * 16)
            raw = port.read_exact(48)
            self.assertEqual(len(raw), 48)
            for i in range(0, 48, 3):
                self.assertEqual(raw[i], 0xA5)
        port.close()
        rig.stop()
        self.assert_clean_stats(rig, sent=port.sent, received=port.received)
        self.assertEqual(rig.stats["pending_to_dev"], 0)

    def test_pty_survives_client_close_and_reopen(self):
        rig = self.start("--speed", "0")
        for _ in range(3):
            port = rig.open()
            self.assertEqual(port.request(b"I")["kind"], "identity")
            port.close()
        rig.stop()
        self.assert_clean_stats(rig)

    def test_without_link_the_pty_path_is_printed(self):
        rig = self.start("--speed", "0", link=False)
        self.assertTrue(rig.pty.startswith("/dev/pts/"), rig.pty)
        port = rig.open()
        self.assertEqual(port.request(b"I")["kind"], "identity")
        port.close()
        rig.stop()

    def test_link_is_a_symlink_and_removed_at_exit(self):
        rig = self.start("--speed", "0")
        self.assertTrue(os.path.islink(rig.link))
        self.assertEqual(os.path.realpath(rig.link), os.path.realpath(rig.pty))
        rig.stop()
        self.assertFalse(os.path.lexists(rig.link))

    def test_two_rigs_run_at_once(self):
        a = self.start("--speed", "0", seed=1)
        b = self.start("--speed", "0", seed=2)
        pa, pb = a.open(), b.open()
        self.assertEqual(pa.request(b"I")["kind"], "identity")
        self.assertEqual(pb.request(b"I")["kind"], "identity")
        pa.close()
        pb.close()

    def test_speed_k_paces_k_times_faster(self):
        rig = self.start("--speed", "2", "--duration", "3", truth=False)
        self.assertEqual(rig.wait(60), 0)
        wall = rig.stats["wall_s"]
        # Paced: never ahead of simulated time / K (1.5 s).
        self.assertGreaterEqual(wall, 1.49)
        # Never slower on purpose. The wall time the rig was neither running
        # (its CPU time) nor waiting for a CPU (the kernel's run queue) is
        # time it chose to sleep, and a rig paced at K sleeps only while the
        # wall clock is short of simulated time / K: at most 1.5 s here. One
        # that ignores K (paces at 1x) sleeps 3 s less its work. Timing-free
        # on a loaded machine: load adds CPU and queue time, never sleep
        # (timing the paced run against a flat-out one was not: the two got
        # different shares of a busy machine).
        slept = wall - rig.cpu_s - rig.run_queue_wait_s
        self.assertLess(slept, 1.5 + 0.15,
                        f"paced at 2x: {wall:.2f} s, {rig.cpu_s:.2f} s of it on a CPU and "
                        f"{rig.run_queue_wait_s:.2f} s waiting for one, so {slept:.2f} s asleep")

    def test_bad_command_line_exits_1_with_the_option_escaped(self):
        # docs/rig.md: exit 1 for bad usage (not CLI11's own codes, 105 and
        # up), and the message shows a quoted argument's control characters
        # escaped, as every other message of the project does.
        for args in (["--no-such-option\x1b[2J"], ["--speed", "fast"], ["--rotate", "5:1:10\x1b[2J"],
                     ["--adapter", "pl2303\x1b[2J"]):
            r = subprocess.run([rigtest.RIG, *args], capture_output=True, text=True, timeout=30)
            self.assertEqual(r.returncode, 1, f"{args}: {r.stderr}")
            self.assertNotIn("\x1b[", r.stderr, "raw control characters in the message")
            self.assertIn("--help", r.stderr)
        self.assertIn("\\x1b", subprocess.run([rigtest.RIG, "--no-such-option\x1b[2J"], capture_output=True,
                                                text=True, timeout=30).stderr)
        r = subprocess.run([rigtest.RIG, "--help"], capture_output=True, text=True, timeout=30)
        self.assertEqual(r.returncode, 0)
        self.assertIn("--speed", r.stdout)
        # A firmware path that is not there: exit 2, the path shown escaped.
        r = subprocess.run([rigtest.RIG, "--firmware", "/nonexistent/\x1b[2Jfw.elf", "--speed", "0",
                            "--duration", "1"], capture_output=True, text=True, timeout=30)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertNotIn("\x1b[", r.stderr, "raw control characters in the message")
        self.assertIn("\\x1b[2Jfw.elf", r.stderr)

    def test_duration_and_sigint_print_stats(self):
        rig = self.start("--speed", "0", "--duration", "2")
        self.assertEqual(rig.wait(60), 0)
        self.assertAlmostEqual(rig.stats["sim_s"], 2.0, delta=0.01)
        rig2 = self.start()
        time.sleep(0.5)
        rig2.proc.send_signal(signal.SIGINT)
        self.assertEqual(rig2.wait(30), 0)
        self.assertIsNotNone(rig2.stats)


class Faults(RigTestCase):
    def test_scheduled_i2c_fault_and_garbage(self):
        import tempfile
        with tempfile.NamedTemporaryFile("w", suffix=".faults", delete=False) as f:
            f.write("# test schedule\n1.0 i2c-off\n3.0 i2c-on\n")
            sched = f.name
        self.addCleanup(os.unlink, sched)
        rig = self.start("--speed", "1", "--faults", sched)
        port = rig.open()
        port.wait_calibrated()

        def wait_rig_line(prefix):
            # The rig prints each fault as it applies it (in simulated time,
            # which a loaded machine may run a little slower than the wall).
            end = time.monotonic() + 30
            while time.monotonic() < end:
                if any(l.startswith(prefix) for l in list(rig.lines)):
                    return
                time.sleep(0.02)
            raise AssertionError("no '%s' line:\n%s" % (prefix, "\n".join(rig.lines)))

        wait_rig_line("gyro-rig: fault i2c-off")
        time.sleep(0.1)  # the firmware's next read fails
        ext = port.request(b"X")
        self.assertTrue(ext["flags"] & rigtest.FLAG_SENSOR_FAULT, ext)
        port.write(calibrate_command(10, 5000))
        ack = port.read_frame()
        self.assertEqual(ack["kind"], "ack")
        if ack["status"] == rigtest.STATUS_OK:
            cal = port.read_frame(timeout=5)
            self.assertEqual(cal["status"], rigtest.STATUS_SENSOR_FAULT)
        else:
            self.assertEqual(ack["status"], rigtest.STATUS_SENSOR_FAULT)
        wait_rig_line("gyro-rig: fault i2c-on")
        port.write(calibrate_command(10, 5000))
        self.assertEqual(port.read_frame()["status"], rigtest.STATUS_OK)
        cal = port.read_frame(timeout=5)
        self.assertEqual(cal["status"], rigtest.STATUS_OK)
        ext = port.request(b"X")
        self.assertFalse(ext["flags"] & rigtest.FLAG_SENSOR_FAULT, ext)
        port.close()
        rig.stop()
        self.assertGreater(rig.stats["i2c_nacked"], 0)
        self.assert_clean_stats(rig)

    def test_sda_held_low_is_clocked_free_before_the_reinit(self):
        # A sensor holding SDA low (cut off mid-byte): every transfer fails,
        # the firmware flags a sensor fault; the next `C` frees the bus (SCL
        # clocks by hand, then a STOP), re-initialises the sensor and
        # calibrates. A bus that 9 clocks cannot free stays a sensor fault.
        import tempfile
        tmp = tempfile.TemporaryDirectory(prefix="gyro-rig-sda-")
        self.addCleanup(tmp.cleanup)
        ctl = os.path.join(tmp.name, "control")
        rig = self.start("--speed", "1", "--control", ctl)
        port = rig.open()
        port.wait_calibrated()

        def command(text):
            with open(ctl, "w") as c:
                c.write(text + "\n")

        def wait_rig_line(prefix):
            end = time.monotonic() + 30
            while time.monotonic() < end:
                for l in list(rig.lines):
                    if l.startswith(prefix):
                        return l
                time.sleep(0.02)
            raise AssertionError("no '%s' line:\n%s" % (prefix, "\n".join(rig.lines)))

        command("sda-low 5")
        wait_rig_line("gyro-rig: fault sda-low")
        time.sleep(0.1)
        ext = port.request(b"X")
        self.assertTrue(ext["flags"] & rigtest.FLAG_SENSOR_FAULT, ext)
        port.write(calibrate_command(10, 5000))
        self.assertEqual(port.read_frame()["status"], rigtest.STATUS_OK)
        cal = port.read_frame(timeout=5)
        self.assertEqual(cal["kind"], "calibration")
        self.assertEqual(cal["status"], rigtest.STATUS_OK, "the bus was freed and the sensor re-initialised")
        self.assertEqual(wait_rig_line("gyro-rig: SDA released").split()[4], "5")
        ext = port.request(b"X")
        self.assertFalse(ext["flags"] & rigtest.FLAG_SENSOR_FAULT, ext)

        command("sda-low 50")  # beyond any recovery
        wait_rig_line("gyro-rig: fault sda-low 50")
        time.sleep(0.1)
        port.write(calibrate_command(10, 5000))
        self.assertEqual(port.read_frame()["status"], rigtest.STATUS_OK)
        cal = port.read_frame(timeout=5)
        self.assertEqual(cal["status"], rigtest.STATUS_SENSOR_FAULT)
        port.close()
        rig.stop()
        self.assertGreater(rig.stats["i2c_sda_held"], 0)
        self.assertGreaterEqual(rig.stats["scl_clocks"], 5 + 9)
        self.assert_clean_stats(rig)

    def test_hang_is_reset_by_the_watchdog_and_reported(self):
        # The firmware's CPU stuck in a loop: no replies, until the watchdog
        # (about 1 s) resets the chip; the firmware that boots then says in
        # its frames that the last reset was the watchdog's.
        import tempfile
        tmp = tempfile.TemporaryDirectory(prefix="gyro-rig-hang-")
        self.addCleanup(tmp.cleanup)
        ctl = os.path.join(tmp.name, "control")
        rig = self.start("--speed", "1", "--control", ctl)
        port = rig.open()
        port.wait_calibrated()
        self.assertFalse(port.request(b"I")["flags"] & rigtest.FLAG_WATCHDOG_RESET, "an ordinary boot")
        with open(ctl, "w") as c:
            c.write("hang\n")
        end = time.monotonic() + 30
        while not any(l.startswith("gyro-rig: fault hang") for l in list(rig.lines)):
            self.assertLess(time.monotonic(), end, "no 'fault hang' line:\n" + "\n".join(rig.lines))
            time.sleep(0.02)
        time.sleep(0.05)  # replies already on their way drain
        port.s.reset_input_buffer()
        port.write(b"I")
        self.assertEqual(port.read_exact(1, timeout=0.3), b"", "a hung firmware answers nothing")
        ident = None
        end = time.monotonic() + 30
        while time.monotonic() < end:
            port.s.reset_input_buffer()
            port.write(b"I")
            raw = port.read_exact(rigtest.HEADERS[0xA7], timeout=0.5)
            if len(raw) == rigtest.HEADERS[0xA7] and raw[0] == 0xA7:
                ident = rigtest.parse(raw)
                break
        self.assertIsNotNone(ident, "the watchdog reset the device:\n" + "\n".join(rig.lines))
        self.assertTrue(ident["flags"] & rigtest.FLAG_WATCHDOG_RESET, ident)
        ext = port.wait_calibrated()
        self.assertTrue(ext["flags"] & rigtest.FLAG_WATCHDOG_RESET, ext)
        port.close()
        rig.stop()
        self.assertEqual(rig.stats["dropped"], 0)

    def test_control_fifo_garbage_stall_disconnect(self):
        import tempfile
        tmp = tempfile.TemporaryDirectory(prefix="gyro-rig-control-")
        self.addCleanup(tmp.cleanup)
        ctl = os.path.join(tmp.name, "control")
        rig = self.start("--speed", "1", "--control", ctl)
        port = rig.open()
        port.wait_calibrated()
        port.s.reset_input_buffer()

        def command(text):
            with open(ctl, "w") as c:
                c.write(text + "\n")

        command("garbage 7")
        junk = port.read_exact(7, timeout=3)
        self.assertEqual(len(junk), 7)
        self.assertEqual(port.request(b"I")["kind"], "identity")

        command("stall 1.0")
        time.sleep(0.2)
        t = time.monotonic()
        port.write(b"R")
        raw = port.read_exact(3, timeout=5)
        waited = time.monotonic() - t
        self.assertEqual(len(raw), 3)
        self.assertEqual(raw[0], 0xA5)
        self.assertGreater(waited, 0.5, "no stall seen")

        command("disconnect 1.0")
        time.sleep(0.3)
        self.assertFalse(os.path.lexists(rig.link))
        port.close()
        end = time.monotonic() + 5
        while not os.path.lexists(rig.link) and time.monotonic() < end:
            time.sleep(0.05)
        self.assertTrue(os.path.lexists(rig.link), "the link did not come back")
        port = rig.open()
        self.assertEqual(port.request(b"I")["kind"], "identity")
        port.close()
        rig.stop()
        self.assertEqual(rig.stats["garbage"], 7)
        self.assert_clean_stats(rig)
        self.assertFalse(os.path.exists(ctl), "the control FIFO is left behind")


class Imu(RigTestCase):
    """Every channel of the model on the wire: the die temperature with the
    calibration ('T'), and the all-channel stream ('M') at 1 kHz, which
    only the fast baud carries."""

    def read_imu(self, port, slots, keepalive=True, timeout=60.0):
        """Reads frames until an ImuFrame with seq >= slots - 1; a 'T' every
        50 ms of wall time keeps a fast link (its fallback is 3 s of
        simulated time). Returns (imu frames, temperature frames)."""
        imu, temps = [], []
        end = time.monotonic() + timeout
        next_ping = 0.0
        while time.monotonic() < end:
            if keepalive and time.monotonic() >= next_ping:
                port.write(b"T")
                next_ping = time.monotonic() + 0.05
            f = port.read_frame(timeout=5)
            if f["kind"] == "imu":
                imu.append(f)
                if f["seq"] >= slots - 1:
                    return imu, temps
            elif f["kind"] == "temperature":
                temps.append(f)
            else:
                self.fail("unexpected frame in the stream: %s" % f)
        self.fail("the stream did not reach slot %d" % slots)

    def test_all_channels_at_1khz_lose_no_slot_at_500000_baud(self):
        # A warm-up: 45 C at power-on, towards 25.3 C with tau 20 s. Paced at
        # 2x: the keep-alive is sent on the PC's clock, the fallback counts
        # the device's, so unpaced a starved client could miss it.
        # The accelerometer's noise set on the command line (twice the default).
        rig = self.start("--speed", "2", "--temp-start", "45", "--temp-tau", "20",
                         "--accel-noise-density", "0.0008", truth=False)
        port = rig.open()
        port.wait_calibrated()
        t = port.request(b"T")
        self.assertEqual(t["kind"], "temperature")
        self.assertEqual(t["calibrations"], 1, "the boot calibration")
        # The boot calibration ends at about 0.15 s: 45 - 19.7 (1 - exp(-0.15 / 20)).
        model_c = 25.3 + 19.7 * math.exp(-0.15 / 20)
        self.assertAlmostEqual(rigtest.temp_c(t["cal_temp_raw"]), model_c, delta=0.05)
        self.assertLessEqual(t["temp_raw"], t["cal_temp_raw"], "the die cools towards ambient")

        # At 115200 the line carries at most 606 ImuFrames a second: at 1 kHz
        # slots are skipped (their seq with them).
        ack = port.request(rigtest.imu_stream_command(1000))
        self.assertEqual(ack, {"kind": "ack", "command": 0x4D, "status": rigtest.STATUS_OK})
        slow, _ = self.read_imu(port, 500, keepalive=False)
        self.assertLess(len(slow), 0.7 * 500, "115200 cannot carry 1 kHz")
        for a, b in zip(slow, slow[1:]):
            self.assertGreater(b["seq"], a["seq"])
        port.write(rigtest.stream_command(0))
        while port.read_frame()["kind"] != "ack":
            pass
        time.sleep(0.05)
        port.s.reset_input_buffer()

        # Switch: the Ack comes at the old speed, then both ends go to 500000.
        ack = port.request(rigtest.baud_command(rigtest.BAUD_FAST))
        self.assertEqual(ack, {"kind": "ack", "command": 0x42, "status": rigtest.STATUS_OK})
        port.set_baud(rigtest.BAUD_FAST)
        self.assertEqual(port.request(b"I")["kind"], "identity")
        ack = port.request(rigtest.imu_stream_command(1000))
        self.assertEqual(ack["status"], rigtest.STATUS_OK)
        slots = 3000  # 3 simulated seconds at 1 kHz
        imu, temps = self.read_imu(port, slots)
        self.assertEqual([f["seq"] for f in imu], list(range(slots)), "no slot lost")
        self.assertTrue(temps, "the keep-alive 'T's were answered between the slots")
        # The model's channels: gravity on +Z (16384 LSB per g; 800 ug/sqrt(Hz)
        # through 98 Hz: sd 184 LSB), the gyro biases (X +4.535, Y +0.047,
        # Z +1.122 deg/s at 131 LSB per deg/s; instability 0.5 LSB).
        mean = lambda xs: sum(xs) / len(xs)
        for axis, want, tol in ((0, 0, 15), (1, 0, 15), (2, 16384, 15)):
            self.assertAlmostEqual(mean([f["accel"][axis] for f in imu]), want, delta=tol, msg="accel %d" % axis)
        for axis, dps in enumerate((4.535, 0.047, 1.122)):
            self.assertAlmostEqual(mean([f["gyro"][axis] for f in imu]) / LSB_PER_DPS, dps, delta=0.02,
                                   msg="gyro %d" % axis)
        sd_az = statistics.pstdev([f["accel"][2] for f in imu])
        self.assertAlmostEqual(sd_az, 800e-6 * math.sqrt(2 * 98) * 16384, delta=15)
        # The die temperature in every slot, cooling along the model's curve.
        first, last = rigtest.temp_c(imu[0]["temp_raw"]), rigtest.temp_c(imu[-1]["temp_raw"])
        self.assertLess(last, first)
        self.assertLess(first, model_c)
        self.assertGreater(last, 25.3 + 19.7 * math.exp(-30 / 20), "a few seconds, not half a minute")

        port.write(rigtest.imu_stream_command(0))
        while True:
            f = port.read_frame()
            if f["kind"] == "ack" and f["command"] == 0x4D:
                break
        self.assertEqual(port.request(rigtest.baud_command(rigtest.BAUD_DEFAULT))["status"], rigtest.STATUS_OK)
        port.set_baud(rigtest.BAUD_DEFAULT)
        self.assertEqual(port.request(b"I")["kind"], "identity")
        port.close()
        rig.stop()
        self.assert_clean_stats(rig)
        self.assertEqual(rig.stats["baud_garbled"], 0, "both ends switched together")
        self.assertTrue(any(l.startswith("gyro-rig: uart 500000 baud") for l in rig.lines), rig.lines)


class Baud(RigTestCase):
    """The link: the switch, the fallback, a cut and a corrupt command, and
    frames cut and corrupted by a PC at the wrong speed."""

    def wait_line(self, rig, prefix, count=1, timeout=60.0):
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if sum(1 for l in list(rig.lines) if l.startswith(prefix)) >= count:
                return
            time.sleep(0.02)
        self.fail("no %d x '%s':\n%s" % (count, prefix, "\n".join(rig.lines)))

    def test_device_falls_back_to_115200_when_the_pc_goes_quiet(self):
        rig = self.start("--speed", "0", truth=False)
        port = rig.open()
        port.wait_calibrated()
        self.assertEqual(port.request(rigtest.baud_command(rigtest.BAUD_FAST))["status"], rigtest.STATUS_OK)
        port.set_baud(rigtest.BAUD_FAST)
        self.assertEqual(port.request(b"I")["kind"], "identity", "the device answers at 500000")
        # Quiet: 3 simulated seconds later the firmware is back at 115200
        # (U2X0, UBRR0 16: 117647 baud), its first speed after boot too.
        self.wait_line(rig, "gyro-rig: uart 117647 baud", count=2)
        port.s.reset_input_buffer()
        port.write(b"I")  # at 500000: the device reads 0x00, answers an unknown-byte Ack...
        raw = port.read_exact(14, timeout=1.0)
        frames, _ = rigtest.scan_frames(raw)
        self.assertEqual(frames, [], "...which reaches a PC at 500000 as garbage: %s" % raw.hex())
        port.set_baud(rigtest.BAUD_DEFAULT)
        time.sleep(0.1)
        port.s.reset_input_buffer()
        self.assertEqual(port.request(b"I")["kind"], "identity", "found again at 115200")
        port.close()
        rig.stop()
        self.assertGreater(rig.stats["baud_garbled"], 0)
        self.assertEqual(rig.stats["dropped"], 0)

    def test_cut_corrupt_and_unknown_speed_commands_keep_115200(self):
        rig = self.start("--speed", "0", truth=False)
        port = rig.open()
        port.wait_calibrated()
        cmd = bytearray(rigtest.baud_command(rigtest.BAUD_FAST))
        cmd[5] ^= 0x01
        ack = port.request(bytes(cmd))
        self.assertEqual(ack, {"kind": "ack", "command": 0x42, "status": 2}, "bad CRC-8")
        port.write(rigtest.baud_command(rigtest.BAUD_FAST)[:3])  # cut midway: 50 ms later, truncated
        ack = port.read_frame()
        self.assertEqual(ack, {"kind": "ack", "command": 0x42, "status": 3})
        ack = port.request(rigtest.baud_command(250000))
        self.assertEqual(ack, {"kind": "ack", "command": 0x42, "status": 4}, "not a speed of the firmware")
        self.assertEqual(port.request(b"I")["kind"], "identity", "still at 115200")
        port.close()
        rig.stop()
        self.assertFalse(any(l.startswith("gyro-rig: uart 500000") for l in rig.lines), rig.lines)
        self.assert_clean_stats(rig)
        self.assertEqual(rig.stats["baud_garbled"], 0)

    def test_a_pc_at_the_wrong_speed_sees_frames_cut_and_failing_their_crc(self):
        # Paced, so that the mismatch lasts well under the 3 s fallback.
        rig = self.start("--speed", "1", truth=False)
        port = rig.open()
        port.wait_calibrated()
        self.assertEqual(port.request(rigtest.baud_command(rigtest.BAUD_FAST))["status"], rigtest.STATUS_OK)
        port.set_baud(rigtest.BAUD_FAST)
        self.assertEqual(port.request(rigtest.imu_stream_command(2000))["status"], rigtest.STATUS_OK)
        time.sleep(0.2)
        port.write(b"T")  # the last valid command before the mismatch (fallback: 3 s after it)
        port.set_baud(rigtest.BAUD_DEFAULT)  # mid-stream: the frame on the line is cut
        time.sleep(0.02)
        port.s.reset_input_buffer()
        raw = b""
        end = time.monotonic() + 1.5  # paced: at most 1.5 simulated s
        while len(raw) < 19 * 40 and time.monotonic() < end:
            raw += port.s.read(max(1, port.s.in_waiting))
        self.assertGreater(len(raw), 19 * 10, "the stream went on")
        frames, skipped = rigtest.scan_frames(raw)
        self.assertLessEqual(len(frames), 1, "garbled frames fail their CRC (a chance match at most)")
        self.assertGreater(skipped, len(raw) - 40)
        port.set_baud(rigtest.BAUD_FAST)
        port.write(b"T")
        time.sleep(0.02)
        port.s.reset_input_buffer()
        raw = b""
        imu = []
        end = time.monotonic() + 2.0
        while len(imu) < 20 and time.monotonic() < end:
            raw += port.s.read(max(1, port.s.in_waiting))
            imu = [f for f in rigtest.scan_frames(raw)[0] if f["kind"] == "imu"]
        self.assertGreaterEqual(len(imu), 20, "whole frames again at the right speed")
        for a, b in zip(imu, imu[1:]):
            self.assertEqual(b["seq"], a["seq"] + 1)
        port.write(rigtest.imu_stream_command(0))
        port.close()
        rig.stop()
        self.assertGreater(rig.stats["baud_garbled"], 19 * 10)
        self.assertEqual(rig.stats["dropped"], 0)


class Unpaced(RigTestCase):
    def test_ten_simulated_seconds_unpaced(self):
        # Flat out, the rig must still reach its --duration on simulated time
        # and drop nothing. How fast it gets there is a benchmark
        # (bench/rig_speed.sh, bench/rig.md), not judged here: it depends on
        # the machine and on what else runs.
        rig = self.start("--speed", "0", "--duration", "10", truth=False)
        self.assertEqual(rig.wait(300), 0)
        self.assertAlmostEqual(rig.stats["sim_s"], 10.0, delta=0.01)
        self.assertEqual(rig.stats["dropped"], 0)


if __name__ == "__main__":
    unittest.main()
