"""The robot interface rejects bad input with clear errors and loses nothing already commanded."""

from __future__ import annotations

import numpy as np
import pytest

from domain.robot import talos
from sim.errors import BadCommand, SimError, UnknownName
from sim.scenes import SCENES
from sim.world import SimWorld


@pytest.fixture(scope="module")
def world() -> SimWorld:
    return SimWorld("flat", seed=0)


def test_unknown_scene_names_the_known_ones() -> None:
    with pytest.raises(UnknownName, match="unknown scene 'moon'.*flat"):
        SimWorld("moon")


@pytest.mark.parametrize("name", sorted(SCENES))
def test_every_scene_builds_and_the_robot_stands_on_its_floor(name: str) -> None:
    world = SimWorld(name, seed=0)
    world.run(0.2)
    truth = world.truth()
    assert not truth.fallen
    for side in ("left", "right"):
        assert abs(truth.frames[f"sole:{side}"].position[2] - 0.003) < 0.003


def test_bad_trajectories_are_rejected_and_the_good_one_keeps_playing(world: SimWorld) -> None:
    joint = "arm_left_4_joint"
    col = world.index.joint_index(joint)
    end = world.command_trajectory([joint], [1.0, 2.0], [[-1.2], [-1.5]])
    world.run(0.5)
    ref_before = world.reference()
    bad = [
        (UnknownName, "unknown joint 'arm_left_9_joint'", (["arm_left_9_joint"], [1.0], [[0.0]])),
        (BadCommand, "NaN", ([joint], [1.0], [[float("nan")]])),
        (BadCommand, "outside its limits", ([joint], [1.0], [[1.0]])),
        (BadCommand, "increase strictly", ([joint], [1.0, 1.0], [[-1.0], [-1.1]])),
        (BadCommand, "increase strictly", ([joint], [2.0, 1.0], [[-1.0], [-1.1]])),
        (BadCommand, "must be > 0", ([joint], [0.0], [[-1.0]])),
        (BadCommand, "times contain NaN", ([joint], [float("nan")], [[-1.0]])),
        (BadCommand, "shape", ([joint, "arm_left_5_joint"], [1.0], [[-1.0]])),
        (BadCommand, "twice", ([joint, joint], [1.0], [[-1.0, -1.0]])),
        (BadCommand, "no joints", ([], [1.0], [[]])),
        (BadCommand, "not a numeric array", ([joint], [1.0], [["up"]])),
    ]
    for error, message, args in bad:
        with pytest.raises(error, match=message):
            world.command_trajectory(*args)
    assert np.array_equal(world.reference(), ref_before)
    assert world.trajectory_end() == pytest.approx(end)
    world.run(end - world.time + 0.5)
    assert world.reference()[col] == pytest.approx(-1.5)
    assert world.proprio().q[col] == pytest.approx(-1.5, abs=0.03)


def test_new_trajectory_on_other_joints_keeps_the_first(world: SimWorld) -> None:
    a, b = "arm_right_4_joint", "head_2_joint"
    world.command_trajectory([a], [1.0], [[-1.0]])
    world.command_trajectory([b], [0.5], [[0.4]])
    world.run(1.2)
    ref = world.reference()
    assert ref[world.index.joint_index(a)] == pytest.approx(-1.0)
    assert ref[world.index.joint_index(b)] == pytest.approx(0.4)


def test_stop_holds_where_the_reference_is(world: SimWorld) -> None:
    joint = "arm_right_1_joint"
    col = world.index.joint_index(joint)
    start = world.reference()[col]
    world.command_trajectory([joint], [2.0], [[start + 0.8]])
    world.run(1.0)
    world.stop()
    held = world.reference()[col]
    assert start < held < start + 0.8
    world.run(1.5)
    assert world.reference()[col] == pytest.approx(held)


def test_gripper_side_is_checked_and_gripper_moves(world: SimWorld) -> None:
    with pytest.raises(UnknownName, match="unknown gripper side 'top'"):
        world.gripper("top", close=True)
    col = world.index.joint_index(talos.GRIPPER_JOINTS["right"])
    end = world.gripper("right", close=True)
    world.run(end - world.time + 0.3)
    q_grip = world.proprio().q[col]
    assert q_grip < -0.8  # closed on nothing: all the way
    m, d = world.model, world.data  # the URDF's mimic fingers follow through equality constraints
    for name, sign in (("inner_double", 1.0), ("fingertip_1", -1.0), ("fingertip_3", -1.0)):
        j = m.joint(f"gripper_right_{name}_joint").id
        assert d.qpos[m.jnt_qposadr[j]] == pytest.approx(sign * q_grip, abs=0.02), name
    end = world.gripper("right", close=False)
    world.run(end - world.time + 0.3)
    assert world.proprio().q[col] > -0.05


def test_bad_construction_and_controllers_raise() -> None:
    with pytest.raises(BadCommand, match="whole multiple"):
        SimWorld("flat", timestep=0.002, control_period=0.003)
    world = SimWorld("flat")
    with pytest.raises(BadCommand, match="no update"):
        world.set_controller(object())  # type: ignore[arg-type]

    class Broken:
        def update(self, reading):  # noqa: ANN001, ANN201
            from sim.control.interface import JointCommand

            return JointCommand(q_des=np.full(3, np.nan))

    world.set_controller(Broken())
    with pytest.raises(SimError, match="bad q_des"):
        world.step(1)
    world.set_controller(None)
    world.step(1)
    assert world.controller is world.standing


def test_leg_servo_damping_follows_the_active_controller() -> None:
    world = SimWorld("flat")
    legs = [world.index.act[world.index.joint_index(j)] for j in talos.LEG_JOINTS["left"]]
    arm = world.index.act[world.index.joint_index("arm_left_1_joint")]
    assert np.allclose(world.model.actuator_biasprm[legs, 2], -world.standing.leg_servo_damping)

    class Plain:
        def update(self, reading):  # noqa: ANN001, ANN201
            from sim.control.interface import JointCommand

            return JointCommand(q_des=world.reference())

    world.set_controller(Plain())
    assert np.allclose(world.model.actuator_biasprm[legs, 2], 0.0)  # the model's own (kv_leg = 0)
    world.set_controller(None)
    assert np.allclose(world.model.actuator_biasprm[legs, 2], -world.standing.leg_servo_damping)
    assert world.model.actuator_biasprm[arm, 2] == 0.0


def test_check_trajectory_validates_without_commanding(world: SimWorld) -> None:
    before = world.reference()
    traj = world.check_trajectory(["head_2_joint"], [1.0], [[0.3]])
    assert traj.joints == ("head_2_joint",)
    with pytest.raises(BadCommand, match="outside its limits"):
        world.check_trajectory(["head_2_joint"], [1.0], [[3.0]])
    assert np.array_equal(world.reference(), before)
