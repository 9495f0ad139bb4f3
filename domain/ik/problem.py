"""What the IK is asked: reach one hand pose, or follow an end-effector path, from a robot state."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from domain.ik.environment import BoxObstacle
from domain.ik.held import HeldItem
from domain.ik.paths import EndEffectorPath


@dataclass(frozen=True)
class ReachProblem:
    """Place `frame` of `arm` at `target` (world frame) starting from the full configuration `q_init`.

    arm: 'left' or 'right'.
    target: desired world pose of the frame [m, rad].
    q_init: full TALOS configuration (free flyer xyz + quaternion xyzw, then joints) [m, rad];
        the feet stay where they are in q_init and the CoM stays over them.
    frame: 'tool' for the grasp centre of the arm's hand, or a frame name of the arm's chain.
    obstacles: static boxes (table top, door leaf) every robot link must keep `margin_m` from.
    held: items in the hands (at most one each), which must keep `margin_m` from the body, the
        other arm and each other (their own hand holds them), and from the obstacles.
    held_obstacles: boxes only the held items must keep `margin_m` from (a table the reaching
        hand goes down to, under a held cup that must not be set down on it).
    """

    arm: str
    target: pin.SE3
    q_init: np.ndarray
    frame: str = "tool"
    obstacles: tuple[BoxObstacle, ...] = ()
    held: tuple[HeldItem, ...] = ()
    held_obstacles: tuple[BoxObstacle, ...] = ()


@dataclass(frozen=True)
class TrajectoryProblem:
    """Move `frame` of `arm` along `path` (world frame), sampled into N_traj waypoints, from `q_init`."""

    arm: str
    path: EndEffectorPath
    q_init: np.ndarray
    frame: str = "tool"
    obstacles: tuple[BoxObstacle, ...] = ()
    held: tuple[HeldItem, ...] = ()
    held_obstacles: tuple[BoxObstacle, ...] = ()
