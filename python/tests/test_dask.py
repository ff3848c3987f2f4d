"""gyrodrift.dask on a LocalCluster of 2 workers over 200 generated logs
gives exactly the single-process report."""
import os
import time

import numpy as np
import pytest

import gyrodrift
from conftest import FIXTURES, write_log

distributed = pytest.importorskip("distributed", reason="python3-distributed is not installed")
import gyrodrift.dask  # noqa: E402  (needs dask)

SAMPLES = [10, 50, 100, 500, 1000]
ROUNDS = 40  # 5 N x 40 rounds = 200 logs


@pytest.fixture(scope="module")
def logs(tmp_path_factory):
    root = tmp_path_factory.mktemp("campaign")
    rng = np.random.default_rng(2026)
    t = np.arange(300) * 0.015
    for n in SAMPLES:
        (root / f"n{n}").mkdir()
        for r in range(1, ROUNDS + 1):
            bias = rng.normal(0, 0.05 / np.sqrt(n))
            yaw = bias * t + np.cumsum(rng.normal(0, 0.002, t.size))
            write_log(root / f"n{n}" / f"r{r}.csv", n, r, t, yaw, [("interval_ms", "15")])
    return root


def test_local_cluster_gives_exactly_the_single_process_report(logs):
    want = gyrodrift.campaign_report(logs)
    assert sum(len(c["runs"]) for c in want["conditions"]) == 200
    start = time.monotonic()
    # Process workers, as on a real cluster: the paths go out and the fits
    # (and errors) come back pickled. About 5 s on a loaded 2-core machine.
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, distributed.Client(cluster):
        got = gyrodrift.dask.campaign_report(logs, npartitions=8)
        workers = {w for w in cluster.scheduler.workers}
    print(f"LocalCluster of {len(workers)} process workers: {time.monotonic() - start:.1f} s")
    assert len(workers) == 2
    assert got == want  # every number bit for bit, runs in round order, the same reduction


def test_the_default_scheduler_and_a_bag_of_paths(logs):
    import dask.bag as db
    paths = gyrodrift.collect_logs(logs / "n10") + gyrodrift.collect_logs(logs / "n1000")
    got = gyrodrift.dask.campaign_report(db.from_sequence(paths, npartitions=3))
    assert got == gyrodrift.campaign_report(paths)


def test_the_stillness_keys_are_the_single_process_ones(logs):
    # The stillness fixtures (N = 10 and 100, one moved calibration) and the
    # generated N = 50 logs, which have no stillness: their runs get the keys
    # too, as null.
    paths = gyrodrift.collect_logs(FIXTURES / "stillness") + gyrodrift.collect_logs(logs / "n50")
    want = gyrodrift.campaign_report(paths)
    assert want["stillness"]["flagged"] == [{"samples": 100, "round": 3}]
    n50 = [c for c in want["conditions"] if c["samples"] == 50][0]
    assert n50["runs"][0]["stillness_sd_dps"] is None and not n50["runs"][0]["moving_calibration"]
    assert gyrodrift.dask.campaign_report(paths, npartitions=3) == want


def test_a_bad_log_raises_its_error_on_the_client(logs, tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("# samples: 10\n# round: 99\nt_s,yaw_deg\n0,0\n0.015,x\n")
    with pytest.raises(gyrodrift.ParseError, match="bad.csv:5"):
        gyrodrift.dask.campaign_report([logs / "n10", bad])
    dup = tmp_path / "dup.csv"
    dup.write_text("# samples: 10\n# round: 1\nt_s,yaw_deg\n0,0\n0.015,0.001\n")
    with pytest.raises(gyrodrift.DuplicateRun):
        gyrodrift.dask.campaign_report([logs / "n10", dup])


def test_a_dask_dataframe_column_of_paths(logs):
    dd = pytest.importorskip("dask.dataframe", reason="dask.dataframe needs pandas, which is not installed")
    import pandas as pd
    paths = gyrodrift.collect_logs(logs / "n50") + gyrodrift.collect_logs(logs / "n500")
    column = dd.from_pandas(pd.DataFrame({"path": paths}), npartitions=4)["path"]
    assert gyrodrift.dask.campaign_report(column) == gyrodrift.campaign_report(paths)
