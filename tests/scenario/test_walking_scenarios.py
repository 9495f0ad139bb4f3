"""TALOS walks in MuJoCo physics: straight, turn, side-step, stop at a breakpoint and resume, cable, push.

Scoring reads ground truth (falls, true soles); the controller only gets sensor readings. One
seed per scenario here (the 10-seed sweep is `bench/walking.py`).
"""

import math

import numpy as np
import pytest

from domain.robot import talos
from sim.walking import patterns
from sim.walking.scenarios import (
    TERRAIN_PARAMS,
    attach,
    hills_footsteps,
    make_world,
    run_until_standing,
    stairs_footsteps,
    walk_scenario,
)
from sim.walking.schedule import DOUBLE, SINGLE, STANDING

pytestmark = pytest.mark.slow


def test_walks_three_metres_straight():
    r = walk_scenario(patterns.straight(3.0), seed=0)
    assert not r.fell
    assert r.final_error_m < 0.10
    assert r.final_yaw_error_rad < 0.1
    assert len(r.landed) == 16
    assert r.odometry_error_m < 0.10


def test_turns_ninety_degrees_in_place():
    r = walk_scenario(patterns.turn(math.pi / 2), seed=1)
    assert not r.fell
    assert r.final_error_m < 0.10
    assert r.final_yaw_error_rad < 0.25


def test_side_steps_half_a_metre():
    r = walk_scenario(patterns.side_step(0.5), seed=2)
    assert not r.fell
    assert r.final_error_m < 0.10


def test_stop_mid_swing_waits_for_double_support_then_resumes():
    world = make_world("flat", seed=3)
    ctrl = attach(world)
    world.run(0.5)
    ctrl.walk(patterns.straight(2.0))
    # run into the middle of the second single support
    while not (ctrl.phase.kind == SINGLE and ctrl.phase.step_index == 1
               and world.time - ctrl.phase.t_start > 0.3):
        world.run(0.01)
        assert world.time < 10.0
    swing_end = ctrl.phase.t_end
    t_request = world.time
    ctrl.stop()
    fell, _ = run_until_standing(world, ctrl, 8.0)
    assert not fell
    log = [e for e in ctrl.phase_log if e.time_s >= t_request]
    assert log[0].kind == DOUBLE and log[0].time_s == pytest.approx(swing_end, abs=0.005)
    assert log[0].step_index == 1
    assert all(e.kind != SINGLE for e in log)  # no step after the breakpoint
    assert log[-1].kind == STANDING
    # a new footstep list from where the feet are now
    mid = 0.5 * (ctrl.odom.sole_pose("left")[0] + ctrl.odom.sole_pose("right")[0])
    walk_id = ctrl.walk(patterns.straight(0.6, start=(float(mid[0]), float(mid[1]), 0.0)))
    fell, _ = run_until_standing(world, ctrl, 10.0)
    assert not fell
    resumed = [e for e in ctrl.phase_log if e.walk_id == walk_id and e.kind == SINGLE]
    assert len(resumed) == 4
    assert not world.truth().fallen


def test_stop_in_double_support_takes_effect_at_once():
    world = make_world("flat", seed=4)
    ctrl = attach(world)
    world.run(0.5)
    ctrl.walk(patterns.straight(2.0))
    while not (ctrl.phase.kind == DOUBLE and ctrl.phase.step_index == 2):
        world.run(0.002)
        assert world.time < 10.0
    t_request = world.time
    ctrl.stop()
    fell, _ = run_until_standing(world, ctrl, 6.0)
    assert not fell
    after = [e for e in ctrl.phase_log if e.time_s > t_request]
    assert [e.kind for e in after] == [STANDING]


def test_stepping_onto_the_cable_is_measured_not_a_fall():
    """The last two steps land on the 5 mm cable 0.6 m ahead; the robot stops there, standing."""
    world = make_world("cable", seed=5)
    ctrl = attach(world)
    world.run(0.5)
    ctrl.walk(patterns.straight(0.6, step_m=0.2))
    fell, _ = run_until_standing(world, ctrl, 12.0)
    assert not fell
    landed = ctrl.take_landed()
    on_cable = [s.normal_error_rad for s in landed if abs(s.planned_position[0] - 0.6) < 0.01]
    flat = [s.normal_error_rad for s in landed if s.planned_position[0] < 0.5]
    assert len(on_cable) == 2 and len(flat) == 2
    assert max(on_cable) > 0.01  # measurable (thesis Table 6.1: 0.016-0.06 rad)
    assert max(on_cable) > 2 * max(flat)


def test_survives_a_push_while_standing_and_walking():
    r = walk_scenario(patterns.straight(1.0), seed=6, pushes=[(0.2, (60.0, 0.0, 0.0), 0.1), (3.0, (0.0, 40.0, 0.0), 0.1)])
    assert not r.fell


def test_climbs_the_stairs():
    r = walk_scenario(stairs_footsteps(), scene="stairs", seed=7, params=TERRAIN_PARAMS)
    assert not r.fell
    assert len(r.landed) == 10
    top = r.landed[-1]
    assert top.actual_position[2] == pytest.approx(top.planned_position[2], abs=0.02)  # on the landing
    assert r.final_error_m < 0.10


def test_crosses_the_hills():
    r = walk_scenario(hills_footsteps(), scene="hills", seed=8, params=TERRAIN_PARAMS)
    assert not r.fell
    assert len(r.landed) == 25
    assert r.final_error_m < 0.20


