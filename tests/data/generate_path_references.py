#!/usr/bin/env python3
"""Writes the triceps surae and other ankle muscles' paths of OpenSim's
Rajagopal et al. (2016) lower-limb model (built on Arnold et al. 2010, the
model the thesis scaled, chapter 2.2.2) that the crate's synthetic chapter 2
lab and tests/cross_validation.rs use:

- `rajagopal_ankle_paths.csv`: musculotendon length (m) and the moment arm
  about ankle_angle_r (m, OpenSim's sign: r = -dl/dq, so plantarflexors are
  negative) of nine muscles over a grid of knee_angle_r (flexion, 0-120 deg)
  and ankle_angle_r (dorsiflexion positive, -40 to +30 deg), subtalar and
  mtp angles 0;
- `rajagopal_ankle_muscles.csv`: each muscle's max_isometric_force (N),
  optimal_fiber_length (m), tendon_slack_length (m) and
  pennation_angle_at_optimal (rad);
- `rajagopal_ankle_polynomials.csv`: least-squares polynomials (numpy.linalg
  .lstsq) of each length in (knee, ankle) in rad, total degree 5, monomials in
  graded lexicographic order (see musculotendon::PolynomialPath), and the
  same numbers with the muscle properties as Rust constants in
  `src/synthetic/rajagopal.rs` (the synthetic chapter 2 lab's paths);
  tests/cross_validation.rs checks the two agree, refits the polynomials in
  Rust and compares both with OpenSim's lengths and moment arms.

Usage (from the repository root):
    RAJAGOPAL_MODEL=path/to/Rajagopal2016.osim python3 tests/data/generate_path_references.py
with Models/Rajagopal/Rajagopal2016.osim of github.com/opensim-org/opensim-models
(commit 20a888b9655e73fb84963d6e03eee3752cf6074b when these files were written).
It runs in tests/data/.venv (generate_references.py's virtual environment).
The CSVs are committed: `cargo test` does not need Python.
"""
import itertools
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
PINS = ["numpy", "opensim==4.6"]
SCRIPT = "generate_path_references.py"
MUSCLES = ["gasmed_r", "gaslat_r", "soleus_r", "tibant_r", "fdl_r", "fhl_r", "perbrev_r", "perlong_r",
           "tibpost_r"]
DEGREE = 5


def monomials(coordinates, degree):
    """Exponent tuples of total degree <= `degree`, by total degree, then
    lexicographically descending (graded lexicographic order)."""
    out = []
    for total in range(degree + 1):
        out += sorted((e for e in itertools.product(range(total + 1), repeat=coordinates) if sum(e) == total),
                      reverse=True)
    return out


