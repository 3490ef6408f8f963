#!/usr/bin/env python3
"""Times the thesis's one-element muscle force per sample in numpy, C (glibc),
MuJoCo and OpenSim (from Python) and in musculotendon, MuJoCo's own muscle
in MuJoCo (called from C) and in musculotendon, and one second of a
DeGrooteFregly2016Muscle forward simulation in OpenSim and in musculotendon's
musculotendon unit, in one run, and writes docs/performance.md.

Usage (from the repository root):  python3 benches/peers/run.py

It creates its own virtual environment in benches/peers/.venv and installs
numpy, mujoco, opensim==4.6, scipy and ezc3d from PyPI there; nothing is
installed globally. The lab-data rows time scipy's sosfiltfilt, ezc3d's C3D
reader and OpenSim's .sto reader on files the script writes to a temporary
directory, and the crate (`peer_timing` with MUSCULOTENDON_PEER_LAB set) on the
same signals and files.
The C peers (benches/peers/c_peers.c) are built with the system's `cc` against
the headers and libmujoco of the mujoco wheel; without a C compiler their rows
are left out.
"""
import datetime
import os
import platform
import subprocess
import sys
import venv

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
VENV = os.path.join(ROOT, "benches", "peers", ".venv")


# Where benches/peers/guide.md takes this run's tables, and the first of them.
GUIDE_MARKER = "<!-- the peer tables, written by run.py -->"
FIRST_TABLE = "## The thesis's one-element force (Eq. 3-1, 3-4 to 3-8), time per sample"


def ensure_venv():
    python = os.path.join(VENV, "bin", "python")
    if not os.path.exists(python):
        venv.create(VENV, with_pip=True)
    subprocess.check_call([python, "-m", "pip", "install", "-q", "numpy", "mujoco", "opensim==4.6", "scipy==1.17.1",
                           "ezc3d==1.7.2", "maturin==1.16.0"])
    # The crate's Python package, built from this checkout (python/, docs/python.md).
    wheels = os.path.join(ROOT, "target", "peer-wheels")
    subprocess.check_call([os.path.join(VENV, "bin", "maturin"), "build", "--release", "--quiet", "--manifest-path",
                           os.path.join(ROOT, "python", "Cargo.toml"), "--out", wheels], cwd=ROOT)
    newest = max((os.path.join(wheels, w) for w in os.listdir(wheels) if w.endswith(".whl")), key=os.path.getmtime)
    subprocess.check_call([python, "-m", "pip", "install", "-q", "--force-reinstall", "--no-deps", newest])
    return python


