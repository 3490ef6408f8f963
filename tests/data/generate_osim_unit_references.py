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

- `io/opensim_degroote_getters.csv`: a DeGrooteFregly2016Muscle (F_max 1000 N, l_opt 0.1 m,
  l_s 0.2 m, 0.2 rad at optimal length, OpenSim's other defaults; explicit tendon dynamics)
  on a slider whose coordinate is its MTU length, at random activations, normalised tendon
  forces, MTU lengths and speeds: the state (fibre length and velocity, pennation, tendon
  length and force) and what OpenSim reports of it (normalised fibre length and velocity,
  the three multipliers, active and passive fibre force, the four stiffnesses and the three
  potential energies).

- `io/opensim_clamped_forward.csv`: forward simulations of a Thelen2003Muscle (0) and a
  Millard2012EquilibriumMuscle (1) whose fibre reaches OpenSim's clamp (F_max 1000 N, l_opt
  0.1 m, l_s 0.2 m, 0.5 rad at optimal length, maximum_pennation_angle 0.6 rad: the least
  fibre length 0.1 sin 0.5 / sin 0.6 m), the MTU length 0.28 + 0.03 sin(4π t) m prescribed,
  excitation 0.6, from equilibrateMuscles, integrator accuracy 1e-9, output every 1 ms for
  1 s: time, MTU length, fibre length, fibre velocity, tendon length and tendon force.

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


def degroote_getters(osim, np, versions):
    model, body, joint = slider_model(osim)
    m = osim.DeGrooteFregly2016Muscle()
    m.setName("m")
    m.set_max_isometric_force(1000.0)
    m.set_optimal_fiber_length(0.1)
    m.set_tendon_slack_length(0.2)
    m.set_pennation_angle_at_optimal(0.2)
    m.addNewPathPoint("p0", model.getGround(), osim.Vec3(0, 0, 0))
    m.addNewPathPoint("p1", body, osim.Vec3(0, 0, 0))
    model.addForce(m)
    state = model.initSystem()
    coord = joint.getCoordinate()
    rng = np.random.default_rng(2016)
    rows = []
    while len(rows) < 300:
        a = rng.uniform(0.05, 1.0)
        force = rng.uniform(0.02, 1.2)
        lce = rng.uniform(0.6, 1.5) * 0.1
        width = 0.1 * np.sin(0.2)
        tendon = 0.2 * (1.0 + np.log((force + 0.2) / 0.2) / (np.log(6.0) / 0.049))
        length = tendon + np.sqrt(lce**2 - width**2)
        coord.setValue(state, length)
        coord.setSpeedValue(state, rng.uniform(-0.5, 0.5))
        m.setActivation(state, a)
        m.setNormalizedTendonForce(state, force)
        model.realizeDynamics(state)
        if not -1.0 < m.getNormalizedFiberVelocity(state) < 1.0:
            continue  # beyond the force-velocity curve's domain
        rows.append((a, m.getLength(state), m.getLengtheningSpeed(state), m.getFiberLength(state),
                     m.getFiberVelocity(state), m.getPennationAngle(state), m.getTendonLength(state),
                     m.getTendonForce(state), m.getNormalizedFiberLength(state), m.getNormalizedFiberVelocity(state),
                     m.getActiveForceLengthMultiplier(state), m.getForceVelocityMultiplier(state),
                     m.getPassiveForceMultiplier(state), m.getActiveFiberForce(state), m.getPassiveFiberForce(state),
                     m.getFiberStiffness(state), m.getFiberStiffnessAlongTendon(state), m.getTendonStiffness(state),
                     m.getMuscleStiffness(state), m.getFiberPotentialEnergy(state), m.getTendonPotentialEnergy(state),
                     m.getMusclePotentialEnergy(state)))
    write("io/opensim_degroote_getters.csv",
          ["activation", "mtu_length", "mtu_speed", "fiber_length", "fiber_velocity", "pennation", "tendon_length",
           "tendon_force", "normalized_fiber_length", "normalized_fiber_velocity", "active_force_length_multiplier",
           "force_velocity_multiplier", "passive_force_multiplier", "active_fiber_force", "passive_fiber_force",
           "fiber_stiffness", "fiber_stiffness_along_tendon", "tendon_stiffness", "muscle_stiffness",
           "fiber_potential_energy", "tendon_potential_energy", "muscle_potential_energy"],
          rows, versions,
          "DeGrooteFregly2016Muscle (F_max 1000 N, l_opt 0.1 m, l_s 0.2 m, 0.2 rad) at random states: OpenSim's getters",
          SCRIPT)


def clamped_forward(osim, np, versions):
    import math
    rows = []
    for kind in range(2):
        model, body, joint = slider_model(osim)
        coord = joint.updCoordinate()
        coord.setRangeMin(0.0)
        coord.setRangeMax(1.0)
        coord.setPrescribedFunction(osim.Sine(0.03, 4.0 * math.pi, 0.0, 0.28))
        coord.setDefaultIsPrescribed(True)
        coord.setDefaultValue(0.28)
        if kind == 0:
            m = osim.Thelen2003Muscle("m", 1000.0, 0.1, 0.2, 0.5)
        else:
            m = osim.Millard2012EquilibriumMuscle("m", 1000.0, 0.1, 0.2, 0.5)
        m.set_maximum_pennation_angle(0.6)
        m.set_default_activation(0.6)
        m.addNewPathPoint("p0", model.getGround(), osim.Vec3(0, 0, 0))
        m.addNewPathPoint("p1", body, osim.Vec3(0, 0, 0))
        model.addForce(m)
        controller = osim.PrescribedController()
        controller.addActuator(m)
        controller.prescribeControlForActuator("m", osim.Constant(0.6))
        model.addController(controller)
        state = model.initSystem()
        model.equilibrateMuscles(state)
        manager = osim.Manager(model)
        manager.setIntegratorAccuracy(1e-9)
        manager.initialize(state)
        for k in range(1001):
            if k > 0:
                state = manager.integrate(k * 1e-3)
            model.realizeDynamics(state)
            rows.append((kind, state.getTime(), m.getLength(state), m.getFiberLength(state), m.getFiberVelocity(state),
                         m.getTendonLength(state), m.getTendonForce(state), m.getActivation(state)))
    write("io/opensim_clamped_forward.csv",
          ["muscle", "time", "mtu_length", "fiber_length", "fiber_velocity", "tendon_length", "tendon_force",
           "activation"],
          rows, versions,
          "Thelen2003Muscle (0) and Millard2012EquilibriumMuscle (1) reaching OpenSim's fibre clamp: "
          "1000 N, 0.1 m, 0.2 m, 0.5 rad, maximum_pennation_angle 0.6, MTU 0.28 + 0.03 sin(4 pi t), u 0.6",
          SCRIPT)


def main():
    import numpy as np
    import opensim as osim

    versions = f"opensim {osim.__version__}, numpy {np.__version__}"
    leg_equilibrium(osim, np, versions)
    rigid_tendon(osim, np, versions)
    degroote_getters(osim, np, versions)
    clamped_forward(osim, np, versions)


if __name__ == "__main__":
    main_in_venv(PINS, __file__, main)
