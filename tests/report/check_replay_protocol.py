#!/usr/bin/env python3
"""Process-level tests of `gyro-report replay-protocol`.

Every recording is generated here from a seeded generator: a still sensor
with white rate noise of density N (deg/s/sqrt(Hz)) and a constant bias,
quantised to the firmware's int16 LSB at 131 LSB per deg/s, written as the
firmware's rate stream (docs/formats.md). At a 5 ms step with the
calibration samples 5 ms apart, each sample is an independent average of
the white noise over its slot, exactly the closed form's model without the
DLPF, so `gyro-report predict --no-dlpf` (the closed form of
gyro/prediction.h, datasheet N = 0.005) is the truth the replayed mean slope
per N must meet within 2 standard errors; the standard error times
sqrt(runs) must stay near the closed form's sd of one run, on a record and
on its first quarter (the SE shrinks as 1/sqrt(runs)). The windows, the
skipped ones, the errors and the record too short for an N are computed
here independently of the program.

Usage: check_replay_protocol.py --exe PATH/gyro-report CASE
"""
import json
import math
import os
import random
import sys

import reporttest as rt
from reporttest import check

STEP_US = 5000
LSB = 131.0
DENSITY = 0.005  # deg/s/sqrt(Hz): the datasheet's, what predict's default terms are
READINGS = 1000
INTERVAL_MS = 15
SAMPLES = (10, 100, 1000)


def path(name):
    return os.path.join(rt.TMP, name)


def run(*args, expect=0):
    p = rt.run(*args)
    check(p.returncode == expect, f"{' '.join(args)}: exit {p.returncode}, expected {expect}\n"
          f"stdout: {p.stdout[:2000]}\nstderr: {p.stderr[:2000]}")
    return p


def still_raw(slots, seed, step_us=STEP_US, bias_dps=0.4):
    """Raw LSB of a still white-noise sensor: per-sample sd N / sqrt(step)."""
    r = random.Random(seed)
    sd = DENSITY / math.sqrt(step_us * 1e-6)
    return [int(round((bias_dps + r.gauss(0.0, sd)) * LSB)) for _ in range(slots)]


def write_stream(name, raw, step_us=STEP_US, drop=(), lost=(), header=()):
    """The firmware's rate stream; slots in `drop` have no row (a gap),
    slots in `lost` a NaN rate (a lost frame); `header` more (key, value)
    lines."""
    p = path(name)
    with open(p, "w") as f:
        f.write(f"# gyro-drift rate stream v1\n# interval_us: {step_us}\n# sensitivity_lsb_per_dps: 131\n")
        for k, v in header:
            f.write(f"# {k}: {v}\n")
        f.write("seq,t_s,rate_dps,raw_lsb\n")
        for i, v in enumerate(raw):
            if i in drop:
                continue
            t = i * step_us * 1e-6
            if i in lost:
                f.write(f"{i},{t:.6f},nan,nan\n")
            else:
                f.write(f"{i},{t:.6f},{v / LSB:.6f},{v}\n")
    return p


