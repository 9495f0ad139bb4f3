"""TALOS stands 30 s on the flat floor under the standing balance controller while its arms move."""

from __future__ import annotations

import numpy as np

from domain.robot import talos
from sim.world import SimWorld


def test_stands_thirty_seconds_with_arms_moving() -> None:
    world = SimWorld("flat", seed=0)
    arm = [*talos.ARM_JOINTS["left"], *talos.ARM_JOINTS["right"]]
    cols = [world.index.joint_index(j) for j in arm]
    home = world.reference()[cols]
    a, b = home.copy(), home.copy()
    a[[0, 3, 7, 10]] += [-0.6, -0.9, 0.6, -0.9]  # both arms forward, elbows bent
    b[[1, 4, 8, 11]] += [0.5, 1.0, -0.5, -1.0]  # arms out, forearms rolled
    times = [2.0 * (k + 1) for k in range(14)]
    poses = [a, b, home] * 4 + [a, home]
    end = world.command_trajectory(arm, times, poses)
    assert end == world.time + 28.0
    start_feet = {
        s: np.array(world.truth().frames[f"sole:{s}"].position) for s in ("left", "right")
    }
    lowest = 10.0
    tracked = []
    for _ in range(30):
        world.run(1.0)
        truth = world.truth()
        lowest = min(lowest, truth.base.position[2])
        assert not truth.fallen, f"fell at t={world.time:.1f} s"
        q = world.proprio().q[cols]
        tracked.append(np.max(np.abs(q - world.reference()[cols])))
    assert world.time >= 30.0 - 1e-9
    assert lowest > 0.95  # still standing tall, not sagging
    for side, p0 in start_feet.items():  # feet did not slide
        p = np.array(world.truth().frames[f"sole:{side}"].position)
        assert np.linalg.norm(p[:2] - p0[:2]) < 0.02, side
    assert max(tracked) < 0.15  # the arms followed the trajectory
    assert np.max(np.abs(world.proprio().q[cols] - home)) < 0.05  # and came home


def test_standing_does_not_sway() -> None:
    from sim.control.standing import tilt

    world = SimWorld("flat", seed=0)
    world.command_trajectory(["head_1_joint"], [0.5], [[0.7]])  # a small excitation
    world.run(3.0)
    pitches = []
    for _ in range(60):
        world.run(0.05)
        pitches.append(tilt(np.array(world.truth().base.orientation))[1])
    assert np.ptp(pitches) < 0.002  # rad, over 3 s