def main():
    import numpy as np
    import opensim as osim
    sys.path.insert(0, HERE)
    from generate_references import write

    model_path = os.environ["RAJAGOPAL_MODEL"]
    versions = f"opensim {osim.__version__}, numpy {np.__version__}, model Rajagopal2016.osim"
    osim.Logger.setLevelString("error")
    model = osim.Model(model_path)
    state = model.initSystem()
    coords = model.getCoordinateSet()
    knee, ankle = coords.get("knee_angle_r"), coords.get("ankle_angle_r")
    muscles = [model.getMuscles().get(n) for n in MUSCLES]
    rows = []
    for k in np.arange(0.0, 120.0 + 1e-9, 5.0):
        for a in np.arange(-40.0, 30.0 + 1e-9, 2.5):
            knee.setValue(state, np.radians(k))
            ankle.setValue(state, np.radians(a))
            model.realizePosition(state)
            row = [k, a]
            for m in muscles:
                row += [m.getLength(state), m.computeMomentArm(state, ankle)]
            rows.append(row)
    header = ["knee_angle_deg", "ankle_angle_deg"]
    for n in MUSCLES:
        header += [f"{n}_length", f"{n}_ankle_moment_arm"]
    write("rajagopal_ankle_paths.csv", header, rows, versions,
          "Rajagopal2016 musculotendon lengths (m) and ankle_angle_r moment arms (m, r = -dl/dq) over knee flexion x ankle dorsiflexion",
          script=SCRIPT)
    write("rajagopal_ankle_muscles.csv",
          ["muscle_index", "max_isometric_force", "optimal_fiber_length", "tendon_slack_length",
           "pennation_angle_at_optimal"],
          [(i, m.getMaxIsometricForce(), m.getOptimalFiberLength(), m.getTendonSlackLength(),
            m.getPennationAngleAtOptimalFiberLength()) for i, m in enumerate(muscles)],
          versions, "Rajagopal2016 muscle properties; muscle_index in the order " + " ".join(MUSCLES), script=SCRIPT)
    table = np.array(rows)
    q = np.radians(table[:, :2])
    exps = monomials(2, DEGREE)
    design = np.column_stack([q[:, 0] ** i * q[:, 1] ** j for i, j in exps])
    fits = []
    for index in range(len(MUSCLES)):
        lengths = table[:, 2 + 2 * index]
        coefficients, *_ = np.linalg.lstsq(design, lengths, rcond=None)
        fits.append([index, *coefficients])
        # Fit quality against OpenSim: length, and moment arm = -dl/d(ankle).
        arm = -sum(c * j * q[:, 0] ** i * q[:, 1] ** max(j - 1, 0) for c, (i, j) in zip(coefficients, exps))
        print(f"{MUSCLES[index]:>10}: length error {np.abs(design @ coefficients - lengths).max() * 1e3:.3f} mm, "
              f"moment arm error {np.abs(arm - table[:, 3 + 2 * index]).max() * 1e3:.3f} mm")
    write("rajagopal_ankle_polynomials.csv",
          ["muscle_index", *[f"c_{i}_{j}" for i, j in exps]], fits, versions,
          f"least-squares polynomial of each length in (knee flexion, ankle dorsiflexion) in rad, total degree {DEGREE}, graded lexicographic order",
          script=SCRIPT)
    rust = os.path.join(HERE, "..", "..", "src", "synthetic", "rajagopal.rs")
    with open(rust, "w") as f:
        f.write("//! Generated by tests/data/generate_path_references.py (do not edit): OpenSim's\n")
        f.write(f"//! Rajagopal et al. (2016) ankle muscles ({versions}).\n")
        f.write("//! tests/cross_validation.rs checks these against tests/data/rajagopal_ankle_*.csv.\n\n")
        f.write("/// Muscles, in the order of [`PROPERTIES`] and [`LENGTH_POLYNOMIALS`].\n")
        f.write(f"pub(crate) const MUSCLES: [&str; {len(MUSCLES)}] = {json_list(MUSCLES)};\n\n")
        f.write("/// max_isometric_force (N), optimal_fiber_length (m), tendon_slack_length (m),\n")
        f.write("/// pennation_angle_at_optimal (rad).\n")
        f.write(f"pub(crate) const PROPERTIES: [[f64; 4]; {len(MUSCLES)}] = [\n")
        for m in muscles:
            f.write(f"    [{m.getMaxIsometricForce()!r}, {m.getOptimalFiberLength()!r}, {m.getTendonSlackLength()!r}, "
                    f"{m.getPennationAngleAtOptimalFiberLength()!r}],\n")
        f.write("];\n\n")
        f.write(f"/// Total degree of [`LENGTH_POLYNOMIALS`].\npub(crate) const DEGREE: usize = {DEGREE};\n\n")
        f.write("/// Knee flexion and ankle dorsiflexion ranges of the fit, rad.\n")
        f.write(f"pub(crate) const BOUNDS: [[f64; 2]; 2] = [[0.0, {float(np.radians(120.0))!r}], [{float(np.radians(-40.0))!r}, {float(np.radians(30.0))!r}]];\n\n")
        f.write("/// MTU length (m) polynomials in (knee flexion, ankle dorsiflexion), rad.\n")
        f.write(f"pub(crate) const LENGTH_POLYNOMIALS: [[f64; {len(exps)}]; {len(MUSCLES)}] = [\n")
        for row in fits:
            f.write("    [" + ", ".join(repr(float(c)) for c in row[1:]) + "],\n")
        f.write("];\n")
    print("wrote src/synthetic/rajagopal.rs")


def json_list(names):
    return "[" + ", ".join(f'"{n}"' for n in names) + "]"


if __name__ == "__main__":
    sys.path.insert(0, HERE)
    from generate_references import main_in_venv

    main_in_venv(PINS, __file__, main)
