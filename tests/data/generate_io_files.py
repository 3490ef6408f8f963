#!/usr/bin/env python3
"""Writes the lab files that tests/io.rs reads with the crate's readers, each
written by the tool its users trust, and what those tools read back from files
the crate wrote.

Usage (from the repository root):  python3 tests/data/generate_io_files.py

It runs in tests/data/.venv (the virtual environment of generate_references.py,
created there if missing, with the pins below) and writes tests/data/io/. The
files are committed: `cargo test` does not need Python.

OpenSim 4.6 (Python package)
- `leg.osim`: a model built with OpenSim's API (a slider, a knee and an ankle
  pin) with four muscles: a DeGrooteFregly2016Muscle, a
  Millard2012EquilibriumMuscle and a Thelen2003Muscle with non-default
  parameters, and a RigidTendonMuscle (a type the crate does not model);
  printed by Model.printToXML.
- `motion.mot`: the coordinates over 1 s at 100 Hz, angles in degrees
  (inDegrees=yes), written by STOFileAdapter.
- `leg_MuscleAnalysis_*.sto`: AnalyzeTool's MuscleAnalysis of that motion:
  musculotendon lengths, tendon forces, and the moment arms and moments about
  the knee and the ankle.
- `markers.trc`: two markers in mm at 100 Hz with one missing sample, written
  by TRCFileAdapter.
- `opensim_read_back.csv`: what OpenSim's STOFileAdapter reads from
  `written_by_crate.sto` (a file the crate's writer produced; tests/io.rs checks
  the writer still writes exactly it).

ezc3d (Python package)
- `float.c3d`: markers (mm) and analog channels written by ezc3d.
- `cycling.c3d`: three EMG channels (mV, 2 kHz) and a pedal marker over the
  1 s of `motion.mot`, written by ezc3d, for examples/lab_trial.rs.
- `integer_intel.c3d`, `integer_dec.c3d`, `float_dec.c3d`, `float_mips.c3d`:
  integer-format (Intel, DEC) and float (DEC, big-endian MIPS) files of the
  same data, packed here byte by byte with analog scales, offsets and a
  general scale, then read by ezc3d; their values as ezc3d reads them are in
  `c3d_ezc3d_read.csv`, which the crate's reader must match (ezc3d does not
  read MIPS files: the crate's reading of that one is compared with its
  reading of `float_dec.c3d`).
- `ezc3d_read_back.csv`: what ezc3d reads from `written_by_crate.c3d`.
"""
import math
import os
import shutil
import struct
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "io")
PINS = ["numpy", "opensim==4.6", "ezc3d==1.7.2"]
SCRIPT = "generate_io_files.py"

sys.path.insert(0, HERE)
from generate_references import in_venv, run_in_venv  # noqa: E402


