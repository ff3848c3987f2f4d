"""gyrodrift.dask: the drift fits of many run logs on a Dask cluster.

The fit of each log (gyrodrift.fit_run: the whole file streamed, the GIL
released) is mapped over a Dask bag of paths; the fits are then reduced
per N on the workers, each N's runs aggregated by libgyro exactly as the
single-process gyrodrift.campaign_report does, so the report is the same,
number for number::

    from distributed import Client, LocalCluster
    import gyrodrift.dask
    with LocalCluster(n_workers=2, threads_per_worker=1) as cluster, Client(cluster):
        report = gyrodrift.dask.campaign_report(["runs/"])

On a real cluster the paths must name the same files on every worker
(shared storage) and gyrodrift must be importable on each (docs/python.md).
"""
import dask.bag as db

import gyrodrift

__all__ = ["paths_bag", "fit_bag", "conditions_bag", "campaign_report"]


def paths_bag(paths, npartitions=None):
    """A Dask bag of run log paths: ``paths`` may be a bag already, a Dask
    dataframe column (Series) of paths, or paths and directories, which are
    expanded here, on the client, by gyrodrift.collect_logs (sorted)."""
    if isinstance(paths, db.Bag):
        return paths
    if hasattr(paths, "to_bag") and hasattr(paths, "npartitions"):  # a dask.dataframe Series
        return paths.to_bag()
    logs = gyrodrift.collect_logs(paths)
    if npartitions is None:
        npartitions = min(len(logs), 100)
    return db.from_sequence(logs, npartitions=npartitions)


def _fit(path, target_deg):
    fit = gyrodrift.fit_run(path, target_deg)
    # Of the metadata the reduction needs only the calibration stillness
    # (the report's stillness keys): less to send back.
    metadata = fit.pop("metadata")
    if "stillness_sd_dps" in metadata:
        fit["metadata"] = {"stillness_sd_dps": metadata["stillness_sd_dps"]}
    return fit


def fit_bag(paths, target_deg=0.0, npartitions=None):
    """A bag of fit_run results (of their metadata only the stillness), one per log."""
    return paths_bag(paths, npartitions).map(_fit, target_deg)


def _condition(item):
    _, runs = item
    return gyrodrift.aggregate(runs)["conditions"][0]


def conditions_bag(fits):
    """Per N: the runs gathered (foldby, combined across partitions) and
    aggregated by libgyro; a bag of the report's conditions, in no order."""
    per_n = fits.foldby(lambda r: r["samples"], lambda acc, r: acc + [r], [],
                        lambda a, b: a + b, [])
    return per_n.map(_condition)


def campaign_report(paths, target_deg=0.0, npartitions=None):
    """gyrodrift.campaign_report over a Dask cluster (the current client,
    or Dask's default scheduler): the same dict, the same numbers. Errors
    (a malformed log, two runs with one samples and round) are raised here
    as the same gyrodrift.Error subclasses."""
    conditions = sorted(conditions_bag(fit_bag(paths, target_deg, npartitions)).compute(),
                        key=lambda c: c["samples"])
    report = {"conditions": conditions}
    if len(conditions) > 1:
        # The reduction between the smallest and the largest N, by libgyro
        # from those two conditions' runs, as the single process makes it.
        ends = [dict(r, samples=c["samples"]) for c in (conditions[0], conditions[-1]) for r in c["runs"]]
        report["reduction"] = gyrodrift.aggregate(ends)["reduction"]
    if any("stillness_sd_dps" in r for c in conditions for r in c["runs"]):
        # Each run is judged against its own N only, as the conditions were
        # aggregated; the keys go on every run and the summary is of all.
        for c in conditions:
            for r in c["runs"]:
                if "stillness_sd_dps" not in r:
                    r.update(stillness_sd_dps=None, stillness_ratio=None, moving_calibration=False)
        runs = [dict(r, samples=c["samples"]) for c in conditions for r in c["runs"]]
        report["stillness"] = gyrodrift.aggregate(runs)["stillness"]
    return report
