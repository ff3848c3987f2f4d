#!/usr/bin/python3
"""Process-level tests of gyro-report: runs the real program on the fixtures
and checks its JSON (1e-9 relative against the exact expected values written
by tests/fixtures/generate.py), its tables, --rounds on the paper's CSV, its
CSV and Markdown files, its notes, error messages and exit codes.

    check_report.py --exe build/.../gyro-report --fixtures tests/fixtures CASE

Standard library only (Debian's /usr/bin/python3). Exit 0 when the case
passes; otherwise a message saying what differed.
"""

import csv
import io
import json
import math
import os
import subprocess
import sys
import tempfile

import reporttest as rt
from reporttest import Failure, check, run, run_ok

REL = 1e-9


def load(name):
    with open(os.path.join(rt.FIX, name)) as f:
        return json.load(f)


def close(got, want, path):
    check(isinstance(got, (int, float)) and not isinstance(got, bool), f"{path}: expected a number, got {got!r}")
    tol = REL * abs(want) if want != 0 else 1e-15
    check(abs(got - want) <= tol, f"{path}: got {got!r}, expected {want!r} (relative 1e-9)")


def compare(got, want, path="$"):
    """Same keys, same strings/ints/nulls, numbers within 1e-9 relative."""
    if isinstance(want, dict):
        check(isinstance(got, dict), f"{path}: expected an object, got {got!r}")
        check(set(got) >= set(want), f"{path}: missing keys {sorted(set(want) - set(got))}")
        extra = set(got) - set(want)
        check(not extra, f"{path}: unexpected keys {sorted(extra)}")
        for k in want:
            compare(got[k], want[k], f"{path}.{k}")
    elif isinstance(want, list):
        check(isinstance(got, list) and len(got) == len(want),
              f"{path}: expected a list of {len(want)}, got {got!r:.200}")
        for i, (g, w) in enumerate(zip(got, want)):
            compare(g, w, f"{path}[{i}]")
    elif want is None or isinstance(want, (str, bool)):
        check(got == want, f"{path}: got {got!r}, expected {want!r}")
    elif isinstance(want, int) and not isinstance(want, bool) and path.split(".")[-1] in (
            "samples", "round", "points", "from_samples", "to_samples"):
        check(got == want and isinstance(got, int), f"{path}: got {got!r}, expected the integer {want!r}")
    else:
        close(got, want, path)


def json_of(*args):
    out, err = run_ok(*args, "--json", "-")
    try:
        return json.loads(out), err
    except json.JSONDecodeError as e:
        raise Failure(f"--json - is not valid JSON ({e}):\n{out[:500]}")


# --- cases ---------------------------------------------------------------------

def case_json_campaign():
    got, err = json_of("campaign")
    compare(got, load("campaign.expected.json"))
    check("campaign/n10/r4.csv.partial" in err and "--include-partial" in err,
          f"the skipped .partial file is not noted on stderr:\n{err}")
    # the one-run condition: standard_error is null
    check(got["conditions"][-1]["standard_error"] is None, "one-run condition: standard_error is not null")


def case_json_partial():
    got, err = json_of("campaign", "--include-partial")
    compare(got, load("campaign.expected_partial.json"))
    check("skipping" not in err, f"--include-partial still skips:\n{err}")


def case_json_target():
    got, _ = json_of("campaign", "--target-deg", "0.5")
    compare(got, load("campaign.expected_target.json"))


def case_json_file_equals_stdout():
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "r.json")
        out, _ = run_ok("campaign/n100", "campaign/n10/z_first.csv", "--json", path)
        check("Drift error fit, N = 10" in out, "tables are not on stdout when --json writes a file")
        with open(path) as f:
            in_file = json.load(f)
    on_stdout, _ = json_of("campaign/n100", "campaign/n10/z_first.csv")
    check(in_file == on_stdout, "--json FILE and --json - differ")
    check([c["samples"] for c in in_file["conditions"]] == [10, 100], "PATH files and directories mixed")


def case_truncated_warning():
    got, err = json_of("truncated")
    compare(got, load("truncated.expected.json"))
    check("truncated/run.csv:504" in err and "warning" in err,
          f"the dropped last line is not warned about with file:line:\n{err}")