def opensim_files(osim, np):
    model = osim.Model()
    model.setName("leg")
    thigh = osim.Body("thigh", 8.0, osim.Vec3(0), osim.Inertia(0.1))
    shank = osim.Body("shank", 3.5, osim.Vec3(0), osim.Inertia(0.05))
    foot = osim.Body("foot", 1.0, osim.Vec3(0), osim.Inertia(0.01))
    for b in (thigh, shank, foot):
        model.addBody(b)
    slide = osim.SliderJoint("slide", model.getGround(), osim.Vec3(0, 1.0, 0), osim.Vec3(0), thigh,
                             osim.Vec3(0), osim.Vec3(0))
    knee = osim.PinJoint("knee", thigh, osim.Vec3(0, -0.4, 0), osim.Vec3(0), shank, osim.Vec3(0), osim.Vec3(0))
    ankle = osim.PinJoint("ankle", shank, osim.Vec3(0, -0.4, 0), osim.Vec3(0), foot, osim.Vec3(0), osim.Vec3(0))
    slide.updCoordinate().setName("slide_tx")
    knee.updCoordinate().setName("knee_angle")
    ankle.updCoordinate().setName("ankle_angle")
    for j in (slide, knee, ankle):
        model.addJoint(j)

    mg = osim.DeGrooteFregly2016Muscle()
    mg.setName("mg")
    mg.set_max_isometric_force(1500.0)
    mg.set_optimal_fiber_length(0.055)
    mg.set_tendon_slack_length(0.34)
    mg.set_pennation_angle_at_optimal(0.3)
    mg.set_max_contraction_velocity(12.0)
    mg.set_tendon_strain_at_one_norm_force(0.06)
    mg.set_passive_fiber_strain_at_one_norm_force(0.7)
    mg.set_active_force_width_scale(1.2)
    mg.set_activation_time_constant(0.02)
    mg.set_deactivation_time_constant(0.07)
    mg.set_activation_dynamics_smoothing(0.2)
    mg.addNewPathPoint("origin", thigh, osim.Vec3(-0.03, -0.38, 0))
    mg.addNewPathPoint("insertion", foot, osim.Vec3(-0.05, 0.02, 0))

    lg = osim.Millard2012EquilibriumMuscle("lg", 700.0, 0.065, 0.33, 0.2)
    lg.set_fiber_damping(0.05)
    lg.set_max_contraction_velocity(11.0)
    lg.set_activation_time_constant(0.012)
    lg.set_deactivation_time_constant(0.045)
    lg.set_minimum_activation(0.02)
    lg.set_min_control(0.02)
    afl = lg.upd_ActiveForceLengthCurve()
    afl.set_min_norm_active_fiber_length(0.45)
    afl.set_transition_norm_fiber_length(0.8)
    afl.set_max_norm_active_fiber_length(1.7)
    afl.set_shallow_ascending_slope(0.9)
    afl.set_minimum_value(0.05)
    ffl = lg.upd_FiberForceLengthCurve()
    ffl.set_strain_at_zero_force(0.02)
    ffl.set_strain_at_one_norm_force(0.65)
    fv = lg.upd_ForceVelocityCurve()
    fv.set_concentric_curviness(0.5)
    fv.set_max_eccentric_velocity_force_multiplier(1.6)
    tfl = lg.upd_TendonForceLengthCurve()
    tfl.set_strain_at_one_norm_force(0.045)
    lg.addNewPathPoint("origin", thigh, osim.Vec3(-0.02, -0.39, 0.02))
    lg.addNewPathPoint("insertion", foot, osim.Vec3(-0.05, 0.02, 0.01))

    sol = osim.Thelen2003Muscle("sol", 3500.0, 0.04, 0.30, 0.4)
    sol.set_FmaxTendonStrain(0.05)
    sol.set_FmaxMuscleStrain(0.5)
    sol.set_KshapeActive(0.5)
    sol.set_KshapePassive(4.0)
    sol.set_Af(0.3)
    sol.set_Flen(1.5)
    sol.set_activation_time_constant(0.02)
    sol.set_deactivation_time_constant(0.06)
    sol.addNewPathPoint("origin", shank, osim.Vec3(-0.02, -0.05, 0))
    sol.addNewPathPoint("insertion", foot, osim.Vec3(-0.05, 0.02, 0))

    ta = osim.RigidTendonMuscle("ta", 900.0, 0.09, 0.22, 0.1)
    ta.addNewPathPoint("origin", shank, osim.Vec3(0.02, -0.1, 0))
    ta.addNewPathPoint("insertion", foot, osim.Vec3(0.06, 0.0, 0))
    for m in (mg, lg, sol, ta):
        model.addForce(m)
    model.finalizeConnections()
    model.initSystem()
    model.printToXML(os.path.join(OUT, "leg.osim"))

    # The motion: 1 s at 100 Hz, angles in degrees.
    t = np.arange(101) / 100.0
    table = osim.TimeSeriesTable()
    table.setColumnLabels(["slide_tx", "knee_angle", "ankle_angle"])
    for ti in t:
        row = [0.01 * ti, -20.0 + 15.0 * math.sin(2 * math.pi * ti), 10.0 * math.sin(2 * math.pi * ti + 0.5)]
        table.appendRow(float(ti), osim.RowVector(row))
    table.addTableMetaDataString("inDegrees", "yes")
    osim.STOFileAdapter.write(table, os.path.join(OUT, "motion.mot"))

    tool = osim.AnalyzeTool()
    tool.setName("leg")
    tool.setModelFilename(os.path.join(OUT, "leg.osim"))
    tool.setCoordinatesFileName(os.path.join(OUT, "motion.mot"))
    tool.setLowpassCutoffFrequency(-1)
    tool.setStartTime(0.0)
    tool.setFinalTime(1.0)
    tool.setResultsDir(os.path.join(OUT, "analysis"))
    analysis = osim.MuscleAnalysis()
    analysis.setStepInterval(1)
    analysis.setComputeMoments(True)
    tool.getAnalysisSet().cloneAndAppend(analysis)
    # A tool read from its setup file loads the model and the motion as OpenSim's GUI does.
    setup = os.path.join(OUT, "analyze_setup.xml")
    tool.printToXML(setup)
    osim.AnalyzeTool(setup).run()
    os.remove(setup)
    keep = ["Length", "TendonForce", "MomentArm_knee_angle", "MomentArm_ankle_angle", "Moment_knee_angle",
            "Moment_ankle_angle"]
    for k in keep:
        name = f"leg_MuscleAnalysis_{k}.sto"
        shutil.copy(os.path.join(OUT, "analysis", name), os.path.join(OUT, name))
    shutil.rmtree(os.path.join(OUT, "analysis"))

    # Markers in mm; the second marker is missing at frame 5 (NaN, written as an empty cell).
    markers = osim.TimeSeriesTableVec3()
    markers.setColumnLabels(["HEEL", "TOE"])
    for i in range(11):
        ti = i / 100.0
        heel = osim.Vec3(100.0 + 10.0 * i, 50.0, 20.0 - i)
        toe = osim.Vec3(float("nan"), float("nan"), float("nan")) if i == 5 else osim.Vec3(300.0, 55.0 + i, 21.0)
        markers.appendRow(ti, osim.RowVectorVec3([heel, toe]))
    markers.addTableMetaDataString("DataRate", "100")
    markers.addTableMetaDataString("Units", "mm")
    osim.TRCFileAdapter().write(markers, os.path.join(OUT, "markers.trc"))
    # The adapter writes the absolute path in the first line; keep the committed file machine-free.
    with open(os.path.join(OUT, "markers.trc")) as f:
        lines = f.read().split("\n")
    lines[0] = lines[0].replace(os.path.join(OUT, "markers.trc"), "markers.trc")
    with open(os.path.join(OUT, "markers.trc"), "w") as f:
        f.write("\n".join(lines))

    opensim_read_back(osim)


