"""The walking controller on a perfectly tracking robot (no physics): phases, breakpoints, landed
steps, odometry, force-sensor and CoP geometry."""

import math

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from domain.robot import talos
from sim.control.interface import ProprioReading
from sim.walking import patterns
from sim.walking.controller import WalkingController
from sim.walking.params import WalkingParams
from sim.walking.schedule import DOUBLE, SINGLE, STANDING
from sim.walking.stabilizer import foot_force

N = len(talos.ACTUATED_JOINTS)
RIGID = WalkingParams(sag_compensation=0.0, servo_damping_s=0.0)
"""Servo-layer terms off: this robot's joints sit exactly on their targets."""
WEIGHT = 93.3 * 9.81


class KinematicRobot:
    """Joints reach their targets at once; the base IMU reads the commanded base orientation;
    the ankle sensors read the planned loads (MuJoCo's sign: child on parent, i.e. -ground)."""

    def __init__(self, ctrl: WalkingController) -> None:
        self.ctrl = ctrl
        self.q = np.zeros(N)
        for name, v in talos.HALF_SITTING.items():
            self.q[talos.ACTUATED_JOINTS.index(name)] = v
        self.t = 0.0

    def reading(self) -> ProprioReading:
        ctrl = self.ctrl
        phase = ctrl.phase
        if phase is None or phase.kind != SINGLE:
            loads = {"left": WEIGHT / 2, "right": WEIGHT / 2}
        else:
            loads = {phase.support: WEIGHT, phase.swing: 0.0}
        wrenches = {f"{s}_ankle": (np.array([0.0, 0.0, -loads[s]]), np.zeros(3)) for s in ("left", "right")}
        yaw = 0.0 if phase is None else _mean_yaw(ctrl._schedule.feet_at(self.t))
        quat = pin.Quaternion(pin.rpy.rpyToMatrix(0.0, 0.0, yaw)).coeffs()  # x, y, z, w
        return ProprioReading(self.t, self.q.copy(), np.zeros(N), np.zeros(N), np.array(quat), np.zeros(3),
                              np.array([0.0, 0.0, 9.81]), wrenches)

    def run(self, seconds: float, dt: float = 0.002) -> None:
        for _ in range(int(round(seconds / dt))):
            cmd = self.ctrl.update(self.reading())
            self.q = np.array(cmd.q_des)
            self.t += dt


def _mean_yaw(feet) -> float:
    a = [math.atan2(r[1, 0], r[0, 0]) for _, r in feet.values()]
    return math.atan2(sum(map(math.sin, a)), sum(map(math.cos, a)))


@pytest.fixture(scope="module")
def walked():
    ctrl = WalkingController(RIGID)
    robot = KinematicRobot(ctrl)
    robot.run(0.2)
    walk_id = ctrl.walk(patterns.straight(0.6))
    robot.run(7.0)
    return ctrl, walk_id


def test_phase_events_follow_the_walk(walked):
    ctrl, walk_id = walked
    events = [e for e in ctrl.phase_log if e.walk_id == walk_id]
    kinds = [(e.kind, e.step_index) for e in events]
    assert kinds == [(DOUBLE, -1), (SINGLE, 0), (DOUBLE, 0), (SINGLE, 1), (DOUBLE, 1), (SINGLE, 2), (DOUBLE, 2),
                     (SINGLE, 3), (DOUBLE, 3), (STANDING, 3)]
    assert all(e.breakpoint == (e.kind != SINGLE) for e in events)
    assert [e.support for e in events if e.kind == SINGLE] == ["left", "right", "left", "right"]
    times = [e.time_s for e in events]
    assert times == sorted(times)


def test_landed_steps_match_the_plan_on_a_perfect_robot(walked):
    ctrl, _ = walked
    landed = ctrl.take_landed()
    assert [s.step_index for s in landed] == [0, 1, 2, 3]
    for s in landed:
        np.testing.assert_allclose(s.actual_position, s.planned_position, atol=2e-3)
        assert s.normal_error_rad < 1e-3
    base, _ = ctrl.base_pose()
    assert base[0] == pytest.approx(0.6, abs=0.03)


def test_stop_in_single_support_on_a_perfect_robot():
    ctrl = WalkingController(RIGID)
    robot = KinematicRobot(ctrl)
    robot.run(0.2)
    ctrl.walk(patterns.straight(2.0))
    while not (ctrl.phase.kind == SINGLE and ctrl.phase.step_index == 2):
        robot.run(0.01)
    end = ctrl.phase.t_end
    t_req = robot.t
    ctrl.stop()
    robot.run(4.0)
    after = [e for e in ctrl.phase_log if e.time_s > t_req]
    assert [e.kind for e in after] == [DOUBLE, STANDING]
    assert after[0].time_s == pytest.approx(end, abs=0.003)
    assert ctrl.standing


@settings(max_examples=50, deadline=None)
@given(cx=st.floats(-0.1, 0.1), cy=st.floats(-0.06, 0.06), fz=st.floats(100, 1000),
       fx=st.floats(-50, 50), fy=st.floats(-50, 50))
def test_cop_from_an_ankle_sensor_above_the_sole(cx, cy, fz, fx, fy):
    """A ground force f at (cx, cy) on the sole, seen by a sensor h above it, gives back the CoP."""
    h = 0.107
    f = np.array([fx, fy, fz])
    r = np.array([cx, cy, -h])  # contact point from the sensor
    tau = np.cross(r, f)
    ff = foot_force(-f, -tau, h, sign=-1.0)
    assert ff.load == pytest.approx(fz)
    np.testing.assert_allclose(ff.cop, [cx, cy], atol=1e-9)