def paper_rounds():
    rounds = {}
    with open(os.path.join(rt.FIX, "paper", "regression_rounds.csv")) as f:
        for row in csv.DictReader(f):
            rounds.setdefault(int(row["samples"]), []).append(row)
    return rounds


def case_rounds_paper():
    got, _ = json_of("--rounds", "paper/regression_rounds.csv")
    conds = {c["samples"]: c for c in got["conditions"]}
    check(sorted(conds) == [10, 50, 100, 500, 1000], f"conditions {sorted(conds)}")
    with open(os.path.join(rt.FIX, "paper", "regression_summary.csv")) as f:
        summary = list(csv.DictReader(f))
    check(len(summary) == 10, "paper summary rows")
    for row in summary:
        c = conds[int(row["samples"])]
        block = c["average"] if row["statistic"] == "average" else c["standard_error"]
        for key, col in (("intercept", "intercept_deg"), ("slope", "slope_deg_per_s"), ("r2", "r2")):
            check(abs(block[key] - float(row[col])) <= 1e-4 + 1e-12,
                  f"N={row['samples']} {row['statistic']} {key}: {block[key]} vs the paper's {row[col]}")
    for n, rows in paper_rounds().items():
        want = max(float(r["slope_deg_per_s"]) for r in rows)
        close(conds[n]["max_slope"], want, f"N={n} max_slope")
        for run_ in conds[n]["runs"]:
            check("points" not in run_ and "source" not in run_, f"--rounds run has points/source: {run_}")
        check([r["round"] for r in conds[n]["runs"]] == [1, 2, 3, 4, 5], f"N={n} rounds not sorted")
    red = got["reduction"]
    check(red["from_samples"] == 10 and red["to_samples"] == 1000, f"reduction between {red}")
    check(round(red["average_slope_percent"], 2) == 83.22, f"average reduction {red['average_slope_percent']}")
    check(round(red["max_slope_percent"], 2) == 90.73, f"max reduction {red['max_slope_percent']}")
    check(conds[10]["max_slope"] == 0.0755 and conds[1000]["max_slope"] == 0.007, "headline maximum slopes")
    # the text report: the reductions and the note on the paper's rounded 83.33 %
    out, _ = run_ok("--rounds", "paper/regression_rounds.csv")
    check("83.22 %" in out and "90.73 %" in out, f"reductions not in the text report:\n{out[-600:]}")
    check("83.33 %" in out and "Note" in out, f"no note on the paper's 83.33 %:\n{out[-600:]}")
    check("0.0366" in out and "0.0223" in out and "0.9891" in out, "N=10 Average/Standard error rows")


def case_rounds_one_condition():
    got, _ = json_of("--rounds", "rounds/one_condition.csv")
    compare(got, load("one_condition.expected.json"))
    check("reduction" not in got, "reduction present with one condition")
    out, _ = run_ok("--rounds", "rounds/one_condition.csv")
    check("Reduction" not in out, "text report shows a reduction with one condition")


def table_of(out, samples):
    """The lines of the table for one N in the text report."""
    lines = out.splitlines()
    start = next(i for i, l in enumerate(lines) if l.startswith(f"Drift error fit, N = {samples} "))
    block = []
    for l in lines[start + 3:]:
        if not l.strip():
            break
        block.append(l.split())
    return block