def window_slots(n, readings=READINGS, interval_ms=INTERVAL_MS, cal_ms=5, step_us=STEP_US):
    return (n - 1) * (cal_ms * 1000 // step_us) + 1 + (readings - 1) * interval_ms * 1000 // step_us


def replay_json(*args):
    out = run("replay-protocol", *args, "--json", "-").stdout
    return json.loads(out)


def closed_form():
    """{N: (mean, sd)} from `gyro-report predict`'s closed form."""
    out = run("predict", "--samples", ",".join(map(str, SAMPLES)), "--no-dlpf", "--readings", str(READINGS),
              "--reading-interval-s", str(INTERVAL_MS / 1000), "--mc-runs", "0", "--json", "-").stdout
    j = json.loads(out)
    return {p["samples"]: (p["closed_form_mean_slope_dps"], p["closed_form_sd_slope_dps"]) for p in j["predictions"]}


def per_n(j):
    """{N: (runs, mean slope, SE)} from the replay's JSON."""
    out = {}
    for c in j["report"]["conditions"]:
        slopes = [r["slope"] for r in c["runs"]]
        se = c["standard_error"]["slope"] if c["standard_error"] else None
        out[c["samples"]] = (len(slopes), c["average"]["slope"], se)
    return out


def long_record(name, runs_at_largest_n, seed):
    slots = runs_at_largest_n * window_slots(max(SAMPLES))
    return write_stream(name, still_raw(slots, seed)), slots


def case_mean_slope_within_2_se_of_the_closed_form():
    p, _ = long_record("long.csv", 64, 4)
    cf = closed_form()
    j = replay_json(p, "--samples", ",".join(map(str, SAMPLES)), "--readings", str(READINGS))
    got = per_n(j)
    for n in SAMPLES:
        runs, mean, se = got[n]
        check(runs >= 64, f"N = {n}: {runs} runs, expected at least 64")
        check(abs(mean - cf[n][0]) <= 2 * se,
              f"N = {n}: replayed mean {mean:.6g} +- {se:.3g} is not within 2 SE of the closed form {cf[n][0]:.6g}")
    # The run sources say the file and the window; every window of the
    # largest N was replayed (no gap in this record).
    c = next(c for c in j["replay"]["conditions"] if c["samples"] == max(SAMPLES))
    check(c["windows"] == 64 and c["skipped_windows"] == 0, f"windows: {c}")
    cond = next(c for c in j["report"]["conditions"] if c["samples"] == max(SAMPLES))
    check(cond["runs"][2]["source"].startswith(p + ": window 3 (t = "), f"source: {cond['runs'][2]['source']}")
    # The paper's shapes: the text tables have Average and Standard error rows.
    text = run("replay-protocol", p, "--samples", "10,1000", "--readings", str(READINGS)).stdout
    for word in ("Average", "Standard error", "max_over_5_rounds", "reduction"):
        check(word.lower() in text.lower(), f"the text lacks {word!r}:\n{text[:3000]}")


def case_standard_error_shrinks_as_one_over_sqrt_runs():
    raw = still_raw(64 * window_slots(max(SAMPLES)), 7)
    whole = write_stream("whole.csv", raw)
    quarter = write_stream("quarter.csv", raw[:len(raw) // 4])
    cf = closed_form()
    args = ("--samples", ",".join(map(str, SAMPLES)), "--readings", str(READINGS))
    w, q = per_n(replay_json(whole, *args)), per_n(replay_json(quarter, *args))
    for n in SAMPLES:
        sd = cf[n][1]
        for label, (runs, _, se) in (("whole", w[n]), ("quarter", q[n])):
            check(abs(se * math.sqrt(runs) / sd - 1) < 0.4,
                  f"N = {n}, {label} ({runs} runs): SE {se:.4g} * sqrt(runs) is not within 40 % of the "
                  f"closed form's sd {sd:.4g}")
        ratio = q[n][2] / w[n][2]
        expect = math.sqrt(w[n][0] / q[n][0])
        check(abs(ratio / expect - 1) < 0.5, f"N = {n}: SE ratio quarter/whole {ratio:.3g}, expected ~{expect:.3g}")


def case_gaps_and_lost_slots_skip_windows_and_are_counted():
    n = 100
    ws = window_slots(n, readings=200)
    raw = still_raw(10 * ws, 3)
    drop = set(range(2 * ws + 5, 2 * ws + 9))  # a gap in window 3
    lost = {5 * ws + ws // 2, 5 * ws + ws // 2 + 1, 7 * ws}  # window 6 twice, window 8 once
    p = write_stream("gappy.csv", raw, drop=drop, lost=lost)
    j = replay_json(p, "--samples", str(n), "--readings", "200")
    c = j["replay"]["conditions"][0]
    check(c["windows"] == 10 and c["skipped_windows"] == 3 and c["runs"] == 7, f"windows: {c}")
    f = j["replay"]["files"][0]
    check(f["gap_slots"] == 4 and f["lost_slots"] == 3, f"file counts: {f}")
    sources = [r["source"] for r in j["report"]["conditions"][0]["runs"]]
    windows = [int(s.split(": window ")[1].split(" ")[0]) for s in sources]
    check(windows == [1, 2, 4, 5, 7, 9, 10], f"replayed windows {windows}")
    text = run("replay-protocol", p, "--samples", str(n), "--readings", "200").stdout
    check("skipped" in text, f"the text does not say skipped:\n{text}")
    # Half overlap: windows every half window, the gap's neighbours skipped too.
    jh = replay_json(p, "--samples", str(n), "--readings", "200", "--overlap", "half")
    ch = jh["replay"]["conditions"][0]
    half = (ws + 1) // 2
    starts = range(0, 10 * ws - ws + 1, half)
    bad = sorted(drop | lost)
    expect_skipped = sum(1 for s in starts if any(s <= b < s + ws for b in bad))
    check(ch["windows"] == len(starts) and ch["skipped_windows"] == expect_skipped,
          f"half overlap: {ch['windows']} windows / {ch['skipped_windows']} skipped, "
          f"expected {len(starts)} / {expect_skipped}")


def case_calibration_interval_off_the_step_is_an_error():
    p = write_stream("two_ms.csv", still_raw(5000, 1, step_us=2000), step_us=2000)
    e = run("replay-protocol", p, "--samples", "10", "--readings", "100", expect=1).stderr
    check("--calibration-interval-ms 5" in e and "not a multiple of the recording's step (2 ms)" in e
          and "possible: 2, 4, 6, 8, 10, 12, ... 60 ms" in e, f"the error does not say what to do: {e}")
    run("replay-protocol", p, "--samples", "10", "--readings", "100", "--calibration-interval-ms", "4")
    e = run("replay-protocol", p, "--calibration-interval-ms", "4.0005", expect=2).stderr
    check("whole number of microseconds" in e, e)


def case_record_too_short_for_an_n_says_so():
    p = write_stream("short.csv", still_raw(window_slots(10, readings=200) * 3, 5))
    proc = run("replay-protocol", p, "--samples", "10,2000", "--readings", "200", "--json", "-")
    j = json.loads(proc.stdout)
    by_n = {c["samples"]: c for c in j["replay"]["conditions"]}
    check(by_n[10]["runs"] == 3 and by_n[10]["too_short"] is None, f"N = 10: {by_n[10]}")
    check(by_n[2000]["runs"] == 0 and "N = 2000: the record" in by_n[2000]["too_short"]
          and "shorter than one run" in by_n[2000]["too_short"], f"N = 2000: {by_n[2000]}")
    check("N = 2000: the record" in proc.stderr, f"stderr does not say it: {proc.stderr}")
    check([c["samples"] for c in j["report"]["conditions"]] == [10], "the tables hold an N without runs")
    e = run("replay-protocol", p, "--samples", "2000", "--readings", "200", expect=1).stderr
    check("no N has a run" in e, e)


def case_figures_with_the_predict_band_from_the_recordings_fit():
    p = write_stream("fig.csv", still_raw(20 * window_slots(100, readings=400), 12))
    fit = path("fit.json")
    run("allan", p, "--json", fit)
    figs = path("figs")
    args = ("--samples", "10,100", "--readings", "400", "--allan-json", fit)
    proc = run("replay-protocol", p, *args, "--plots", figs, "--plot-format", "svg", "--json", "-")
    j = json.loads(proc.stdout)
    pred = j["prediction"]
    check(pred["model"] == "Allan fit" and [r["samples"] for r in pred["slopes"]] == [10, 100],
          f"prediction: {pred}")
    check(pred["readings"] == 400 and abs(pred["reading_interval_s"] - 0.015) < 1e-12
          and abs(pred["sample_interval_s"] - 0.005) < 1e-12, f"the prediction is not of the replayed protocol: {pred}")
    for stem in ("average_slope", "max_slope"):
        svg = open(os.path.join(figs, stem + ".svg")).read()
        check("<svg" in svg and len(svg) > 1000, f"{stem}.svg is no figure")
    check("wrote 2 figure files" in proc.stderr, proc.stderr)
    # The text's prediction table compares the maximum over R rounds.
    text = run("replay-protocol", p, *args, "--predict").stdout
    check("predicted_max_of_5" in text, text[-2000:])


def same_numbers(a, b, where="prediction", skip=("source",)):
    """a and b equal, numbers within 1e-12 relative, keys in `skip` left out."""
    if isinstance(a, dict):
        check(isinstance(b, dict) and set(a) == set(b), f"{where}: keys {sorted(a)} != {sorted(b)}")
        for k in a:
            if k not in skip:
                same_numbers(a[k], b[k], f"{where}.{k}", skip)
    elif isinstance(a, list):
        check(isinstance(b, list) and len(a) == len(b), f"{where}: lengths differ: {a} / {b}")
        for i, (x, y) in enumerate(zip(a, b)):
            same_numbers(x, y, f"{where}[{i}]", skip)
    elif isinstance(a, float) or isinstance(b, float):
        check(isinstance(a, (int, float)) and isinstance(b, (int, float))
              and abs(a - b) <= 1e-12 * max(abs(a), abs(b)), f"{where}: {a!r} != {b!r}")
    else:
        check(a == b, f"{where}: {a!r} != {b!r}")


def predict_json(files, *args):
    return replay_json(*files, "--samples", "10,100", "--readings", "400", "--predict", *args)["prediction"]


def check_fit_is_allans(files, replay_args=(), allan_args=(), name="fit"):
    """replay-protocol --predict without a model predicts from the terms
    'gyro-report allan FILE... --json' fits: the same prediction as with
    --allan-json of allan's JSON, its source the recordings."""
    fit = path(name + ".json")
    run("allan", *files, *allan_args, "--json", fit)
    own = predict_json(files, *replay_args)
    given = predict_json(files, *replay_args, "--allan-json", fit)
    check(own["model"] == "Allan fit" and own["source"] == f"fitted ({', '.join(files)})",
          f"the default prediction is not from the recordings' fit: {own['model']} / {own['source']}")
    check(given["source"] == f"fitted ({fit})", given["source"])
    same_numbers(own, given)
    return own


def case_predict_defaults_to_the_recordings_own_fit():
    ws = window_slots(100, readings=400)
    a = write_stream("own_a.csv", still_raw(12 * ws, 21))
    b = write_stream("own_b.csv", still_raw(8 * ws, 22), lost={500, 501})
    own = check_fit_is_allans([a])
    check_fit_is_allans([a, b], name="fit_ab")
    # The model is the recording's, not the datasheet's.
    sheet = predict_json([a], "--rig-model")
    check(sheet["model"] == "rig model", sheet["model"])
    check(own["slopes"][0]["closed_form_mean_slope_dps"] != sheet["slopes"][0]["closed_form_mean_slope_dps"],
          "the fitted prediction equals the rig model's")
    text = run("replay-protocol", a, "--samples", "10,100", "--readings", "400", "--predict").stdout
    check(f"fitted ({a})" in text, f"the text does not say where the terms come from:\n{text[-2500:]}")
    # --plots without a model: the figures from the same fit.
    figs = path("own_figs")
    proc = run("replay-protocol", a, "--samples", "10,100", "--readings", "400", "--plots", figs,
               "--plot-format", "svg", "--json", "-")
    same_numbers(json.loads(proc.stdout)["prediction"], own, skip=())
    check(os.path.exists(os.path.join(figs, "average_slope.svg")), "no Fig. 8")
    # A record with runs but too short for the fit says so and what to give instead.
    tiny = write_stream("tiny.csv", still_raw(6, 23))
    tiny_args = ("--samples", "1", "--readings", "2", "--interval-ms", "5")
    e = run("replay-protocol", tiny, *tiny_args, "--predict", expect=1).stderr
    check(tiny in e and "noise fit" in e and "--allan-json" in e and "--rig-model" in e, e)
    run("replay-protocol", tiny, *tiny_args, "--predict", "--rig-model")


def case_predict_fit_takes_the_filter_as_allans():
    # A stream that states a 5 Hz DLPF (DLPF_CFG 6): allan fits its white
    # term with the filter's shape below the bend (9.47/5 = 1.9 s), and so
    # does the prediction's own fit.
    ws = window_slots(100, readings=400)
    a = write_stream("dlpf6.csv", still_raw(12 * ws, 24), header=[("dlpf_cfg", "6"), ("dlpf_bandwidth_hz", "5")])
    fit = path("dlpf6_fit.json")
    run("allan", a, "--json", fit)
    with open(fit) as f:
        filt = json.load(f)["fit"]["filter"]
        check(filt is not None and filt["bandwidth_hz"] == 5 and filt["below_bend"] == "filtered_white_shape",
              f"allan did not fit with the filter's shape: {filt}")
    check_fit_is_allans([a], name="fit_dlpf6")


def foreign_pair(raw, drop=(), lost=()):
    """The same samples as a t_s,rate_dps CSV and as another logger's
    recording: semicolons, a Unix time in ms, the rate in rad/s in a
    second rate column gz beside gx."""
    plain, foreign = path("plain.csv"), path("foreign.csv")
    epoch_ms = 1700000000000
    with open(plain, "w") as f, open(foreign, "w") as g:
        f.write("t_s,rate_dps\n")
        g.write("# logger export\nstamp_ms;gx;gz\n")
        for i, v in enumerate(raw):
            if i in drop:
                continue
            ms = i * STEP_US // 1000
            if i in lost:
                f.write(f"{ms / 1000:.6f},nan\n")
                g.write(f"{epoch_ms + ms};0.01;nan\n")
            else:
                f.write(f"{ms / 1000:.6f},{v / LSB:.6f}\n")
                g.write(f"{epoch_ms + ms};0.01;{v / LSB * math.pi / 180!r}\n")
    return plain, foreign


FOREIGN = ("--time-column", "stamp_ms", "--time-unit", "ms", "--rate-column", "gz", "--rate-unit", "rad/s")


def case_foreign_csv_replays_as_the_equivalent_t_s_rate_dps_file():
    ws = window_slots(100, readings=200)
    raw = still_raw(10 * ws, 31)
    drop = set(range(3 * ws + 2, 3 * ws + 6))
    lost = {6 * ws + 7}
    plain, foreign = foreign_pair(raw, drop, lost)
    args = ("--samples", "10,100", "--readings", "200")
    jp = replay_json(plain, *args)
    jf = replay_json(foreign, *args, *FOREIGN)
    check([c["windows"] for c in jf["replay"]["conditions"]] == [c["windows"] for c in jp["replay"]["conditions"]]
          and [c["skipped_windows"] for c in jf["replay"]["conditions"]]
          == [c["skipped_windows"] for c in jp["replay"]["conditions"]], f"windows differ: {jf['replay']}")
    ff, fp = jf["replay"]["files"][0], jp["replay"]["files"][0]
    check((ff["step_us"], ff["slots"], ff["gap_slots"], ff["lost_slots"]) == (5000, len(raw), 4, 1)
          and (fp["step_us"], fp["slots"], fp["gap_slots"], fp["lost_slots"]) == (5000, len(raw), 4, 1),
          f"files: {ff} / {fp}")
    check(ff["resample_s"] is None, f"not resampled: {ff}")
    for cp, cf in zip(jp["report"]["conditions"], jf["report"]["conditions"]):
        check(len(cp["runs"]) == len(cf["runs"]) > 0, f"N = {cp['samples']}: runs differ")
        for rp, rf in zip(cp["runs"], cf["runs"]):
            check((rp["slope"], rp["intercept"]) == (rf["slope"], rf["intercept"]),
                  f"N = {cp['samples']}: {rp} != {rf}")
            check(rf["source"].startswith(foreign + ": window "), rf["source"])
    # The prediction from the foreign file's own fit is allan's with the same options.
    check_fit_is_allans([foreign], FOREIGN, FOREIGN, name="fit_foreign")
    # Errors as allan gives them.
    e = run("replay-protocol", foreign, *FOREIGN[:4], "--rate-column", "gx,gz", expect=2).stderr
    check("--rate-column" in e and "one rate column" in e, e)
    e = run("replay-protocol", foreign, *FOREIGN[:4], "--rate-column", "yaw", expect=1).stderr
    check(foreign in e and "yaw" in e and "gz" in e, f"the missing column's error does not name the columns: {e}")
    e = run("replay-protocol", foreign, "--time-column", "stamp_ms", "--time-unit", "h", expect=2).stderr
    check("--time-unit" in e, e)
    e = run("replay-protocol", foreign, *FOREIGN[:6], "--rate-unit", "furlong", expect=2).stderr
    check("--rate-unit" in e, e)
    e = run("replay-protocol", foreign, *FOREIGN[:6], "--rate-unit", "lsb:100", expect=1).stderr
    check("FS_SEL" in e, e)
    e = run("replay-protocol", foreign, expect=1).stderr
    check("--time-column" in e and "--rate-column" in e, f"no hint for another logger's file: {e}")


def bursty(n_bins, empty, seed, bin_s=STEP_US * 1e-6):
    """A logger reading in bursts: bins of bin_s from the first timestamp,
    bin k holding 3 samples at 0, 1.9 and 4.1 ms into it (none for k in
    `empty`), their rates v - 0.9, v + 0.2, v + 0.7 LSB: each alone rounds
    off v, their mean is v. Returns the file and each bin's v (None: empty)."""
    r = random.Random(seed)
    sd = DENSITY / math.sqrt(bin_s)
    p = path("bursty.csv")
    want = []
    with open(p, "w") as f:
        f.write("t_s,rate_dps\n")
        for k in range(n_bins):
            if k in empty:
                want.append(None)
                continue
            v = int(round((0.3 + r.gauss(0.0, sd)) * LSB))
            want.append(v)
            for off, d in ((0.0, -0.9), (0.0019, 0.2), (0.0041, 0.7)):
                f.write(f"{k * bin_s + off:.7f},{(v + d) / LSB!r}\n")
    return p, want


def case_bursty_recording_with_resample_replays_on_the_bins():
    n = 100
    ws = window_slots(n, readings=200)
    empty = {2 * ws + 10, 2 * ws + 11, 5 * ws + 3, 8 * ws - 1}  # windows 3, 6 and 8
    p, want = bursty(10 * ws, empty, 41)
    args = ("--samples", str(n), "--readings", "200")
    e = run("replay-protocol", p, *args, expect=1).stderr
    check("--resample" in e, f"irregular timestamps without --resample: {e}")
    j = replay_json(p, *args, "--resample", "0.005")
    f = j["replay"]["files"][0]
    check((f["step_us"], f["slots"], f["gap_slots"], f["lost_slots"], f["resample_s"])
          == (5000, 10 * ws, len(empty), 0, 0.005), f"the bins: {f}")
    c = j["replay"]["conditions"][0]
    check(c["windows"] == 10 and c["skipped_windows"] == 3 and c["runs"] == 7, f"windows: {c}")
    # The same runs as the regular stream of the bins' means, the empty bins dropped rows.
    stream = write_stream("bins.csv", [v or 0 for v in want], drop=empty)
    js = replay_json(stream, *args)
    got = [(r["slope"], r["intercept"]) for r in j["report"]["conditions"][0]["runs"]]
    expect = [(r["slope"], r["intercept"]) for r in js["report"]["conditions"][0]["runs"]]
    check(got == expect, f"the resampled runs are not the bins' runs:\n{got}\n{expect}")
    # The prediction's fit is allan --resample's.
    check_fit_is_allans([p], ("--resample", "0.005"), ("--resample", "0.005"), name="fit_bursty")
    for bad_s in ("0", "-1", "x", "0.0000005"):
        e = run("replay-protocol", p, *args, "--resample", bad_s, expect=2).stderr
        check("--resample" in e, e)


def case_irregular_timestamps_and_usage():
    p = path("irregular.csv")
    with open(p, "w") as f:
        f.write("t_s,rate_dps\n0,0.1\n0.001,0.1\n0.0025,0.1\n0.003,0.1\n")
    e = run("replay-protocol", p, expect=1).stderr
    check("off the 1 ms grid" in e and "--resample" in e, e)
    run("replay-protocol", expect=2)
    run("replay-protocol", p, "--overlap", "third", expect=2)
    h = " ".join(run("replay-protocol", "--help").stdout.split())
    for opt in ("--samples", "--readings", "--interval-ms", "--calibration-interval-ms", "--overlap", "--frame",
                "--rounds", "--json", "--time-column", "--time-unit", "--rate-column", "--rate-unit", "--resample"):
        check(opt in h, f"--help lacks {opt}")
    check("replay-protocol" in run("--help").stdout, "the main --help does not list replay-protocol")


if __name__ == "__main__":
    sys.exit(rt.main(__doc__, globals(), timeout_s=300, tmp_prefix="replay_protocol_"))
