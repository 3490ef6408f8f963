"""python/examples/cohort.py on a small cohort: Dask tasks (worker processes, so the
models travel pickled) give exactly the serial results, and the table and figure are written."""

import csv
import importlib.util
import os

import pytest

distributed = pytest.importorskip("dask.distributed", reason="dask[distributed] is not installed")

HERE = os.path.dirname(os.path.abspath(__file__))
spec = importlib.util.spec_from_file_location("cohort", os.path.join(HERE, "..", "examples", "cohort.py"))
cohort = importlib.util.module_from_spec(spec)
spec.loader.exec_module(cohort)


def test_a_small_cohort_on_a_local_cluster_equals_the_serial_run(tmp_path):
    subjects, muscles, conditions = [1, 2], ["MG"], cohort.CONDITIONS[:2]
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    with distributed.Client(cluster) as client:
        rows = cohort.run(client, subjects=subjects, muscles=muscles, conditions=conditions, repeats=2)
    cluster.close()
    serial = [cohort.score(t, cohort.models(t["subject"], t["muscle"]))
              for t in cohort.tasks(subjects, muscles, conditions, 2)]
    assert rows == serial
    assert len(rows) == 8
    assert all(0.0 <= r["r2_one"] <= 1.0 and r["rmse_one_percent"] > 0.0 for r in rows)
    cohort.write_table(rows, tmp_path / "cohort.csv")
    with open(tmp_path / "cohort.csv") as f:
        assert len(list(csv.DictReader(f))) == 8
    pytest.importorskip("matplotlib", reason="matplotlib is not installed")
    cohort.write_figure(rows, tmp_path / "cohort.svg")
    assert (tmp_path / "cohort.svg").read_text().startswith("<?xml")