def case_text_tables():
    out, _ = run_ok("campaign")
    want = load("campaign.expected.json")
    for cond in want["conditions"]:
        rows = table_of(out, cond["samples"])
        check(len(rows) == len(cond["runs"]) + 2, f"N={cond['samples']}: {len(rows)} rows")
        for row, r in zip(rows, cond["runs"]):
            check(row[0] == str(r["round"]), f"N={cond['samples']}: rows not in round order: {row}")
            for cell, key in zip(row[1:4], ("intercept", "slope", "r2")):
                check(abs(float(cell) - r[key]) <= 0.5e-4 + 1e-12, f"N={cond['samples']} round {r['round']} {key}: "
                      f"{cell} vs {r[key]}")
            check(row[4] == str(r["points"]) and row[5] == r["source"], f"points/source cells: {row}")
        avg = rows[-2]
        check(avg[0] == "Average", f"no Average row: {avg}")
        for cell, key in zip(avg[1:4], ("intercept", "slope", "r2")):
            check(abs(float(cell) - cond["average"][key]) <= 0.5e-4 + 1e-12, f"Average {key}: {cell}")
        se = rows[-1]
        check(se[:2] == ["Standard", "error"], f"no Standard error row: {se}")
        if cond["standard_error"] is None:
            check(se[2:] == ["-", "-", "-"], f"one-run Standard error row: {se}")
        else:
            for cell, key in zip(se[2:5], ("intercept", "slope", "r2")):
                check(abs(float(cell) - cond["standard_error"][key]) <= 0.5e-4 + 1e-12, f"SE {key}: {cell}")
    check("Summary over N" in out, "no summary table")
    red = want["reduction"]
    check(f"average slope {red['average_slope_percent']:.2f} %" in out, "average reduction in text")
    check(f"maximum slope {red['max_slope_percent']:.2f} %" in out, "max reduction in text")
    # stdout carries only the report: notes go to stderr
    check("skipping" not in out, "notes on stdout")


def case_csv_markdown():
    want = load("campaign.expected.json")
    with tempfile.TemporaryDirectory() as d:
        csv_path, md_path = os.path.join(d, "r.csv"), os.path.join(d, "r.md")
        run_ok("campaign", "--csv", csv_path, "--markdown", md_path)
        with open(csv_path) as f:
            rows = list(csv.DictReader(f))
        with open(md_path) as f:
            md = f.read()
    by = {}
    for r in rows:
        by.setdefault((int(r["samples"]), r["statistic"]), []).append(r)
    for cond in want["conditions"]:
        n = cond["samples"]
        runs = by[(n, "run")]
        check([int(r["round"]) for r in runs] == [r["round"] for r in cond["runs"]], f"CSV N={n} rounds")
        for r, w in zip(runs, cond["runs"]):
            for col, key in (("intercept_deg", "intercept"), ("slope_deg_per_s", "slope"), ("r2", "r2")):
                close(float(r[col]), w[key], f"CSV N={n} round {w['round']} {col}")
            check(int(r["points"]) == w["points"] and r["source"] == w["source"], f"CSV points/source {r}")
        avg = by[(n, "average")][0]
        close(float(avg["slope_deg_per_s"]), cond["average"]["slope"], f"CSV N={n} average slope")
        se = by[(n, "standard_error")][0]
        if cond["standard_error"] is None:
            check(se["slope_deg_per_s"] == "", f"CSV one-run standard error should be empty: {se}")
        else:
            close(float(se["r2"]), cond["standard_error"]["r2"], f"CSV N={n} standard error r2")
        close(float(by[(n, "max_slope")][0]["slope_deg_per_s"]), cond["max_slope"], f"CSV N={n} max slope")
        check(f"## N = {n}" in md, f"Markdown has no table for N={n}")
    red = by[(10, "average_slope_reduction")][0]
    check(int(red["to_samples"]) == 1000, "CSV reduction to_samples")
    close(float(red["percent"]), want["reduction"]["average_slope_percent"], "CSV average reduction")
    close(float(by[(10, "max_slope_reduction")][0]["percent"]), want["reduction"]["max_slope_percent"],
          "CSV max reduction")
    check("| **Average** |" in md and "| **Standard error** |" in md, "Markdown Average/Standard error rows")
    check("|:---|---:|" in md, "Markdown alignment row")
    first = want["conditions"][0]["runs"][0]
    check(f"| 1 | {first['intercept']:.4f} | {first['slope']:.4f} | {first['r2']:.4f} |" in md,
          "Markdown round row")