MEASURE = r'''
import json, math, time
import numpy as np
import mujoco
import opensim as osim

N = 1_000_000
L0 = 0.055
i = np.arange(N, dtype=np.float64)
t = lambda k: np.sin(i * k) * 0.5 + 0.5
length = L0 * (0.6 + 0.9 * t(0.001))
velocity = L0 * (-5.0 + 7.0 * t(0.0013))
pennation = 0.2 + 0.3 * t(0.0007)
activation = t(0.0011)

def thesis_numpy(l, v, b, a):
    x = l / L0
    vh = v / L0
    fa = np.exp(-np.abs((x ** 0.6 - 1.0) / 0.3) ** 2.3)
    fp = np.where(x > 1.0, np.maximum(2.64 * x * x - 5.30 * x + 2.66, 0.0), 0.0)
    r = -vh / 7.5
    conc = np.maximum((1.0 - r) / (1.0 + r / 0.235), 0.0)
    ecc = 1.5 - 0.5 * (1.0 - r) / (1.0 - 7.56 * r / 0.235)
    fv = np.where(vh <= 0.0, conc, ecc)
    return 1179.0 * (a * fa * fv + fp) * np.cos(b)

def best(f, reps=3):
    out = math.inf
    for _ in range(reps):
        s = time.perf_counter(); f(); out = min(out, time.perf_counter() - s)
    return out

res = {}
res["numpy (thesis equations, vectorised)"] = best(lambda: thesis_numpy(length, velocity, pennation, activation)) / N * 1e9

import musculotendon as mt
muscle = mt.OneElementThesisMuscle(max_isometric_force=1179.0, fascicle_slack_length=L0)
out = np.empty(N)
res["musculotendon from Python (`OneElementThesisMuscle.force`, `out=`)"] = best(
    lambda: muscle.force(fascicle_length=length, fascicle_velocity=velocity, pennation=pennation,
                         activation=activation, out=out), reps=15) / N * 1e9
res["_sum_python"] = float(out.sum())

M = 20_000
lr = np.array([0.5, 1.5]); prm = np.array([0.75, 1.05, -1.0, 200.0, 0.5, 1.6, 1.5, 1.3, 1.2])
def mj():
    for k in range(M):
        ln = 0.5 + length[k] / L0 * 0.3  # actuator length inside the length range
        mujoco.mju_muscleGain(ln, velocity[k], lr, 1.0, prm) * activation[k] + mujoco.mju_muscleBias(ln, lr, 1.0, prm)
res["MuJoCo mju_muscleGain + mju_muscleBias (from Python)"] = best(mj) / M * 1e9

m = osim.DeGrooteFregly2016Muscle()
def os_():
    for k in range(M):
        x = length[k] / L0
        v = velocity[k] / L0 / 10.0
        (activation[k] * m.calcActiveForceLengthMultiplier(x) * m.calcForceVelocityMultiplier(v) + m.calcPassiveForceMultiplier(x)) * math.cos(pennation[k])
res["OpenSim 4.6 DeGrooteFregly2016 curves (from Python)"] = best(os_) / M * 1e9
res["_versions"] = {"numpy": np.__version__, "mujoco": mujoco.__version__, "opensim": osim.__version__}
print(json.dumps(res))
'''


# One DeGrooteFregly2016Muscle over 1 s, as tests/data/degroote_forward_pennate.csv
# (tests/data/generate_references.py), at integrator accuracy 1e-8 and 1e-6: CPU
# seconds for the integration with an output every 1 ms (as the crate reports
# every sample) and as one integrate call, and the largest tendon-force
# difference from the committed 1e-10 reference, in F_max.
FORWARD = r'''
import json, math, sys, time
import opensim as osim
sys.path.insert(0, ROOT_TESTS)
import generate_references as g

p = g.forward_parameters("pennate")
reference = [float(l.split(",")[7]) for l in open(ROOT_TESTS + "/degroote_forward_pennate.csv")
             if l[0].isdigit()]

def build(accuracy):
    model = osim.Model()
    body = osim.Body("b", 1.0, osim.Vec3(0), osim.Inertia(1))
    model.addBody(body)
    joint = osim.SliderJoint("j", model.getGround(), osim.Vec3(0), osim.Vec3(0), body, osim.Vec3(0), osim.Vec3(0))
    model.addJoint(joint)
    c = joint.updCoordinate()
    c.setRangeMin(0.0); c.setRangeMax(1.0)
    c.setPrescribedFunction(osim.Sine(p["mtu_amp"], p["mtu_omega"], 0.0, p["mtu_offset"]))
    c.setDefaultIsPrescribed(True); c.setDefaultValue(p["mtu_offset"])
    m = osim.DeGrooteFregly2016Muscle()
    m.setName("m"); m.set_max_isometric_force(p["fmax"]); m.set_optimal_fiber_length(p["lopt"])
    m.set_tendon_slack_length(p["ls"]); m.set_pennation_angle_at_optimal(math.radians(p["alpha_deg"]))
    m.set_default_activation(p["a0"])
    m.addNewPathPoint("p0", model.getGround(), osim.Vec3(0, 0, 0)); m.addNewPathPoint("p1", body, osim.Vec3(0, 0, 0))
    model.addForce(m)
    ctl = osim.PrescribedController(); ctl.addActuator(m)
    ctl.prescribeControlForActuator("m", osim.Sine(p["u_amp"], p["u_omega"], 0.0, p["u_offset"]))
    model.addController(ctl)
    state = model.initSystem(); model.equilibrateMuscles(state)
    manager = osim.Manager(model); manager.setIntegratorAccuracy(accuracy); manager.initialize(state)
    return model, m, manager

res = {}
for accuracy in (1e-8, 1e-6):
    best_each, best_once, error = math.inf, math.inf, 0.0
    for _ in range(3):
        model, m, manager = build(accuracy)
        start = time.process_time()
        forces = []
        for k in range(1, 1001):
            state = manager.integrate(k * 1e-3)
            model.realizeDynamics(state)
            forces.append(m.getTendonForce(state))
        best_each = min(best_each, time.process_time() - start)
        error = max(abs(f - r) / p["fmax"] for f, r in zip(forces, reference[1:]))
        model, m, manager = build(accuracy)
        start = time.process_time()
        manager.integrate(1.0)
        best_once = min(best_once, time.process_time() - start)
    res[f"{accuracy:g}"] = {"each_ms": best_each, "once": best_once, "error": error}
print(json.dumps(res))
'''


