"""Table 3-4 over a synthetic cohort, and each subject's calibration, as Dask tasks.

Each task takes one synthetic trial (a Table 3-1 subject x muscle x pedalling condition x
repeat, from the crate's synthetic lab), drives the thesis's one- and two-element muscles
with its measured fascicle length, pennation and EMG-derived activations (Fourier-fitted
with two harmonics, as the thesis did), and scores both against the ultrasound-based force
(Eq. 3-11): r² and RMSE in % F_max. The muscles travel to the workers pickled.

    python python/examples/cohort.py                        # a LocalCluster on this machine
    python python/examples/cohort.py --scheduler tcp://host:8786   # any distributed cluster
    python python/examples/cohort.py --repeats 8 --out results/

The results are gathered into a CSV table (one row per trial) and an SVG figure (mean ± SE
of r² per condition, one- against two-element, per muscle).

With `--study calibration` each task is one subject and muscle instead: the one-element
muscle's F_max and l0 calibrated (bounded Levenberg-Marquardt, `mt.calibrate`) to the
ultrasound-based force of all eight conditions, gathered into cohort_calibration.csv
(the fitted values with their standard errors against the subject's Table 3-1 values, the
fit's r²) and cohort_calibration.svg.

Needs dask[distributed] and matplotlib besides musculotendon and numpy.
"""
from __future__ import annotations

import argparse
import csv
import os

import numpy as np

import musculotendon as mt

# Table 3-4's eight pedalling conditions: (cadence r.p.m., crank torque N m).
CONDITIONS = [(60, 44), (80, 14), (80, 26), (80, 35), (80, 44), (100, 26), (120, 13), (140, 13)]
MUSCLES = ["LG", "MG"]
SUBJECTS = range(1, 17)
# The maximum-effort trial that scales slow + fast activation (3.2.4).
MAX_EFFORT = (140.0, 44.0)


def fourier_fit(values: np.ndarray, harmonics: int = 2) -> np.ndarray:
    """The series' Fourier fit over one cycle with `harmonics` harmonics (3.2.3, 4.2.2)."""
    spectrum = np.fft.rfft(values)
    spectrum[harmonics + 1:] = 0.0
    return np.fft.irfft(spectrum, n=len(values))


def models(subject: int, muscle: str) -> dict:
    """One subject's models: the muscles (from the synthetic trial's parameters) and the
    scale of slow + fast activation from their maximum-effort trial. Built on the client,
    pickled to the workers."""
    reference = mt.synthetic_trial(subject=subject, muscle=muscle, cadence_rpm=MAX_EFFORT[0],
                                   crank_torque=MAX_EFFORT[1], seed=0, noise="none")
    parameters = dict(max_isometric_force=reference["max_isometric_force"],
                      fascicle_slack_length=reference["fascicle_slack_length"])
    return {
        "one": mt.OneElementThesisMuscle(**parameters),
        "two": mt.TwoElementThesisMuscle(**parameters),
        "scale": mt.summed_activation_scale(slow=reference["activation_slow"], fast=reference["activation_fast"],
                                            total=reference["activation_total"]),
    }


def score(task: dict, model: dict) -> dict:
    """Scores one trial: r² and RMSE (% F_max) of the one- and two-element forces against
    the ultrasound-based force."""
    t = mt.synthetic_trial(subject=task["subject"], muscle=task["muscle"], cadence_rpm=task["cadence"],
                           crank_torque=task["torque"], seed=task["seed"])
    dt = t["sample_interval"]
    length = fourier_fit(t["measured_fascicle_length"])
    pennation = fourier_fit(t["measured_pennation"])
    slack = mt.slack_length_from_cycling(crank_angle=t["crank_angle"], tendon_length=t["measured_tendon_length"])
    reference = mt.ThesisTendon(slack_length=slack, stiffness=t["measured_tendon_stiffness"]).force(
        t["measured_tendon_length"])
    one = model["one"].force_trial(fascicle_length=length, pennation=pennation,
                                   activation=t["measured_activation_total"], sample_interval=dt)
    scale = model["scale"]
    two = model["two"].force_trial(fascicle_length=length, pennation=pennation,
                                   slow_activation=np.minimum(scale * t["measured_activation_slow"], 1.0),
                                   fast_activation=np.minimum(scale * t["measured_activation_fast"], 1.0),
                                   sample_interval=dt)
    f_max = model["one"].max_isometric_force
    row = dict(task)
    for name, force in (("one", one), ("two", two)):
        row[f"r2_{name}"] = mt.r_squared(predicted=force, reference=reference)
        row[f"rmse_{name}_percent"] = 100.0 * mt.rmse(predicted=force, reference=reference) / f_max
    return row