def case_stillness_flag():
    """stillness/ has a planted log (N = 100 round 3) whose calibration moved:
    flagged in the JSON, the tables and the HTML, and still counted."""
    got, err = json_of("stillness")
    conds = {c["samples"]: c for c in got["conditions"]}
    n100 = conds[100]["runs"]
    check([r["round"] for r in n100] == [1, 2, 3, 4], f"N=100 runs not all kept: {[r['round'] for r in n100]}")
    flags = {(n, r["round"]): r["moving_calibration"] for n, c in conds.items() for r in c["runs"]}
    check(flags == {(10, 1): False, (10, 2): False, (10, 3): False,
                    (100, 1): False, (100, 2): False, (100, 3): True, (100, 4): False}, f"flags: {flags}")
    moved = n100[2]
    close(moved["stillness_sd_dps"], 0.960105, "N=100 round 3 stillness_sd_dps")
    # the median of the other three: 0.069950
    close(moved["stillness_ratio"], 0.960105 / 0.069950, "N=100 round 3 stillness_ratio")
    check(got["stillness"]["flagged"] == [{"samples": 100, "round": 3}], f"stillness.flagged: {got['stillness']}")
    check(got["stillness"]["ratio_threshold"] == 3, f"threshold: {got['stillness']}")
    # the flagged run stays in the average
    slopes = [r["slope"] for r in n100]
    close(conds[100]["average"]["slope"], sum(slopes) / 4, "N=100 average with the flagged run")
    check("N = 100 round 3" in err and "moved" in err, f"no warning on stderr:\n{err}")

    out, _ = run_ok("stillness")
    rows = table_of(out, 100)
    check(rows[2][0] == "3" and "MOVED?" in rows[2], f"text row of round 3 not flagged: {rows[2]}")
    check(all("MOVED?" not in r for i, r in enumerate(rows) if i != 2), "another text row is flagged")
    check("Flag: N = 100 round 3" in out, f"no flag sentence under the N = 100 table:\n{out}")
    with tempfile.TemporaryDirectory() as d:
        html_path, md_path = os.path.join(d, "r.html"), os.path.join(d, "r.md")
        run_ok("stillness", "--html", html_path, "--markdown", md_path)
        with open(html_path) as f:
            html = f.read()
        with open(md_path) as f:
            md = f.read()
    check(html.count('<tr class="flag">') == 1, "HTML: not exactly one flagged row")
    check("1 run flagged for a moving calibration (N = 100 round 3)" in html, "HTML: no stillness summary note")
    check("MOVED?" in md and "**Flag:** N = 100 round 3" in md, "Markdown: no flag")
    # logs without stillness (older logs, the paper's firmware): no stillness keys at all
    plain, _ = json_of("campaign")
    check("stillness" not in plain and all("moving_calibration" not in r for c in plain["conditions"]
                                           for r in c["runs"]), "stillness keys without any stillness")


HOSTILE_NAME = "=cmd|x`y\x1b[31m\r.csv"  # a file name with a formula, a pipe, a backtick, ESC and a CR
HOSTILE_INTERVAL = "1|5`\x1b[2J=cmd\\n"   # interval_ms metadata with the same (and a literal \\n)


def write_log(path, samples, interval, slope):
    with open(path, "wb") as f:
        f.write(f"# samples: {samples}\n# round: 1\n# interval_ms: {interval}\nt_s,yaw_deg\n".encode())
        for k in range(50):
            f.write(f"{0.015 * k:.3f},{-0.5 - slope * 0.015 * k + 1e-4 * (k % 3):.6f}\n".encode())


def run_bytes(*args, cwd):
    p = subprocess.run([rt.EXE, *args], cwd=cwd, capture_output=True, timeout=60)
    return p.returncode, p.stdout, p.stderr