def test_arm_trajectory_and_gripper_while_walking():
    world = make_world("flat", seed=9)
    ctrl = attach(world)
    world.run(0.5)
    joints = ["arm_right_1_joint", "arm_right_2_joint", "arm_right_4_joint"]
    target = np.array([[-0.6, -0.4, -1.2], [0.2, -0.3, -1.6]])
    ctrl.walk(patterns.straight(0.8))
    world.run(1.5)
    ctrl.move_joints(joints, target, speed_scale=0.3)
    ctrl.set_gripper("right", -0.5)
    fell, _ = run_until_standing(world, ctrl, 12.0)
    assert not fell
    assert ctrl.arm_motion_done()
    q = world.proprio().q
    idx = [talos.ACTUATED_JOINTS.index(j) for j in joints]
    np.testing.assert_allclose(q[idx], target[-1], atol=0.03)
    assert q[talos.ACTUATED_JOINTS.index("gripper_right_joint")] < -0.2


@pytest.mark.parametrize("cable_x", [0.65, 0.7])
def test_monitor_stops_on_the_cable_at_the_breakpoint(cable_x):
    """Thesis 6.5.3: the floor monitor sees a landed sole tilted against the plan and asks for a
    stop; the robot stops at that breakpoint, standing balanced on the cable."""
    world = make_world("cable", seed=10)
    world.disturb("cable", action="place", x=cable_x, y=0.0)
    ctrl = attach(world)
    world.run(0.5)
    ctrl.walk(patterns.straight(1.6))
    seen = []

    def monitor(w, c):
        for step in c.take_landed():
            seen.append(step)
            if step.normal_error_rad > 0.01 and not c.standing:
                c.stop()

    fell, _ = run_until_standing(world, ctrl, 20.0, step_s=0.01, on_tick=monitor)
    assert not fell
    assert ctrl.standing
    tilted = [s for s in seen if s.normal_error_rad > 0.01]
    assert tilted and abs(tilted[0].planned_position[0] - 0.6) < 0.01  # the sole landing on the cable
    assert seen[-1] is tilted[0]  # no step after the one that saw the cable


def test_world_trajectory_and_gripper_commands_while_walking():
    """The robot interface of SimWorld (command_trajectory, gripper, stop) works on top of the
    walking controller: the CoM IK sees the arms where they are."""
    world = make_world("flat", seed=11)
    ctrl = attach(world)
    world.run(0.5)
    ctrl.walk(patterns.straight(1.2))
    world.run(1.5)
    joints = ["arm_left_1_joint", "arm_left_2_joint", "arm_left_4_joint"]
    end = world.command_trajectory(joints, [1.5, 3.0], [[0.6, 0.6, -1.2], [0.3, 0.3, -1.8]])
    world.gripper("left", close=True)
    world.run(end - world.time + 0.2)
    world.stop()  # reaches the walking controller: stops at the next breakpoint
    fell, _ = run_until_standing(world, ctrl, 8.0)
    assert not fell
    assert ctrl.standing
    q = world.proprio().q
    idx = [talos.ACTUATED_JOINTS.index(j) for j in joints]
    np.testing.assert_allclose(q[idx], [0.3, 0.3, -1.8], atol=0.05)


def test_params_switched_at_run_time_then_stairs():
    """The execution-speed knob at run time: default params, then the terrain parameters set while
    standing (lower CoM, slower steps), then the stairs."""
    world = make_world("stairs", seed=12)
    ctrl = attach(world)
    world.run(0.5)
    ctrl.set_params(TERRAIN_PARAMS)
    world.run(1.5)
    assert ctrl.com_reference[2] == pytest.approx(TERRAIN_PARAMS.com_height_m + ctrl.clearance, abs=0.01)
    ctrl.walk(stairs_footsteps())
    fell, _ = run_until_standing(world, ctrl, 40.0)
    assert not fell
    singles = [e for e in ctrl.phase_log if e.kind == SINGLE]
    assert len(singles) == 10


@pytest.mark.parametrize("compensated", [True, False])
def test_the_upper_body_settles_where_it_is_commanded_when_its_gravity_is_fed_forward(compensated: bool) -> None:
    """Standing, the torso bent and the right arm reaching forward: with the gravity feed-forward
    every torso and arm joint settles within 1 mrad of its command; without it (stiffness taken as
    infinite) the torso's pitch and the elbow sag by several mrad."""
    from sim.walking.params import WalkingParams

    world = make_world(seed=0)
    walker = attach(world, WalkingParams() if compensated else WalkingParams(servo_kp_torso=1e12, servo_kp_arm=1e12))
    world.run(1.0)
    joints = [*talos.TORSO_JOINTS, *talos.ARM_JOINTS["right"]]
    target = np.array([0.2, 0.4, -0.6, -0.4, 0.3, -1.2, 0.0, 0.0, 0.0])
    walker.move_joints(joints, target[None, :], times=np.array([2.0]))
    world.run(4.0)
    names = list(talos.ACTUATED_JOINTS)
    q = world.proprio().q
    error = np.array([q[names.index(j)] for j in joints]) - target
    if compensated:
        assert np.abs(error).max() < 1e-3, np.round(error * 1e3, 2)
    else:
        assert abs(error[1]) > 3e-3 and abs(error[5]) > 3e-3, np.round(error * 1e3, 2)  # torso pitch, elbow