def calibrate_subject(subject: int, muscle: str, conditions=CONDITIONS) -> dict:
    """One subject's one-element muscle calibrated to the ultrasound-based force of every
    condition (one synthetic trial each): F_max and l0, each within a factor of two of the
    subject's, by `mt.calibrate`; the residuals weighted by 1/(0.05 F_max), RMSE scaled by
    F_max as in Table 3-4."""
    trials, data = [], []
    for ci, (cadence, torque) in enumerate(conditions):
        t = mt.synthetic_trial(subject=subject, muscle=muscle, cadence_rpm=float(cadence), crank_torque=float(torque),
                               seed=5000 + 100 * subject + 10 * ci + MUSCLES.index(muscle))
        slack = mt.slack_length_from_cycling(crank_angle=t["crank_angle"], tendon_length=t["measured_tendon_length"])
        reference = mt.ThesisTendon(slack_length=slack, stiffness=t["measured_tendon_stiffness"]).force(
            t["measured_tendon_length"])
        data.append(dict(length=fourier_fit(t["measured_fascicle_length"]),
                         pennation=fourier_fit(t["measured_pennation"]),
                         activation=t["measured_activation_total"], dt=t["sample_interval"]))
        trials.append(dict(name=f"{cadence} rpm {torque} N m", measured=[
            dict(name="force", values=reference, weight=1.0 / (0.05 * t["max_isometric_force"]),
                 scale=t["max_isometric_force"])]))
    f_max, l0 = t["max_isometric_force"], t["fascicle_slack_length"]

    def predict(p, k):
        d = data[k]
        m = mt.OneElementThesisMuscle(max_isometric_force=p[0], fascicle_slack_length=p[1])
        return [m.force_trial(fascicle_length=d["length"], pennation=d["pennation"], activation=d["activation"],
                              sample_interval=d["dt"])]

    result = mt.calibrate(predict, trials=trials, parameters=[
        ("max_isometric_force", f_max, 0.5 * f_max, 2.0 * f_max),
        ("fascicle_slack_length", l0, 0.5 * l0, 2.0 * l0)])
    fit = result["fit"]
    return dict(subject=subject, muscle=muscle, f_max_table=f_max, f_max_fit=float(fit["values"][0]),
                f_max_se=float(fit["standard_errors"][0]), l0_table=l0, l0_fit=float(fit["values"][1]),
                l0_se=float(fit["standard_errors"][1]),
                r2_mean=float(np.mean([s["r_squared"] for s in result["scores"]])),
                rmse_percent_mean=float(100.0 * np.mean([s["normalized_rmse"] for s in result["scores"]])))


def run_calibration(client, subjects=SUBJECTS, muscles=MUSCLES, conditions=CONDITIONS) -> list[dict]:
    """Calibrates every subject and muscle on a Dask `client`, one task each, in order."""
    futures = [client.submit(calibrate_subject, s, m, conditions, pure=False) for s in subjects for m in muscles]
    return client.gather(futures)


def write_calibration_figure(rows: list[dict], path: str) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(9, 3.8))
    for ax, (name, unit, scale) in zip(axes, [("f_max", "N", 1.0), ("l0", "mm", 1e3)]):
        for muscle, colour in (("LG", "#0072B2"), ("MG", "#D55E00")):
            mine = [r for r in rows if r["muscle"] == muscle]
            if not mine:
                continue
            x = np.array([r[f"{name}_table"] for r in mine]) * scale
            y = np.array([r[f"{name}_fit"] for r in mine]) * scale
            e = np.array([r[f"{name}_se"] for r in mine]) * scale
            ax.errorbar(x, y, yerr=e, fmt="o", color=colour, capsize=3, label=muscle)
        lo, hi = ax.get_xlim()
        ax.plot([lo, hi], [lo, hi], color="grey", lw=0.8)
        ax.set_xlabel(f"Table 3-1 ({unit})")
        ax.set_ylabel(f"calibrated ({unit}), ± SE")
        ax.set_title("F_max" if name == "f_max" else "fascicle slack length l0")
    axes[0].legend(frameon=False)
    fig.suptitle(f"One-element muscle calibrated per subject over eight conditions ({len(rows)} fits, Dask)")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def tasks(subjects, muscles, conditions, repeats) -> list[dict]:
    """Every trial of the cohort, each with its own seed."""
    out = []
    for subject in subjects:
        for muscle in muscles:
            for ci, (cadence, torque) in enumerate(conditions):
                for r in range(repeats):
                    seed = 1000 * subject + 100 * r + 10 * ci + MUSCLES.index(muscle)
                    out.append(dict(subject=subject, muscle=muscle, cadence=float(cadence), torque=float(torque),
                                    repeat=r, seed=seed))
    return out


