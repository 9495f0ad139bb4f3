"""Forward kinematics helpers: hands where a standing TALOS has them, following the base pose."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from domain.robot import talos
from domain.robot.kinematics import configuration, hand_positions
from domain.robot.model import load_talos


def test_hands_of_the_standing_robot_are_left_and_right_at_waist_height() -> None:
    robot = load_talos()
    n = len(talos.ACTUATED_JOINTS)
    q = configuration(robot, talos.ACTUATED_JOINTS, np.zeros(n), np.array([0.0, 0.0, 1.0]), np.array([0, 0, 0, 1.0]))
    hands = hand_positions(robot, q)
    assert hands["left"][1] > 0.2 and hands["right"][1] < -0.2
    assert 0.5 < hands["left"][2] < 1.2 and abs(hands["left"][2] - hands["right"][2]) < 1e-6


@settings(max_examples=20, deadline=None)
@given(x=st.floats(-5, 5), y=st.floats(-5, 5), yaw=st.floats(-3.1, 3.1))
def test_hands_move_rigidly_with_the_base(x: float, y: float, yaw: float) -> None:
    robot = load_talos()
    n = len(talos.ACTUATED_JOINTS)
    home = hand_positions(robot, configuration(robot, talos.ACTUATED_JOINTS, np.zeros(n), np.array([0, 0, 1.0]),
                                               np.array([0, 0, 0, 1.0])))
    quat = np.array([0, 0, np.sin(yaw / 2), np.cos(yaw / 2)])
    moved = hand_positions(robot, configuration(robot, talos.ACTUATED_JOINTS, np.zeros(n), np.array([x, y, 1.0]), quat))
    c, s = np.cos(yaw), np.sin(yaw)
    for side in ("left", "right"):
        expected = np.array([c * home[side][0] - s * home[side][1] + x, s * home[side][0] + c * home[side][1] + y,
                             home[side][2]])
        assert np.allclose(moved[side], expected, atol=1e-9)


def test_measured_positions_just_outside_a_limit_are_clipped_into_it() -> None:
    robot = load_talos()
    k = robot.q_index("torso_2_joint")
    low, high = robot.model.lowerPositionLimit[k], robot.model.upperPositionLimit[k]
    clipped = robot.clip_to_limits(["torso_2_joint", "head_1_joint"], np.array([[low - 7e-4, 0.1]]))
    assert clipped[0, 0] == low and clipped[0, 1] == 0.1
    assert robot.clip_to_limits(["torso_2_joint"], np.array([high + 1.0]))[0] == high