# The classical EMG route's filter and lab files: scipy's sosfiltfilt of a 4th-order
# Butterworth band-pass (20-450 Hz) over 8 channels x 15 s at 2 kHz (the signals of
# benches/emg.rs), as one (8, n) array and channel by channel; ezc3d reading a C3D of 40
# markers at 100 Hz and 16 analog channels at 2 kHz over 15 s; OpenSim's TimeSeriesTable
# reading a .sto of 100 columns x 15 000 rows. Seconds, best of 7.
LAB = r'''
import json, os, sys, time
import numpy as np
import scipy, scipy.signal as signal
import ezc3d
import opensim as osim

out_dir = sys.argv[1]
def best(f, reps=7):
    t = float("inf")
    for _ in range(reps):
        s = time.perf_counter(); f(); t = min(t, time.perf_counter() - s)
    return t

n = 15 * 2000
i = np.arange(n)
x = np.array([np.sin(i * (7 + ch) * 0.0137) + np.cos(i * 31 * 0.2) * 0.3 for ch in range(8)])
sos = signal.butter(4, [20.0, 450.0], btype="bandpass", fs=2000.0, output="sos")
res = {}
res["scipy_filtfilt_array"] = best(lambda: signal.sosfiltfilt(sos, x, axis=-1))
res["scipy_filtfilt_each"] = best(lambda: [signal.sosfiltfilt(sos, x[ch]) for ch in range(8)])
res["scipy_filtfilt_sum"] = float(signal.sosfiltfilt(sos, x, axis=-1).sum())

c = ezc3d.c3d()
frames = 1500
c["parameters"]["POINT"]["RATE"]["value"] = [100]
c["parameters"]["POINT"]["LABELS"]["value"] = tuple(f"M{k:02d}" for k in range(40))
c["parameters"]["POINT"]["UNITS"]["value"] = ["mm"]
rng = np.random.default_rng(1)
pts = np.ones((4, 40, frames)); pts[:3] = rng.standard_normal((3, 40, frames)) * 100.0
c["data"]["points"] = pts
c["parameters"]["ANALOG"]["RATE"]["value"] = [2000]
c["parameters"]["ANALOG"]["LABELS"]["value"] = tuple(f"EMG{k:02d}" for k in range(16))
c["parameters"]["ANALOG"]["UNITS"]["value"] = tuple("V" for k in range(16))
c["data"]["analogs"] = rng.standard_normal((1, 16, frames * 20)) * 1e-3
c3d_path = os.path.join(out_dir, "peer.c3d")
c.write(c3d_path)
res["ezc3d_read_c3d"] = best(lambda: ezc3d.c3d(c3d_path))

table = osim.TimeSeriesTable()
labels = [f"muscle_{k:03d}" for k in range(100)]
table.setColumnLabels(labels)
values = rng.standard_normal((15000, 100))
for r in range(15000):
    table.appendRow(r / 1000.0, osim.RowVector(values[r].tolist()))
sto_path = os.path.join(out_dir, "peer.sto")
osim.STOFileAdapter.write(table, sto_path)
res["opensim_read_sto"] = best(lambda: osim.TimeSeriesTable(sto_path), reps=3)
res["_versions"] = {"scipy": scipy.__version__, "ezc3d": "1.7.2"}
print(json.dumps(res))
'''


