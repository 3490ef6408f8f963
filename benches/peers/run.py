#!/usr/bin/env python3
"""Times the thesis's one-element muscle force per sample in numpy, C (glibc),
MuJoCo and OpenSim (from Python) and in musculotendon, and MuJoCo's own muscle
in MuJoCo (called from C) and in musculotendon, in one run, and writes
docs/performance.md.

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
    out = subprocess.check_output(
        ["cargo", "run", "--release", "--quiet", "--example", "peer_timing"], cwd=ROOT, text=True
    )
    ours = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 2 and parts[0].startswith("musculotendon"):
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
    lines += open(os.path.join(ROOT, "benches", "peers", "limits.md")).read().splitlines()
    with open(os.path.join(ROOT, "docs", "performance.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    sys.exit(main())