def case_hostile_input_escaped():
    # A planted log whose name and metadata hold Markdown, CSV and terminal
    # controls: every output shows them escaped, none sends them raw.
    with tempfile.TemporaryDirectory() as d:
        write_log(os.path.join(d, HOSTILE_NAME), 10, HOSTILE_INTERVAL, 0.05)
        write_log(os.path.join(d, "n100.csv"), 100, "15", 0.01)
        rc, out, err = run_bytes(HOSTILE_NAME, "n100.csv", "--markdown", "r.md", "--csv", "r.csv", "--predict",
                                 "--predict-runs", "20", cwd=d)
        check(rc == 0, f"exit {rc}: {err!r}")
        with open(os.path.join(d, "r.md"), "rb") as f:
            md = f.read()
        with open(os.path.join(d, "r.csv"), "rb") as f:
            csv_bytes = f.read()
    for what, data in (("stdout", out), ("stderr", err), ("Markdown", md), ("CSV", csv_bytes)):
        check(b"\x1b" not in data, f"{what} carries a raw ESC byte: {data[:400]!r}")
        check(b"\r" not in data, f"{what} carries a raw CR: {data[:400]!r}")
    out, err, md, text = out.decode(), err.decode(), md.decode(), csv_bytes.decode()
    # Terminal: the text table and the note on the bad interval_ms show the controls escaped.
    check("=cmd|x`y\\x1b[31m\\r.csv" in out, f"text table source not escaped:\n{out}")
    check("\\x1b[2J" in err, f"note on interval_ms not escaped:\n{err}")
    # Markdown: the source is one code span in one cell, its pipe escaped.
    row = next((l for l in md.splitlines() if "cmd" in l), None)
    check(row is not None, f"Markdown has no row for the planted log:\n{md}")
    cells = [c for c in row.replace("\\|", "").split("|")][1:-1]
    check(len(cells) == 6, f"Markdown row split into {len(cells)} cells, expected 6: {row}")
    check(" ``=cmd\\|x`y\\x1b[31m\\r.csv`` |" in row, f"Markdown source cell: {row!r}")
    # CSV: one row per run, the text cell neutralised (leading '), numbers left as numbers.
    rows = list(csv.DictReader(io.StringIO(text)))
    planted = [r for r in rows if r["statistic"] == "run" and r["samples"] == "10"]
    check(len(planted) == 1, f"CSV rows for the planted log: {planted}")
    check(planted[0]["source"] == "'=cmd|x`y\\x1b[31m\\r.csv", f"CSV source cell: {planted[0]['source']!r}")
    for r in rows:  # numbers (negative ones too) stay numbers
        for col in ("intercept_deg", "slope_deg_per_s", "r2"):
            check(r[col] == "" or math.isfinite(float(r[col])), f"CSV {col} is no number: {r}")


def case_rounds_line_cap():
    # --rounds reads lines with the log reader's cap (64 MiB): a longer line is
    # an error naming file:line, and a bad line is echoed as a short excerpt.
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "rounds.csv")
        with open(path, "wb") as f:
            f.write(b"samples,round,intercept_deg,slope_deg_per_s,r2\n10,1,0.1,0.01,0.9\n")
            f.write(b"1" * ((64 << 20) + 1) + b"\n")
        rc, out, err = run_bytes("--rounds", path, cwd=d)
        err = err.decode()
        check(rc == 1 and f"{path}:3: line longer than 67108864 bytes" in err, f"line cap (rc {rc}): {err[:300]}")
        check(len(err) < 500, f"the error echoes the long line ({len(err)} bytes)")
        with open(path, "wb") as f:
            f.write(b"samples,round,intercept_deg,slope_deg_per_s,r2\n10,1,0.1,0.01\x1b[2J" + b"x" * 5000 + b"\n")
        rc, out, err = run_bytes("--rounds", path, cwd=d)
        err = err.decode()
        check(rc == 1 and f"{path}:2: expected 5 fields, got 4" in err, f"bad line (rc {rc}): {err[:300]}")
        check("\x1b" not in err and len(err) < 300, f"the bad line is echoed raw or whole: {err[:300]!r}")


def expect_error(args, fragments, code=1):
    rc, out, err = run(*args)
    check(rc == code, f"gyro-report {' '.join(args)}: exit {rc}, expected {code}; stderr:\n{err}")
    for frag in fragments:
        check(frag in err, f"gyro-report {' '.join(args)}: stderr does not name {frag!r}:\n{err}")
    if code == 1:
        check(out == "", f"gyro-report {' '.join(args)}: printed a report despite the error:\n{out[:300]}")
    return err


def case_error_bad_number():
    bad = load("bad.expected.json")["bad_number.csv"]
    expect_error(["bad/bad_number.csv"], [f"bad/bad_number.csv:{bad['line']}", bad["fragment"], "0.01x3"])
    # the same inside a directory: the whole report fails
    expect_error(["bad"], ["bad/"])


def case_error_missing_samples():
    expect_error(["bad/missing_samples.csv"], ["bad/missing_samples.csv", "samples"])