def opensim_read_back(osim):
    """What OpenSim's STOFileAdapter reads from the crate's `written_by_crate.sto`: its
    columns, and the units the crate keeps in the `columnUnits` metadata (as `[unit]` in the
    CSV's header)."""
    crate_file = os.path.join(OUT, "written_by_crate.sto")
    if os.path.exists(crate_file):
        back = osim.TimeSeriesTable(crate_file)
        labels = list(back.getColumnLabels())
        units = back.getTableMetaDataAsString("columnUnits").split("\t")
        rows = []
        for i in range(back.getNumRows()):
            row = back.getRowAtIndex(i)
            rows.append([back.getIndependentColumn()[i]] + [row[j] for j in range(len(labels))])
        write_csv("opensim_read_back.csv", ["time"] + [f"{l} [{u}]" for l, u in zip(labels, units)], rows,
                  f"OpenSim {osim.__version__}: STOFileAdapter's reading of written_by_crate.sto "
                  "(units from its columnUnits metadata)")


def write_csv(name, header, rows, note):
    with open(os.path.join(OUT, name), "w") as f:
        f.write(f"# {note}\n# generated by tests/data/{SCRIPT}\n")
        f.write(",".join(header) + "\n")
        for row in rows:
            f.write(",".join(repr(float(x)) for x in row) + "\n")
    print(f"wrote {len(rows):5d} rows to tests/data/io/{name}")


