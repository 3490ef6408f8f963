#!/usr/bin/env python3
"""Times the thesis's one-element muscle force per sample in numpy, C (glibc),
MuJoCo and OpenSim (from Python) and in musculotendon, MuJoCo's own muscle
in MuJoCo (called from C) and in musculotendon, and one second of a
DeGrooteFregly2016Muscle forward simulation in OpenSim and in musculotendon's
musculotendon unit, in one run, and writes docs/performance.md.

Usage (from the repository root):  python3 benches/peers/run.py

It creates its own virtual environment in benches/peers/.venv and installs
numpy, mujoco and opensim==4.6 from PyPI there; nothing is installed globally.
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


def ensure_venv():
    python = os.path.join(VENV, "bin", "python")
    if not os.path.exists(python):
        venv.create(VENV, with_pip=True)
    subprocess.check_call([python, "-m", "pip", "install", "-q", "numpy", "mujoco", "opensim==4.6"])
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
    forward = opensim_forward(python)
    out = subprocess.check_output(
        ["cargo", "run", "--release", "--quiet", "--example", "peer_timing"], cwd=ROOT, text=True
    )
    ours = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 2 and parts[0].startswith("musculotendon"):
            ours[parts[0]] = float(parts[1])
        if len(parts) == 2 and parts[0].startswith("musculotendon_unit"):
            ours[parts[0]] = float(parts[1])
        if len(parts) == 2 and parts[0].startswith("sum_"):
            ours[parts[0]] = float(parts[1])
    reference = ours["musculotendon_kernel"]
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
        "Written by `python3 benches/peers/run.py` (it installs its peers into its own",
        "virtual environment). One run, one machine: ratios are comparable, absolute",
        "times depend on the machine.",
        "",
        f"- Date: {datetime.date.today().isoformat()}",
        f"- Machine: {cpu}, {os.cpu_count()} cores, {platform.system()} {platform.release()}",
        f"- Peers: numpy {versions['numpy']}, mujoco {versions['mujoco']}, opensim {versions['opensim']}",
        "",
        "## The thesis's one-element force (Eq. 3-1, 3-4 to 3-8), time per sample",
        "",
        "numpy, C and musculotendon evaluate the thesis's curves over 1 M states (the C",
        "results sum to musculotendon's to 1e-9); MuJoCo's and OpenSim's own (cheaper or",
        "similar) muscle curves are called per sample from Python over 20 000 states, as a",
        "user of those libraries' Python bindings would.",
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
    lines += open(os.path.join(ROOT, "benches", "peers", "limits.md")).read().splitlines()
    with open(os.path.join(ROOT, "docs", "performance.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    sys.exit(main())