def lab_peers(python, out_dir):
    out = subprocess.check_output([python, "-c", LAB, out_dir], text=True)
    return eval(out.strip().splitlines()[-1])


def opensim_forward(python):
    code = FORWARD.replace("ROOT_TESTS", repr(os.path.join(ROOT, "tests", "data")))
    out = subprocess.check_output([python, "-c", code], text=True)
    return eval(out.strip().splitlines()[-1])


def c_peers(python):
    """Builds and runs c_peers.c at -O3 and -O3 -ffast-math; {} without a C compiler."""
    import shutil
    import tempfile
    cc = shutil.which("cc") or shutil.which("gcc")
    if cc is None:
        return {}
    mj = subprocess.check_output([python, "-c", "import mujoco, os; print(os.path.dirname(mujoco.__file__))"],
                                 text=True).strip()
    lib = [os.path.join(mj, f) for f in os.listdir(mj) if f.startswith("libmujoco.so")][0]
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        for flags, tag in [(["-O3"], ""), (["-O3", "-ffast-math"], "_fastmath")]:
            exe = os.path.join(tmp, "c_peers" + tag)
            subprocess.check_call([cc, *flags, "-o", exe, os.path.join(ROOT, "benches", "peers", "c_peers.c"),
                                   "-I" + os.path.join(mj, "include"), lib, "-lm", "-Wl,-rpath," + mj])
            for line in subprocess.check_output([exe], text=True).splitlines():
                name, value = line.split()
                out[name + tag] = float(value)
    return out