# A hand-packed C3D (C3D.org's format description): header block, parameter blocks, data.
class C3dPacker:
    def __init__(self, processor):
        self.processor = processor  # 84 Intel, 85 DEC, 86 MIPS
        self.endian = ">" if processor == 86 else "<"

    def i16(self, v):
        return struct.pack(self.endian + "h", v)

    def u16(self, v):
        return struct.pack(self.endian + "H", v)

    def f32(self, v):
        if self.processor == 85:
            # DEC (VAX F): the IEEE bytes scaled by 4 with the 16-bit words swapped.
            b = struct.pack("<f", v * 4.0) if v != 0.0 else b"\0\0\0\0"
            return b[2:4] + b[0:2]
        return struct.pack(self.endian + "f", v)

    def parameter(self, gid, name, kind, dims, data):
        body = bytes([kind & 0xFF, len(dims)]) + bytes(dims) + data + bytes([0])
        return bytes([len(name), gid & 0xFF]) + name.encode() + self.i16(len(body) + 2) + body

    def group(self, gid, name):
        return bytes([len(name), (-gid) & 0xFF]) + name.encode() + self.i16(3) + bytes([0])

    def strings(self, gid, name, values, width):
        data = b"".join(v.ljust(width).encode() for v in values)
        return self.parameter(gid, name, -1, [width, len(values)], data)

    def floats(self, gid, name, values):
        return self.parameter(gid, name, 4, [len(values)] if len(values) != 1 else [], b"".join(
            self.f32(v) for v in values))

    def ints(self, gid, name, values):
        return self.parameter(gid, name, 2, [len(values)] if len(values) != 1 else [], b"".join(
            self.i16(v) for v in values))

    def file(self, points, analog, point_rate, analog_per_frame, point_scale, analog_scales, offsets,
             gen_scale, units, analog_units, labels, analog_labels):
        frames = len(points)
        n_points = len(points[0])
        n_analog = len(analog_scales)
        params = b"".join([
            self.group(1, "POINT"),
            self.ints(1, "USED", [n_points]),
            self.floats(1, "SCALE", [point_scale]),
            self.floats(1, "RATE", [point_rate]),
            self.ints(1, "FRAMES", [frames]),
            self.ints(1, "DATA_START", [0]),  # patched below
            self.strings(1, "UNITS", [units], len(units)),
            self.strings(1, "LABELS", labels, 4),
            self.group(2, "ANALOG"),
            self.ints(2, "USED", [n_analog]),
            self.floats(2, "RATE", [point_rate * analog_per_frame]),
            self.floats(2, "GEN_SCALE", [gen_scale]),
            self.floats(2, "SCALE", analog_scales),
            self.ints(2, "OFFSET", offsets),
            self.strings(2, "UNITS", analog_units, 4),
            self.strings(2, "LABELS", analog_labels, 6),
        ])
        param_blocks = (4 + len(params) + 511) // 512
        data_start = 2 + param_blocks
        params = params.replace(self.ints(1, "DATA_START", [0]), self.ints(1, "DATA_START", [data_start]))
        integer = point_scale > 0
        header = bytearray(512)
        header[0:2] = bytes([2, 0x50])
        header[2:4] = self.i16(n_points)
        header[4:6] = self.i16(n_analog * analog_per_frame)
        header[6:8] = self.i16(1)
        header[8:10] = self.i16(frames)
        header[10:12] = self.i16(10)
        header[12:16] = self.f32(point_scale)
        header[16:18] = self.i16(data_start)
        header[18:20] = self.i16(analog_per_frame)
        header[20:24] = self.f32(point_rate)
        section = bytes([1, 0x50, param_blocks, self.processor]) + params
        section = section.ljust(param_blocks * 512, b"\0")
        data = bytearray()
        for f in range(frames):
            for (x, y, z, residual) in points[f]:
                if integer:
                    data += b"".join(self.i16(round(c / point_scale)) for c in (x, y, z))
                    data += self.i16(residual)
                else:
                    # Float coordinates are stored in the units; the scale applies to the residual.
                    data += b"".join(self.f32(c) for c in (x, y, z))
                    data += self.f32(float(residual))
            for k in range(analog_per_frame):
                for c in range(n_analog):
                    raw = analog[f * analog_per_frame + k][c]
                    data += self.i16(raw) if integer else self.f32(float(raw))
        data = bytes(data).ljust(((len(data) + 511) // 512) * 512, b"\0")
        return bytes(header) + section + data


def c3d_files(ezc3d, np):
    # ezc3d's own writer: float markers in mm, two EMG channels in V.
    c = ezc3d.c3d()
    c["parameters"]["POINT"]["RATE"]["value"] = [100]
    c["parameters"]["POINT"]["LABELS"]["value"] = ("HEEL", "TOE")
    c["parameters"]["POINT"]["UNITS"]["value"] = ["mm"]
    n = 20
    pts = np.zeros((4, 2, n))
    t = np.arange(n) / 100.0
    pts[0, 0, :] = 100 + 10 * t
    pts[1, 0, :] = 200
    pts[2, 0, :] = 300 * t
    pts[0, 1, :] = -50
    pts[1, 1, :] = 20 * t
    pts[2, 1, :] = 5
    pts[3, :, :] = 1
    c["data"]["points"] = pts
    c["parameters"]["ANALOG"]["RATE"]["value"] = [1000]
    c["parameters"]["ANALOG"]["LABELS"]["value"] = ("EMG_MG", "EMG_LG")
    c["parameters"]["ANALOG"]["UNITS"]["value"] = ("V", "mV")
    a = np.zeros((1, 2, n * 10))
    ta = np.arange(n * 10) / 1000.0
    a[0, 0, :] = np.sin(2 * np.pi * 50 * ta) * 1e-3
    a[0, 1, :] = ta
    c["data"]["analogs"] = a
    c.write(os.path.join(OUT, "float.c3d"))

    # A cycling trial for examples/lab_trial.rs: the 101 frames (100 Hz) of motion.mot, one crank
    # cycle, of a pedal marker and three EMG channels at 2 kHz in mV (noise under a bell-shaped burst
    # per muscle).
    rng = np.random.default_rng(2016)
    c = ezc3d.c3d()
    c["parameters"]["POINT"]["RATE"]["value"] = [100]
    c["parameters"]["POINT"]["LABELS"]["value"] = ("PEDAL",)
    c["parameters"]["POINT"]["UNITS"]["value"] = ["mm"]
    t = np.arange(101) / 100.0
    pts = np.zeros((4, 1, 101))
    pts[0, 0, :] = 170.0 * np.cos(2 * np.pi * t)
    pts[2, 0, :] = 170.0 * np.sin(2 * np.pi * t)
    pts[3, :, :] = 1
    c["data"]["points"] = pts
    c["parameters"]["ANALOG"]["RATE"]["value"] = [2000]
    c["parameters"]["ANALOG"]["LABELS"]["value"] = ("EMG_MG", "EMG_LG", "EMG_SOL")
    c["parameters"]["ANALOG"]["UNITS"]["value"] = ("mV", "mV", "mV")
    ta = np.arange(2020) / 2000.0
    bursts = [(0.35, 0.12, 0.9), (0.40, 0.10, 0.6), (0.30, 0.15, 0.8)]  # centre (s), width (s), amplitude (mV)
    a = np.zeros((1, 3, 2020))
    for k, (centre, width, amplitude) in enumerate(bursts):
        envelope = 0.03 + amplitude * np.exp(-0.5 * ((ta - centre) / width) ** 2)
        a[0, k, :] = envelope * rng.standard_normal(2020)
    c["data"]["analogs"] = a
    c.write(os.path.join(OUT, "cycling.c3d"))

    # Hand-packed integer and big-endian files, then read by ezc3d as the reference.
    frames, per_frame = 6, 4
    points = [[(10.0 * f + 0.5, -20.0 + f, 300.0, 2), (1.0, 2.0 * f, 3.0, 0)] for f in range(frames)]
    points[3][1] = (0.0, 0.0, 0.0, -1)  # marker 2 missing at frame 3
    analog = [[(37 * k) % 200 - 100, (11 * k) % 50 + 1] for k in range(frames * per_frame)]
    cases = [("integer_intel.c3d", 84, 0.1), ("integer_dec.c3d", 85, 0.1), ("float_dec.c3d", 85, -0.1),
             ("float_mips.c3d", 86, -0.1)]
    rows = []
    for case, (name, processor, scale) in enumerate(cases):
        packer = C3dPacker(processor)
        data = packer.file(points, analog, 50.0, per_frame, scale, [0.002, 0.5], [3, -2], 0.8, "mm",
                           ["V", "N"], ["HEEL", "TOE"], ["EMG_TA", "FZ"])
        with open(os.path.join(OUT, name), "wb") as f:
            f.write(data)
        if processor == 86:
            continue  # ezc3d 1.7.2 does not read MIPS files; tests/io.rs compares it with float_dec.c3d
        r = ezc3d.c3d(os.path.join(OUT, name))
        p = r["data"]["points"]
        an = r["data"]["analogs"][0]
        for f in range(p.shape[2]):
            rows.append([case, 0, f] + [p[k, m, f] for m in range(p.shape[1]) for k in range(3)])
        for s in range(an.shape[1]):
            rows.append([case, 1, s] + list(an[:, s]) + [math.nan] * (6 - an.shape[0]))
    write_csv("c3d_ezc3d_read.csv", ["file", "kind", "index", "v0", "v1", "v2", "v3", "v4", "v5"], rows,
              f"ezc3d {ezc3d.__version__ if hasattr(ezc3d, '__version__') else '1.7.2'}: points (kind 0: per "
              "frame, HEEL x y z, TOE x y z, mm, NaN where missing) and analogs (kind 1: per sample, EMG_TA, FZ) "
              "of integer_intel.c3d (file 0), integer_dec.c3d (1), float_dec.c3d (2)")

    crate_file = os.path.join(OUT, "written_by_crate.c3d")
    if os.path.exists(crate_file):
        r = ezc3d.c3d(crate_file)
        p = r["data"]["points"]
        an = r["data"]["analogs"][0]
        labels = list(r["parameters"]["POINT"]["LABELS"]["value"])
        alabels = list(r["parameters"]["ANALOG"]["LABELS"]["value"])
        rows = []
        for f in range(p.shape[2]):
            rows.append([0, f] + [p[k, m, f] for m in range(p.shape[1]) for k in range(3)])
        for s in range(an.shape[1]):
            rows.append([1, s] + list(an[:, s]) + [math.nan] * (3 * len(labels) - an.shape[0]))
        write_csv("ezc3d_read_back.csv", ["kind", "index"] + [f"v{k}" for k in range(3 * len(labels))], rows,
                  "ezc3d: points (kind 0, mm) of " + " ".join(labels) + " and analogs (kind 1) "
                  + " ".join(alabels) + " of written_by_crate.c3d; point rate "
                  + str(r["parameters"]["POINT"]["RATE"]["value"][0]) + " Hz, analog rate "
                  + str(r["parameters"]["ANALOG"]["RATE"]["value"][0]) + " Hz, units "
                  + str(r["parameters"]["POINT"]["UNITS"]["value"][0]))


def main():
    import ezc3d
    import numpy as np
    import opensim as osim

    os.makedirs(OUT, exist_ok=True)
    opensim_files(osim, np)
    c3d_files(ezc3d, np)


if __name__ == "__main__":
    if in_venv():
        main()
    else:
        run_in_venv(PINS, __file__)
