#!/usr/bin/python3
"""gyro-report's outputs, byte for byte, against committed golden files.

The guard for moving code around (every data stage moved into libgyro,
behaviour unchanged): the report of examples/campaign (tables, --json,
--csv, --markdown, --html, the SVG figures, --predict) and of the paper's
rounds (tests/fixtures/paper/regression_rounds.csv) must not change by one
byte. Small text outputs are stored whole in tests/report/golden/ (a diff
shows what moved); the HTML page and the figures, too big to store, by
their SHA-256 in golden/SHA256SUMS.

    check_golden.py --exe build/dev/apps/gyro-report/gyro-report --repo .
    check_golden.py ... --update   # after a change that is meant to alter them

gyro-report runs in the repository's root with relative paths, so the
outputs name the logs as examples/campaign/... wherever the clone is.
Standard library only.
"""
import argparse
import difflib
import hashlib
import os
import subprocess
import sys
import tempfile

# (name, arguments); the outputs a run writes are named after its files.
RUNS = [
    ("campaign", ["examples/campaign", "--json", "{o}/campaign.json", "--csv", "{o}/campaign.csv", "--markdown",
                  "{o}/campaign.md", "--html", "{o}/campaign.html", "--plots", "{o}/campaign_plots",
                  "--plot-format", "svg"]),
    ("rounds", ["--rounds", "tests/fixtures/paper/regression_rounds.csv", "--json", "{o}/rounds.json", "--csv",
                "{o}/rounds.csv", "--markdown", "{o}/rounds.md", "--html", "{o}/rounds.html", "--plots",
                "{o}/rounds_plots", "--plot-format", "svg"]),
    ("predict", ["examples/campaign", "--predict", "--json", "{o}/predict.json"]),
]
HASHED = (".html", ".svg")


def produce(exe, repo, out):
    """Runs every case into `out`; returns {relative name: bytes}."""
    files = {}
    for name, args in RUNS:
        p = subprocess.run([exe, *[a.format(o=out) for a in args]], cwd=repo, capture_output=True, timeout=300)
        if p.returncode != 0:
            sys.exit(f"FAIL: gyro-report {name}: exit {p.returncode}: {p.stderr.decode(errors='replace')}")
        files[f"{name}.stdout.txt"] = p.stdout
        # stderr names the output folder, which is temporary: keep it out.
        files[f"{name}.stderr.txt"] = p.stderr.replace(out.encode(), b"OUT")
    for root, _, names in os.walk(out):
        for n in names:
            path = os.path.join(root, n)
            with open(path, "rb") as f:
                files[os.path.relpath(path, out)] = f.read()
    return files


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", required=True, help="the gyro-report program")
    ap.add_argument("--repo", required=True, help="the repository's root")
    ap.add_argument("--update", action="store_true", help="write the golden files from this build")
    a = ap.parse_args()
    exe, repo = os.path.abspath(a.exe), os.path.abspath(a.repo)
    golden = os.path.join(repo, "tests", "report", "golden")
    with tempfile.TemporaryDirectory(prefix="gyro-golden-") as out:
        files = produce(exe, repo, out)
    whole = {k: v for k, v in files.items() if not k.endswith(HASHED)}
    sums = "".join(f"{hashlib.sha256(v).hexdigest()}  {k}\n" for k, v in sorted(files.items()) if k.endswith(HASHED))
    if a.update:
        os.makedirs(golden, exist_ok=True)
        for old in os.listdir(golden):
            os.remove(os.path.join(golden, old))
        for k, v in whole.items():
            with open(os.path.join(golden, k.replace(os.sep, "__")), "wb") as f:
                f.write(v)
        with open(os.path.join(golden, "SHA256SUMS"), "w") as f:
            f.write(sums)
        print(f"wrote {len(whole)} golden files and {sums.count(chr(10))} checksums into {golden}")
        return 0
    failures = []
    stored = set(os.listdir(golden))
    for k, v in sorted(whole.items()):
        name = k.replace(os.sep, "__")
        stored.discard(name)
        path = os.path.join(golden, name)
        if not os.path.exists(path):
            failures.append(f"{name}: new output, no golden file")
            continue
        with open(path, "rb") as f:
            want = f.read()
        if v != want:
            diff = difflib.unified_diff(want.decode(errors="replace").splitlines(),
                                        v.decode(errors="replace").splitlines(), "golden/" + name, "now", lineterm="",
                                        n=1)
            failures.append(f"{name} differs:\n" + "\n".join(list(diff)[:40]))
    stored.discard("SHA256SUMS")
    failures += [f"{n}: golden file, but no such output now" for n in sorted(stored)]
    with open(os.path.join(golden, "SHA256SUMS")) as f:
        want_sums = f.read()
    if sums != want_sums:
        diff = difflib.unified_diff(want_sums.splitlines(), sums.splitlines(), "golden/SHA256SUMS", "now",
                                    lineterm="", n=0)
        failures.append("HTML/SVG outputs differ:\n" + "\n".join(diff))
    for f in failures:
        print("FAIL: " + f, file=sys.stderr)
    if failures:
        print(f"{len(failures)} output(s) changed; if that is meant, run with --update and commit", file=sys.stderr)
        return 1
    print(f"ok: {len(whole)} outputs and {sums.count(chr(10))} checksums as committed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