def case_error_missing_yaw():
    expect_error(["bad/missing_yaw.csv"], ["bad/missing_yaw.csv", "yaw_deg"])


def case_error_duplicate():
    err = expect_error(["duplicate"], ["duplicate/first.csv", "duplicate/second.csv", "samples 50", "round 2"])
    check("two runs" in err, err)


def case_error_rounds_bad_number():
    expect_error(["--rounds", "rounds/bad_number.csv"], ["rounds/bad_number.csv:4", "intercept_deg", "0.01a45"])


def case_error_missing_path():
    expect_error(["no/such/dir"], ["no/such/dir"])
    expect_error(["--rounds", "no_such_rounds.csv"], ["no_such_rounds.csv"])


def case_error_unwritable_output():
    expect_error(["campaign", "--json", "no/such/dir/r.json"], ["no/such/dir/r.json", "cannot create"])


def case_error_empty_dir():
    with tempfile.TemporaryDirectory() as d:
        with open(os.path.join(d, "notes.txt"), "w") as f:
            f.write("not a log\n")
        expect_error([d], ["no run logs"])


def case_usage_errors():
    expect_error(["--no-such-option", "campaign"], [], code=2)
    expect_error([], ["PATH"], code=2)
    expect_error(["--target-deg", "abc", "campaign"], [], code=2)
    expect_error(["--target-deg", "nan", "campaign"], ["--target-deg"], code=2)
    expect_error(["--decimals", "40", "campaign"], [], code=2)
    expect_error(["--rounds", "paper/regression_rounds.csv", "campaign"], [], code=2)
    expect_error(["campaign", "--json", "-", "--csv", "-"], [], code=2)


def case_usage_error_escaped():
    # A usage error that echoes an argument (a bad option name, a bad value)
    # shows its terminal controls escaped, as every other message does: the
    # main command's CLI11 errors and its own checks, and the subcommands'
    # (--plot-format shows its entry lower-cased: [2j).
    esc = "\x1b[2J"
    for args in (["--no-such" + esc, "campaign"], ["campaign", "--decimals", "4" + esc],
                 ["campaign", "--plots", "out", "--plot-format", "png," + esc],
                 ["allan", "campaign/n10/z_first.csv", "--taus", esc], ["allan", "--bogus" + esc, "x.csv"],
                 ["recommend", "--max-wait-s", "1", "--intervals", esc], ["predict", "--samples", esc]):
        rc, out, err = run_bytes(*args, cwd=rt.FIX)
        check(rc == 2, f"gyro-report {args!r}: exit {rc}, expected 2; stderr: {err!r}")
        check(b"\x1b" not in err, f"gyro-report {args!r}: raw ESC on stderr: {err!r}")
        check(b"\\x1b[2" in err, f"gyro-report {args!r}: the argument is not shown escaped: {err!r}")
        check(b"Run with --help for more information." in err, f"gyro-report {args!r}: no hint: {err!r}")


def case_subcommand_comes_first():
    # CLI11 finds a subcommand's name anywhere: a PATH or an option of the
    # main command before it would be dropped silently, so it is refused.
    for args, sub, given in ((["campaign", "allan", "campaign/n10/z_first.csv"], "allan", "PATH"),
                             (["--decimals", "3", "predict"], "predict", "--decimals")):
        err = expect_error(args, [f"'{sub}' is a subcommand", given], code=2)
        check("Run with --help" in err, f"no hint: {err}")
    rc, out, err = run("--help")
    check(rc == 0 and "Subcommands:" in out, f"--help lists no subcommands:\n{out}")
    for cmd in ("allan", "recommend", "predict"):
        check(f"gyro-report {cmd}:" in out, f"--help does not list {cmd}:\n{out}")


def case_help():
    rc, out, err = run("--help")
    check(rc == 0, f"--help: exit {rc}")
    for frag in ("Examples:", "--json", "--rounds", "--include-partial", "--target-deg", "Exit status"):
        check(frag in out, f"--help does not mention {frag!r}")


if __name__ == "__main__":
    # gyro-report runs in the fixtures folder, so cases can name files relative to it.
    sys.exit(rt.main(__doc__, globals(), folders=("fixtures",), run_in_fixtures=True, timeout_s=60))