def main():
    python = ensure_venv()
    c = c_peers(python)
    peers = eval(subprocess.check_output([python, "-c", MEASURE], text=True).strip().splitlines()[-1].replace("null", "None"))
    versions = peers.pop("_versions")
    sum_python = peers.pop("_sum_python")
    forward = opensim_forward(python)
    import tempfile
    lab_dir = tempfile.mkdtemp(prefix="musculotendon_peers_")
    lab = lab_peers(python, lab_dir)
    lab_versions = lab.pop("_versions")
    out = subprocess.check_output(
        ["cargo", "run", "--release", "--quiet", "--example", "peer_timing"], cwd=ROOT, text=True,
        env=dict(os.environ, MUSCULOTENDON_PEER_LAB=lab_dir),
    )
    ours = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 2 and parts[0].startswith("musculotendon"):
            ours[parts[0]] = float(parts[1])
        if len(parts) == 2 and parts[0].startswith("musculotendon_unit"):
            ours[parts[0]] = float(parts[1])
        if len(parts) == 2 and parts[0].startswith(("sum_", "lab_")):
            ours[parts[0]] = float(parts[1])
    reference = ours["musculotendon_kernel"]
    # The binding does the same work: its forces sum to the crate's.
    assert abs(sum_python - ours["sum_thesis"]) <= 1e-9 * abs(ours["sum_thesis"]), (sum_python, ours["sum_thesis"])
    rows = [("musculotendon prepared kernel (`batch_kernel().force_into`, tabulated Otten curve, f64)",
             ours["musculotendon_kernel"]),
            ("musculotendon batch (`force_batch_into`, f64)", ours["musculotendon_batch"]),
            ("musculotendon scalar API (`force`, per state, validated)", ours["musculotendon_scalar"])]
    if c:
        # Same work: the C results must sum to ours.
        for key in ("sum_thesis", "sum_mujoco"):
            assert abs(c[key] - ours[key]) <= 1e-9 * abs(ours[key]), (key, c[key], ours[key])
        rows += [("C, glibc pow/exp/cos, -O3 (thesis equations, scalar)", c["thesis_c"]),
                 ("C, glibc, -O3 -ffast-math", c["thesis_c_fastmath"])]
    rows += list(peers.items())
    mujoco_rows = [("musculotendon `mujoco::MujocoMuscle` (`actuator_force`, scalar)", ours["musculotendon_mujoco"])]
    if c:
        mujoco_rows.append(("MuJoCo mju_muscleGain · act + mju_muscleBias, called from C (-O3)", c["mujoco_c"]))
    mujoco_rows.append(("MuJoCo mju_muscleGain + mju_muscleBias (from Python)",
                        peers["MuJoCo mju_muscleGain + mju_muscleBias (from Python)"]))
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    lines = [
        "# Performance",
        "",
        "What the crate's models cost, how to pick the fast path, and how to measure it.",
        "The tables were written by `python3 benches/peers/run.py` (it installs its peers",
        "into its own virtual environment) in one run on one machine: ratios are",
        "comparable, absolute times depend on the machine.",
        "",
        f"- Date: {datetime.date.today().isoformat()}",
        f"- Machine: {cpu}, {os.cpu_count()} cores, {platform.system()} {platform.release()}",
        f"- Peers: numpy {versions['numpy']}, mujoco {versions['mujoco']}, opensim {versions['opensim']}",
        "",
        FIRST_TABLE,
        "",
        "numpy, C and musculotendon evaluate the thesis's curves over 1 M states (the C",
        "results sum to musculotendon's to 1e-9); MuJoCo's and OpenSim's own (cheaper or",
        "similar) muscle curves are called per sample from Python over 20 000 states, as a",
        "user of those libraries' Python bindings would. The crate's Python package calls the",
        "prepared kernel on numpy arrays in place (`docs/python.md`); its forces sum to the",
        "crate's to 1e-9.",
        "",
        "| implementation | ns per sample | ratio to the musculotendon prepared kernel |",
        "|---|---:|---:|",
    ]
    for name, ns in rows:
        lines.append(f"| {name} | {ns:.1f} | {ns / reference:.1f} |")
    lines += [
        "",
        "## MuJoCo's muscle (gain · act + bias, default `prm`), the same work, time per sample",
        "",
        "The same 1 M states through MuJoCo's piecewise-quadratic curves: MuJoCo's own",
        "functions called from C against the wheel's libmujoco, and the crate's",
        "`MujocoMuscle`, which reproduces them bit for bit (`docs/validation.md`; here the",
        "two result series sum to the same value to 1e-9).",
        "",
        "| implementation | ns per sample | ratio to musculotendon |",
        "|---|---:|---:|",
    ]
    for name, ns in mujoco_rows:
        lines.append(f"| {name} | {ns:.1f} | {ns / mujoco_rows[0][1]:.1f} |")
    lines += [
        "",
        "## A musculotendon unit over one second: OpenSim's forward simulation and the crate",
        "",
        "One `DeGrooteFregly2016Muscle` (10° pennation, default tendon) driven for 1 s by a",
        "prescribed MTU length and excitation (`tests/data/degroote_forward_pennate.csv`). CPU",
        "seconds per simulated second, with an output every 1 ms (OpenSim: `Manager.integrate`",
        "to each output time and `realizeDynamics`; the crate reports every sample), and the",
        "largest tendon-force difference from OpenSim's run at accuracy 1e-10, in F_max.",
        "",
        "| implementation | CPU s per simulated s | largest difference (F_max) | OpenSim at 1e-8 / this |",
        "|---|---:|---:|---:|",
    ]
    opensim_8 = forward["1e-08"]["each_ms"]
    unit_rows = [
        ("musculotendon `simulate_adaptive`, tolerance 1e-8 (Dormand–Prince 5(4))",
         ours["musculotendon_unit_adaptive"], ours["musculotendon_unit_adaptive_error"]),
        ("musculotendon `simulate`, BDF2 at 1 kHz", ours["musculotendon_unit_fixed_1khz"],
         ours["musculotendon_unit_fixed_1khz_error"]),
        ("musculotendon `simulate`, BDF2 at 8 kHz", ours["musculotendon_unit_fixed_8khz"],
         ours["musculotendon_unit_fixed_8khz_error"]),
        ("OpenSim 4.6, accuracy 1e-8, output every 1 ms", forward["1e-08"]["each_ms"], forward["1e-08"]["error"]),
        ("OpenSim 4.6, accuracy 1e-8, one `integrate(1.0)`", forward["1e-08"]["once"], float("nan")),
        ("OpenSim 4.6, accuracy 1e-6, output every 1 ms", forward["1e-06"]["each_ms"], forward["1e-06"]["error"]),
    ]
    for name, seconds, error in unit_rows:
        err = "—" if error != error else f"{error:.1e}"
        lines.append(f"| {name} | {seconds:.2e} | {err} | {opensim_8 / seconds:.0f} |")
    # Same work: the crate's filtered signals sum to scipy's.
    assert abs(ours["lab_filtfilt_sum"] - lab["scipy_filtfilt_sum"]) <= 1e-9 * max(1.0, abs(lab["scipy_filtfilt_sum"]))
    lines += [
        "",
        "## Lab data: the EMG filter and reading files",
        "",
        f"scipy {lab_versions['scipy']}, ezc3d {lab_versions['ezc3d']} and OpenSim {versions['opensim']} from Python,",
        "the crate from Rust, on the same signals and files (the filtered signals sum to scipy's",
        "to 1e-9). Milliseconds, best of several runs.",
        "",
        "| work | peer | peer (ms) | musculotendon | musculotendon (ms) | peer / musculotendon |",
        "|---|---|---:|---|---:|---:|",
    ]
    lab_rows = [
        ("4th-order Butterworth band-pass, forward and backward, 8 channels × 15 s at 2 kHz",
         "scipy `sosfiltfilt` of the (8, n) array", lab["scipy_filtfilt_array"],
         "`Sos::filtfilt_channels`", ours["lab_filtfilt_channels"]),
        ("the same into reused buffers (filtering trial after trial)", "scipy `sosfiltfilt` of the (8, n) array",
         lab["scipy_filtfilt_array"], "`Sos::filtfilt_channels_into`", ours["lab_filtfilt_channels_into"]),
        ("the same, channel by channel", "scipy `sosfiltfilt` per channel", lab["scipy_filtfilt_each"],
         "`Sos::filtfilt` per channel", ours["lab_filtfilt_each"]),
        ("read a C3D: 40 markers at 100 Hz, 16 analog channels at 2 kHz, 15 s", "`ezc3d.c3d`",
         lab["ezc3d_read_c3d"], "`io::read_c3d`", ours["lab_read_c3d"]),
        ("read a .sto: 100 columns × 15 000 rows", "`opensim.TimeSeriesTable`", lab["opensim_read_sto"],
         "`io::read_sto`", ours["lab_read_sto"]),
    ]
    for work, peer, tp, mine, tm in lab_rows:
        lines.append(f"| {work} | {peer} | {tp * 1e3:.2f} | {mine} | {tm * 1e3:.2f} | {tp / tm:.1f} |")
    import shutil
    shutil.rmtree(lab_dir, ignore_errors=True)
    # The page for users: the guide (benches/peers/guide.md) with this run's tables where it
    # says; the development record stays in benches/peers/limits.md, linked from the guide.
    guide = open(os.path.join(ROOT, "benches", "peers", "guide.md")).read()
    before, after = guide.split(GUIDE_MARKER)
    split = lines.index(FIRST_TABLE)
    header, tables = lines[:split], lines[split:]
    lines = header + before.rstrip().splitlines() + [""] + tables + [""] + after.strip().splitlines()
    with open(os.path.join(ROOT, "docs", "performance.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    sys.exit(main())
