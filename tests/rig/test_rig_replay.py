"""gyro-report replay-protocol against a live run on the virtual rig: a
1 kHz rate stream (S) recorded while a live run (C with N samples 5 ms
apart, then an extended reading every reading interval) runs on the same
simulated sensor, one line, one firmware. The stream has no slot skipped
over the run (checked), one a 1 kHz sensor sample; the replayed run over
the live run's window must match the live slope within what the sample
timing alone explains. On this rig the stream's slots are read next to the
sensor's output update, so about a quarter of them hold the next sample
(measured against the truth log and accounted for below), and the
calibration samples the firmware read at its own ticks are a slot or its
neighbour.

The bound. The live reading k is taken at device time t_k (the frame's
t_us) instead of T_k = t_c + k I (t_c: the time of the N-th calibration
sample, I the reading interval), the replayed one at exactly T_k, from the
same samples with the same integer arithmetic. Their yaws differ by the
samples between T_k and t_k, by where a 1 ms sample's hold starts and ends
relative to the firmware's loop passes (at most one sample at each end),
and by the bias: the firmware reads its N calibration samples at its own
5 ms ticks, the stream at its slots, so where a tick falls next to the
sensor's 1 kHz update a calibration sample is the slot's neighbour; the
two bias sums differ by dS LSB (measured), the bias by dS / (131 N) deg/s,
integrated over the run. So
    |dy_k| <= R (|t_k - T_k| + 2 h) + dS / (131 N) (T_k - t_c + |t_k - T_k|) + 2e-6 deg,
R the largest |raw - bias| / 131 over the window (deg/s), h = 1 ms, 2e-6
the two micro-degree roundings, plus, where the stream's slots hold a
neighbour sample instead of the one the firmware integrated (the same
phase effect, found against the truth log), the signed sum of their
differences up to reading k, for 1 ms each; and, the slope being
sum_k c_k |y_k| with c_k = (T_k - mean T) / S_TT, both fitted on T_k - t_c,
    |slope_live - slope_replay| <= sum_k |c_k| |dy_k|.
The samples' device times come from the rig's truth log (the sample clock
the firmware's micros() runs on, docs/rig.md), aligned to the stream by
value.
Run: GYRO_RIG=... GYRO_FIRMWARE_ELF=... GYRO_REPORT=... /usr/bin/python3 -m
unittest tests/rig/test_rig_replay.py (ctest rig_ReplayProtocol does it)."""

import json
import os
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rigtest  # noqa: E402
from rigtest import Rig, calibrate_command  # noqa: E402

REPORT = os.environ.get("GYRO_REPORT", "gyro-report")
LSB_PER_DPS = 131.0
N = 100
STRIDE = 5  # 5 ms calibration samples on the 1 kHz sample clock
READINGS = 400
INTERVAL_S = 0.015
STEP_S = 0.001


def fit_slope(t, y):
    mt, my = sum(t) / len(t), sum(y) / len(y)
    stt = sum((a - mt) ** 2 for a in t)
    return sum((a - mt) * (b - my) for a, b in zip(t, y)) / stt


