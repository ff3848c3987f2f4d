"""Shared helpers of the gyrodrift tests: where the fixtures are, the
gyro-report program to compare with, and a generator of test data that
tests/fixtures/allan/make_reference.py (and tests/unit/allan_testdata.h)
repeat bit for bit."""
import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

SOURCE = Path(os.environ.get("GYRO_SOURCE_DIR", Path(__file__).resolve().parents[2]))
FIXTURES = SOURCE / "tests" / "fixtures"
EXAMPLES = SOURCE / "examples"


@pytest.fixture
def gyro_report():
    """Runs gyro-report (GYRO_REPORT) with args and returns its JSON on stdout."""
    exe = os.environ.get("GYRO_REPORT")
    if not exe:
        pytest.skip("GYRO_REPORT is not set: the apps are not built (GYRO_BUILD_APPS=OFF), "
                    "so there is no gyro-report to compare with")

    def run(*args):
        p = subprocess.run([exe, *map(str, args), "--json", "-"], capture_output=True, text=True,
                           stdin=subprocess.DEVNULL, timeout=120)
        assert p.returncode == 0, f"gyro-report {' '.join(map(str, args))} exited {p.returncode}: {p.stderr}"
        return json.loads(p.stdout)

    return run


def load_json(name):
    with open(FIXTURES / name) as f:
        return json.load(f)


# The generator and the series are the Allan references' own (tests/fixtures/allan).
sys.path.insert(0, str(FIXTURES / "allan"))
from reference_series import SplitMix, angle_series, rate_series  # noqa: E402,F401


def write_log(path, samples, rnd, t, yaw, extra_meta=()):
    """A run log as gyro-capture writes it (6 decimals)."""
    with open(path, "w") as f:
        f.write(f"# gyro-drift log v1\n# samples: {samples}\n# round: {rnd}\n")
        for k, v in extra_meta:
            f.write(f"# {k}: {v}\n")
        f.write("seq,t_s,yaw_deg\n")
        for i, (a, b) in enumerate(zip(t, yaw)):
            f.write(f"{i},{a:.6f},{b:.6f}\n")


def parse_csv_columns(path, names):
    """The columns `names` of a log as Python floats (correctly rounded, as libgyro)."""
    cols = None
    out = {n: [] for n in names}
    with open(path) as f:
        for line in f:
            line = line.rstrip("\n").rstrip("\r")
            if not line or line.startswith("#"):
                continue
            fields = line.split(",")
            if cols is None:
                cols = fields
                continue
            for n in names:
                out[n].append(float(fields[cols.index(n)]))
    return {n: np.array(v) for n, v in out.items()}
