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


def test_the_calibration_study_on_a_local_cluster_equals_the_serial_run(tmp_path):
    subjects, muscles, conditions = [1, 3], ["MG"], cohort.CONDITIONS[:3]
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    with distributed.Client(cluster) as client:
        rows = cohort.run_calibration(client, subjects=subjects, muscles=muscles, conditions=conditions)
    cluster.close()
    assert rows == [cohort.calibrate_subject(s, m, conditions) for s in subjects for m in muscles]
    for r in rows:
        # Calibrated within the bounds, with finite standard errors, and the fit as good as
        # Table 3-4's scores (r² above 0.5).
        assert 0.5 * r["f_max_table"] <= r["f_max_fit"] <= 2.0 * r["f_max_table"]
        assert 0.0 < r["f_max_se"] < r["f_max_fit"] and 0.0 < r["l0_se"] < r["l0_fit"]
        assert r["r2_mean"] > 0.5
    pytest.importorskip("matplotlib", reason="matplotlib is not installed")
    cohort.write_calibration_figure(rows, tmp_path / "cohort_calibration.svg")
    assert (tmp_path / "cohort_calibration.svg").read_text().startswith("<?xml")