def spread_mlsb(values):
    """The firmware's spread: floor(sqrt(floor(sample variance * 1e6))), exact."""
    n, s, ss = len(values), sum(values), sum(v * v for v in values)
    num, den = n * ss - s * s, n * (n - 1)
    var_x1e6 = (num // den) * 1000000 + (num % den) * 1000000 // den
    r = int(var_x1e6 ** 0.5)
    while r * r > var_x1e6:
        r -= 1
    while (r + 1) * (r + 1) <= var_x1e6:
        r += 1
    return r


class ReplayProtocol(unittest.TestCase):
    def test_a_replayed_run_over_a_live_runs_window_matches_its_slope(self):
        rig = Rig("--speed", "1", seed=11)  # paced: the readings come within a few ms of their time
        self.addCleanup(rig.cleanup)
        port = rig.open()
        port.wait_calibrated()
        stream = {}  # seq -> raw
        last_seq = [-1]

        def next_other(timeout=10.0):
            """The next frame that is no RateFrame; RateFrames go to `stream`."""
            while True:
                f = port.read_frame(timeout)
                if f["kind"] != "rate":
                    return f
                stream[f["seq"]] = f["raw_z"]
                last_seq[0] = f["seq"]

        port.write(rigtest.stream_command(1000))
        self.assertEqual(next_other()["status"], rigtest.STATUS_OK)
        port.write(calibrate_command(N, 5000))
        self.assertEqual(next_other()["status"], rigtest.STATUS_OK)
        cal = next_other(timeout=30)
        self.assertEqual((cal["kind"], cal["status"]), ("calibration", rigtest.STATUS_OK))
        s_cal = last_seq[0]  # the last slot before the CalibrationFrame: about t_c
        frames = []
        for k in range(READINGS):
            while last_seq[0] < s_cal + round(k * INTERVAL_S / STEP_S) + 1:
                f = port.read_frame(10.0)
                self.assertEqual(f["kind"], "rate")
                stream[f["seq"]] = f["raw_z"]
                last_seq[0] = f["seq"]
            port.write(b"X")
            frames.append(next_other())
        port.write(rigtest.stream_command(0))
        while next_other()["kind"] != "ack":
            pass
        port.close()
        rig.stop()
        truth = rig.truth_rows()

        # Every slot of the run is in the stream (none skipped, none lost).
        last = max(stream)
        self.assertEqual(sorted(stream), list(range(last + 1)), "the stream has gaps")
        raw = [stream[k] for k in range(last + 1)]
        # The calibration's N-th sample: the firmware read it at its own 5 ms
        # tick, just before the CalibrationFrame; the stream saw that sensor
        # sample in slot s_cal or s_cal + 1 (each read takes the sensor's
        # latest 1 kHz output). Of the candidates, the slot whose every 5th
        # predecessor sums closest to the firmware's bias_sum: the rest is
        # the calibration ticks' phase against the slots, part of the bound.
        def cal_sum(i):
            return sum(raw[i - STRIDE * k] for k in range(N))

        c = min((s_cal - 1, s_cal, s_cal + 1), key=lambda i: abs(cal_sum(i) - cal["bias_sum"]))
        d_sum = abs(cal_sum(c) - cal["bias_sum"])
        self.assertLessEqual(d_sum, 2 * N // 10, "the stream's calibration slots are not the firmware's samples")
        start = c - STRIDE * (N - 1)
        end = c + round((READINGS - 1) * INTERVAL_S / STEP_S)
        self.assertLess(end + 2, last, "the stream ends before the live run")
        # The samples the firmware integrated: the truth log's, one row per
        # sensor sample it read. A stream slot holds the sensor's latest
        # output at the slot's read; where that read falls next to the 1 kHz
        # update (here it does), a slot holds the next sample instead, and
        # that sample shows twice in the stream. Align the stream to the
        # truth log at the offset most slots agree with; the replay's yaw
        # then differs from the firmware's samples' by exactly the signed sum
        # of (slot - sample) over the slots integrated, for 1 ms each.
        tr = [r[2] for r in truth]
        probe = range(c + 1, end + 1)

        def agree(o):
            return sum(1 for s in probe if 0 <= s + o < len(tr) and tr[s + o] == raw[s])

        o = max(range(-c - 1, len(tr) - end - 1), key=agree)
        self.assertGreater(agree(o), 0.5 * len(probe), "the stream does not align with the truth log")
        t_c = truth[c + 1 + o][0] - STEP_S
        slot_err_before = [0]
        for s in probe:
            slot_err_before.append(slot_err_before[-1] + raw[s] - tr[s + o])
        neighbours = len(probe) - agree(o)
        late = [f["t_us"] / 1e6 - (t_c + k * INTERVAL_S) for k, f in enumerate(frames)]
        t = [k * INTERVAL_S for k in range(READINGS)]
        slope_live = fit_slope(t, [abs(f["yaw_deg"]) for f in frames])

        # The recording from the window's first slot on, as a rate stream.
        with tempfile.TemporaryDirectory(prefix="gyro-rig-replay-") as d:
            rec = os.path.join(d, "stream.csv")
            with open(rec, "w") as f:
                f.write("# gyro-drift rate stream v1\n# interval_us: 1000\n# sensitivity_lsb_per_dps: 131\n")
                f.write("seq,t_s,rate_dps,raw_lsb\n")
                for s, v in enumerate(raw[start:]):
                    f.write("%d,%.6f,%.6f,%d\n" % (s, s * STEP_S, v / LSB_PER_DPS, v))
            p = subprocess.run([REPORT, "replay-protocol", rec, "--samples", str(N), "--readings", str(READINGS),
                                "--interval-ms", "15", "--calibration-interval-ms", "5", "--json", "-"],
                               capture_output=True, text=True, timeout=120)
            self.assertEqual(p.returncode, 0, p.stderr)
            run = json.loads(p.stdout)["report"]["conditions"][0]["runs"][0]
        self.assertTrue(run["source"].endswith("window 1 (t = 0.000..%.3f s)" % ((end - start) * STEP_S)),
                        run["source"])
        slope_replay = run["slope"]

        bias = cal["bias_sum"] / N
        r_max = max(abs(v - bias) for v in raw[c:end + 3]) / LSB_PER_DPS
        mt = sum(t) / len(t)
        stt = sum((a - mt) ** 2 for a in t)
        d_bias = d_sum / (LSB_PER_DPS * N)  # deg/s between the two bias estimates
        bound = sum(abs((tk - mt) / stt) * (r_max * (abs(lk) + 2 * STEP_S) + d_bias * (tk + abs(lk)) + 2e-6
                                            + abs(slot_err_before[round(tk / STEP_S)]) / LSB_PER_DPS * STEP_S)
                    for tk, lk in zip(t, late))
        diff = abs(slope_live - slope_replay)
        print("live slope %.6f, replayed %.6f deg/s: |diff| %.2e <= bound %.2e (R %.3f deg/s, readings "
              "%.2f..%.2f ms off, bias sums %d LSB apart, %d slots a neighbour)" % (
                  slope_live, slope_replay, diff, bound, r_max, 1e3 * min(late), 1e3 * max(late), d_sum,
                  neighbours),
              file=sys.stderr)
        self.assertLessEqual(diff, bound)
        # The bound means something: well below the slopes the paper tells
        # apart (0.0198 deg/s at N = 10 down to 0.0033 at N = 1000; a still
        # run's slope here is a few 0.001 deg/s). It grows with how late the
        # readings come (a loaded machine), hence the margin.
        self.assertLess(bound, 0.005)


if __name__ == "__main__":
    unittest.main()
