"""OpenSim 4.6's own numbers for the units `.osim` muscles become (tests/osim_units.rs).

- `io/opensim_leg_equilibrium.csv`: tests/data/io/leg.osim at the first frame of motion.mot
  (coordinates from the motion, speeds its second-order one-sided differences), every
  muscle's activation 0.3 (the rigid-tendon muscle's excitation), after
  `Model::equilibrateMuscles`: each muscle's MTU length and lengthening speed, and its fibre
  length, fibre velocity, pennation, tendon length and tendon force. Muscles in file order:
  0 mg (DeGrooteFregly2016Muscle), 1 lg (Millard2012EquilibriumMuscle), 2 sol
  (Thelen2003Muscle), 3 ta (RigidTendonMuscle).
- `io/opensim_rigid_tendon.csv`: leg.osim's RigidTendonMuscle `ta` (F_max 900 N, l_opt 0.09 m,
  l_s 0.22 m, 0.1 rad at optimal length, OpenSim's default curves) on a slider whose
  coordinate is its MTU length, at random MTU lengths, lengthening speeds and excitations:
  fibre length, pennation, the three multipliers, tendon force and fibre force.

Run `python3 tests/data/generate_osim_unit_references.py` (it makes tests/data/.venv with
opensim 4.6 the first time).
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from generate_references import HERE, PINS, main_in_venv, slider_model, write  # noqa: E402

IO = os.path.join(HERE, "io")
SCRIPT = "generate_osim_unit_references.py"


def set_controls(model, state, u):
    """Every actuator's control (excitation) at `u`."""
    model.realizeVelocity(state)
    controls = model.updControls(state)
    for i in range(controls.size()):
        controls.set(i, u)
    model.setControls(state, controls)


def leg_equilibrium(osim, np, versions):
    model = osim.Model(os.path.join(IO, "leg.osim"))
    motion = osim.TimeSeriesTable(os.path.join(IO, "motion.mot"))
    state = model.initSystem()
    times = np.array(motion.getIndependentColumn())
    dt = times[1] - times[0]
    for coordinate in model.getCoordinateSet():
        name = coordinate.getName()
        values = motion.getDependentColumn(name).to_numpy()[:3]
        if coordinate.getMotionType() == 1:  # rotational: the .mot is in degrees
            values = np.radians(values)
        coordinate.setValue(state, values[0], False)
        coordinate.setSpeedValue(state, (-3.0 * values[0] + 4.0 * values[1] - values[2]) / (2.0 * dt))
    model.assemble(state)
    muscles = model.getMuscles()
    for i in range(muscles.getSize()):
        m = muscles.get(i)
        if m.getConcreteClassName() != "RigidTendonMuscle":
            m.setActivation(state, 0.3)
    set_controls(model, state, 0.3)
    model.equilibrateMuscles(state)
    set_controls(model, state, 0.3)
    model.realizeDynamics(state)
    rows = []
    for i in range(muscles.getSize()):
        m = muscles.get(i)
        rows.append((i, m.getLength(state), m.getLengtheningSpeed(state), m.getActivation(state),
                     m.getFiberLength(state), m.getFiberVelocity(state), m.getPennationAngle(state),
                     m.getTendonLength(state), m.getTendonForce(state)))
    write("io/opensim_leg_equilibrium.csv",
          ["muscle", "mtu_length", "mtu_speed", "activation", "fiber_length", "fiber_velocity", "pennation",
           "tendon_length", "tendon_force"],
          rows, versions,
          "leg.osim after equilibrateMuscles at motion.mot's first frame, activation 0.3: "
          "0 mg (DeGroote), 1 lg (Millard), 2 sol (Thelen), 3 ta (RigidTendon)", SCRIPT)


def rigid_tendon(osim, np, versions):
    leg = osim.Model(os.path.join(IO, "leg.osim"))
    ta = osim.RigidTendonMuscle.safeDownCast(leg.getMuscles().get("ta"))
    model, body, joint = slider_model(osim)
    m = osim.RigidTendonMuscle("m", ta.getMaxIsometricForce(), ta.getOptimalFiberLength(),
                               ta.getTendonSlackLength(), ta.getPennationAngleAtOptimalFiberLength())
    m.addNewPathPoint("p0", model.getGround(), osim.Vec3(0, 0, 0))
    m.addNewPathPoint("p1", body, osim.Vec3(0, 0, 0))
    model.addForce(m)
    state = model.initSystem()
    coord = joint.getCoordinate()
    rng = np.random.default_rng(2026)
    rows = []
    for _ in range(300):
        length = ta.getTendonSlackLength() + rng.uniform(0.3, 1.8) * ta.getOptimalFiberLength()
        speed = rng.uniform(-1.1, 1.1) * 10.0 * ta.getOptimalFiberLength()
        u = rng.uniform(0.0, 1.0)
        coord.setValue(state, length)
        coord.setSpeedValue(state, speed)
        set_controls(model, state, u)
        model.realizeDynamics(state)
        rows.append((m.getLength(state), m.getLengtheningSpeed(state), u, m.getFiberLength(state),
                     m.getPennationAngle(state), m.getActiveForceLengthMultiplier(state),
                     m.getPassiveForceMultiplier(state), m.getForceVelocityMultiplier(state),
                     m.getTendonForce(state), m.getFiberForce(state)))
    write("io/opensim_rigid_tendon.csv",
          ["mtu_length", "mtu_speed", "excitation", "fiber_length", "pennation", "active_force_length",
           "passive_force", "force_velocity", "tendon_force", "fiber_force"],
          rows, versions,
          "RigidTendonMuscle of leg.osim's ta (F_max 900 N, l_opt 0.09 m, l_s 0.22 m, 0.1 rad) at random states",
          SCRIPT)


def main():
    import numpy as np
    import opensim as osim

    versions = f"opensim {osim.__version__}, numpy {np.__version__}"
    leg_equilibrium(osim, np, versions)
    rigid_tendon(osim, np, versions)


if __name__ == "__main__":
    main_in_venv(PINS, __file__, main)