def run(client, subjects=SUBJECTS, muscles=MUSCLES, conditions=CONDITIONS, repeats=2) -> list[dict]:
    """Scores the cohort on a Dask `client`: one task per trial, each carrying its subject's
    models (scattered to the workers once), gathered back in order."""
    work = tasks(subjects, muscles, conditions, repeats)
    keys = sorted({(w["subject"], w["muscle"]) for w in work})
    # Scattered as a one-element list: a scattered dict would name its futures by the
    # dict's keys ("one", "two", "scale"), the same for every subject.
    scattered = {k: client.scatter([models(*k)], broadcast=True)[0] for k in keys}
    futures = [client.submit(score, w, scattered[(w["subject"], w["muscle"])], pure=False) for w in work]
    return client.gather(futures)


def write_table(rows: list[dict], path: str) -> None:
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)


def summary(rows: list[dict]) -> dict:
    """Mean and standard error of r² per (muscle, condition, model)."""
    out = {}
    for row in rows:
        for model in ("one", "two"):
            out.setdefault((row["muscle"], row["cadence"], row["torque"], model), []).append(row[f"r2_{model}"])
    return {k: (float(np.mean(v)), float(np.std(v, ddof=1) / np.sqrt(len(v))) if len(v) > 1 else 0.0)
            for k, v in out.items()}


def write_figure(rows: list[dict], path: str) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    stats = summary(rows)
    muscles = sorted({r["muscle"] for r in rows})
    conditions = sorted({(r["cadence"], r["torque"]) for r in rows})
    fig, axes = plt.subplots(1, len(muscles), figsize=(5 * len(muscles), 3.6), squeeze=False, sharey=True)
    for ax, muscle in zip(axes[0], muscles):
        x = np.arange(len(conditions))
        for offset, model, colour in ((-0.12, "one", "black"), (0.12, "two", "#D55E00")):
            mean = [stats[(muscle, c, t, model)][0] for c, t in conditions]
            se = [stats[(muscle, c, t, model)][1] for c, t in conditions]
            ax.errorbar(x + offset, mean, yerr=se, fmt="o", color=colour, capsize=3, label=f"{model}-element")
        ax.set_xticks(x, [f"{c:.0f}\n{t:.0f}" for c, t in conditions])
        ax.set_xlabel("cadence (r.p.m.) / crank torque (N m)")
        ax.set_title(muscle)
        ax.set_ylim(0.0, 1.0)
    axes[0][0].set_ylabel("r² against the ultrasound-based force")
    axes[0][-1].legend(frameon=False)
    fig.suptitle(f"Table 3-4 over a synthetic cohort ({len(rows)} trials, Dask), mean ± SE")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--scheduler", help="a distributed scheduler's address (default: a LocalCluster)")
    parser.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes")
    parser.add_argument("--repeats", type=int, default=2, help="trials per subject, muscle and condition")
    parser.add_argument("--subjects", type=int, default=16, help="the first N subjects of Table 3-1")
    parser.add_argument("--out", default=".", help="folder for the table and the figure")
    parser.add_argument("--study", choices=["scores", "calibration"], default="scores",
                        help="Table 3-4's scores per trial, or each subject's calibration")
    args = parser.parse_args()
    from dask.distributed import Client, LocalCluster

    if args.scheduler:
        client = Client(args.scheduler)
    else:
        client = Client(LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True))
    subjects = range(1, args.subjects + 1)
    os.makedirs(args.out, exist_ok=True)
    if args.study == "calibration":
        with client:
            rows = run_calibration(client, subjects=subjects)
        write_table(rows, os.path.join(args.out, "cohort_calibration.csv"))
        write_calibration_figure(rows, os.path.join(args.out, "cohort_calibration.svg"))
        for r in rows:
            print(f"subject {r['subject']:2d} {r['muscle']}: F_max {r['f_max_fit']:6.0f} ± {r['f_max_se']:4.0f} N "
                  f"(Table 3-1 {r['f_max_table']:.0f}), l0 {1e3 * r['l0_fit']:5.1f} ± {1e3 * r['l0_se']:.1f} mm "
                  f"({1e3 * r['l0_table']:.1f}), r² {r['r2_mean']:.2f}")
        print(f"{len(rows)} calibrations -> {args.out}/cohort_calibration.csv, {args.out}/cohort_calibration.svg")
        return
    with client:
        rows = run(client, subjects=subjects, repeats=args.repeats)
    write_table(rows, os.path.join(args.out, "cohort.csv"))
    write_figure(rows, os.path.join(args.out, "cohort.svg"))
    for (muscle, cadence, torque, model), (mean, se) in sorted(summary(rows).items()):
        print(f"{muscle} {cadence:5.0f} {torque:4.0f} {model}-element r² {mean:.2f} ± {se:.2f}")
    print(f"{len(rows)} trials -> {args.out}/cohort.csv, {args.out}/cohort.svg")


if __name__ == "__main__":
    main()
