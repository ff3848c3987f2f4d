"""Shared helpers of gyro-report's process tests (check_report.py,
check_figures.py, check_allan_cli.py, check_prediction.py): the failure
types, check(), running the program, and the case runner every script's
main() is.

The scripts run as `/usr/bin/python3 tests/report/X.py ... CASE`, so this
folder is on sys.path and `import reporttest` finds this file. A script
defines its cases as functions `case_<name>()` and ends with

    if __name__ == "__main__":
        sys.exit(reporttest.main(__doc__, globals(), ...))

main() parses `--exe PATH` (and the folders the script asks for), sets the
module attributes below, runs the one case named on the command line and
returns the exit code: 0 passed, 1 failed (a message on stderr), 77 skipped
(ctest's SKIP_RETURN_CODE). Standard library only (Debian's /usr/bin/python3).
"""
import argparse
import collections
import os
import subprocess
import sys
import tempfile

SKIP = 77

EXE = None       # gyro-report, an absolute path (--exe)
FIX = None       # tests/fixtures (--fixtures), when the script asks for it
EXAMPLES = None  # examples/campaign (--examples), when the script asks for it
TMP = None       # a temporary folder for the case, when the script asks for one
RUN_CWD = None   # where run() starts gyro-report by default (None: here)
RUN_TIMEOUT_S = 120

Ran = collections.namedtuple("Ran", "returncode stdout stderr")
Ran.__doc__ = "What a run of gyro-report gave; unpacks as (rc, stdout, stderr)."


class Failure(Exception):
    """A check that failed: the case fails with this message."""


class Skipped(Exception):
    """The case cannot run here (e.g. a program is not installed): exit 77."""


def check(cond, message):
    if not cond:
        raise Failure(message)


def run(*args, cwd=None, timeout=None):
    """Runs gyro-report with args; returns Ran(returncode, stdout, stderr)."""
    p = subprocess.run([EXE, *args], cwd=cwd or RUN_CWD, capture_output=True, text=True,
                       timeout=timeout or RUN_TIMEOUT_S)
    return Ran(p.returncode, p.stdout, p.stderr)


def run_ok(*args, **kw):
    """run() that must exit 0; returns (stdout, stderr)."""
    rc, out, err = run(*args, **kw)
    check(rc == 0, f"gyro-report {' '.join(args)}: exit {rc}, expected 0; stderr:\n{err}")
    return out, err


def take_path_option(flag, script):
    """Removes `flag PATH` from sys.argv (an option main() does not parse,
    e.g. --make-recording) and returns PATH made absolute; without it, says
    so on stderr and exits 2."""
    argv = sys.argv
    if flag not in argv[1:] or argv.index(flag) + 1 >= len(argv):
        print(f"{script}: {flag} PATH is required", file=sys.stderr)
        sys.exit(2)
    i = argv.index(flag)
    path = os.path.abspath(argv[i + 1])
    del argv[i:i + 2]
    return path


def main(doc, namespace, folders=(), run_in_fixtures=False, timeout_s=120, tmp_prefix=None):
    """The case runner: `namespace` is the script's globals() (its case_*
    functions), `folders` the folder options it takes besides --exe
    ("fixtures", "examples"), `run_in_fixtures` makes run() start in the
    fixtures folder, `tmp_prefix` gives every case a fresh TMP folder.
    Returns the exit code."""
    global EXE, FIX, EXAMPLES, TMP, RUN_CWD, RUN_TIMEOUT_S
    cases = {k[5:]: v for k, v in namespace.items() if k.startswith("case_")}
    ap = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", required=True, help="the gyro-report program")
    for folder in folders:
        ap.add_argument(f"--{folder}", required=True)
    ap.add_argument("case", choices=sorted(cases))
    a = ap.parse_args()
    EXE = os.path.abspath(a.exe)
    FIX = os.path.abspath(a.fixtures) if "fixtures" in folders else None
    EXAMPLES = os.path.abspath(a.examples) if "examples" in folders else None
    RUN_CWD = FIX if run_in_fixtures else None
    RUN_TIMEOUT_S = timeout_s
    try:
        if tmp_prefix is None:
            cases[a.case]()
        else:
            with tempfile.TemporaryDirectory(prefix=tmp_prefix) as d:
                TMP = d
                cases[a.case]()
    except Skipped as e:
        print(f"SKIP {a.case}: {e}", file=sys.stderr)
        return SKIP
    except Failure as e:
        print(f"FAIL {a.case}: {e}", file=sys.stderr)
        return 1
    print(f"ok {a.case}")
    return 0
